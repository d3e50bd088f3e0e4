/*---------------------------------------------------------------------------*\
    splitVelocity, compressible: the energy equation's source of the split form, the
    restart and the check of the energy, and the particles' enthalpy dip that the
    vpmDip interpolation scheme (vpmDip.C) reads.
\*---------------------------------------------------------------------------*/

#include "splitVelocity.H"
#include <cmath>
#include <vector>

// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

Foam::tmp<Foam::volScalarField::Internal> Foam::splitVelocity::energySource
(
    const volScalarField& p,
    const volVectorField& divTau
) const
{
    const volVectorField::Internal& Uhat = UhatPtr_();
    const volVectorField::Internal& Ut = UtildePtr_();
    return
        (Uhat & fvc::grad(p)().internalField())
      + rho_->internalField()*(Ut & accelerationPtr_())
      - (Uhat & divTau.internalField());
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::splitVelocity::addEnergySource
(
    fvScalarMatrix& EEqn,
    const volScalarField& p,
    const volVectorField& divTau,
    const bool fluxPressureWork
) const
{
    EEqn -= energySource(p, divTau);
    if (fluxPressureWork)
    {
        // u^.grad(p) of the source in the flux form div(phiHat, p) (phiHat is
        // divergence-free face by face), with the scheme of div(phiv,p): it then
        // cancels the u^ part of div(phiv,p) exactly, and the pressure work left
        // is that of Utilde (PIMPLE splitPressureWork)
        const volScalarField::Internal work
        (
            (Uhat().internalField() & fvc::grad(p)().internalField())
          - fvc::div(phiHat(), p, "div(phiv,p)")().internalField()
        );
        EEqn += work;
    }
}


void Foam::splitVelocity::restartEnergy
(
    volScalarField& he,
    volScalarField& K,
    volScalarField* dpdt
) const
{
    // he and K enter the energy equation through ddt (backward needs two old levels),
    // and the h form also through dpdt, which the solver computes at the end of a step
    // and uses in the next. The thermo rebuilds he from T, the solver K from Utilde and
    // dpdt from p, without their old times: a restart would drift from the straight
    // run by ~1e-4 (stock rhoPimpleFoam restarts with the same drift). So they are
    // written (with their old time, <name>_0, once a second level exists) and read
    // back. Only the values inside: the patches follow T (he), Utilde (K) and p (dpdt).
    const Time& runTime = mesh_.time();
    for (volScalarField* field : {&he, &K, dpdt})
    {
        if (!field)
        {
            continue;
        }
        field->writeOpt() = IOobject::AUTO_WRITE;
        IOobject io
        (
            field->name(), runTime.timeName(), mesh_,
            IOobject::MUST_READ, IOobject::NO_WRITE, false
        );
        if (!io.typeHeaderOk<volScalarField>(true))
        {
            continue;
        }
        const volScalarField stored(io, mesh_);
        field->primitiveFieldRef() = stored.primitiveField();
        if (stored.nOldTimes())
        {
            field->oldTime().primitiveFieldRef() = stored.oldTime().primitiveField();
            // The second level, shifted in at the first step as in the straight run
            field->oldTime().oldTime();
        }
        Info<< "splitVelocity: " << field->name()
            << (stored.nOldTimes() ? " and its old time" : "") << " read from "
            << runTime.timeName() << endl;
    }
}


void Foam::splitVelocity::checkEnergy
(
    const volScalarField& he,
    const volScalarField& heAtOneKelvin
) const
{
    forAll(he, celli)
    {
        if (std::isfinite(he[celli]) && he[celli] > heAtOneKelvin[celli])
        {
            continue;
        }
        const Time& runTime = mesh_.time();
        FatalErrorInFunction
            << "time " << runTime.timeName() << " (step " << runTime.timeIndex() << "): "
            << he.name() << " in cell " << celli << " at " << mesh_.C()[celli] << " is "
            << (std::isfinite(he[celli]) ? "below its value at T = 1 K" : "not finite")
            << " (" << he.name() << " = " << he[celli] << ", at 1 K " << heAtOneKelvin[celli]
            << "): the temperature would be negative. The fields of this step are not"
            << " written; last good time written: "
            << (lastWrite_.empty() ? word("none (only the start)") : lastWrite_)
            << exit(FatalError);
    }
}


bool Foam::splitVelocity::hasEnthalpyDip() const
{
    return active() && solver().has_enthalpy_dip();
}


const Foam::volScalarField& Foam::splitVelocity::cellEnthalpyDip() const
{
    if (!cellDipPtr_.valid())
    {
        cellDipPtr_.reset
        (
            new volScalarField
            (
                IOobject("enthalpyDip", mesh_.time().timeName(), mesh_),
                mesh_,
                dimensionedScalar("zero", dimEnergy/dimMass, Zero)
            )
        );
        if (hasEnthalpyDip())
        {
            volScalarField& dip = cellDipPtr_.ref();
            std::vector<double> x, y;
            xy(mesh_.C().primitiveField(), x, y);
            call
            (
                "enthalpy dip at the cell centres",
                [&]
                {
                    solver().enthalpy_dip
                    (
                        input(x), input(y), output(dip.primitiveFieldRef())
                    );
                }
            );
            forAll(dip.boundaryField(), patchi)
            {
                fvPatchScalarField& pf = dip.boundaryFieldRef()[patchi];
                if (pf.empty())
                {
                    continue;
                }
                xy(mesh_.boundary()[patchi].Cf(), x, y);
                scalarField values(pf.size());
                call
                (
                    "enthalpy dip at the boundary faces",
                    [&]{ solver().enthalpy_dip(input(x), input(y), output(values)); }
                );
                pf == values;
            }
        }
    }
    return cellDipPtr_();
}


const Foam::boolList& Foam::splitVelocity::dipLatticeFaces() const
{
    if (!dipLatticePtr_.valid())
    {
        static const scalar tol = 0.01;
        const vectorField& C = mesh_.C().primitiveField();
        const scalarField& V = mesh_.V();
        const labelUList& own = mesh_.owner();
        const labelUList& nei = mesh_.neighbour();
        dipLatticePtr_.reset(new boolList(mesh_.nInternalFaces(), false));
        boolList& lattice = dipLatticePtr_.ref();
        forAll(own, facei)
        {
            const scalar magSf = mesh_.magSf()[facei];
            const vector n = mesh_.Sf()[facei]/magSf;
            const vector d = C[nei[facei]] - C[own[facei]];
            const scalar h = mag(d & n);
            lattice[facei] =
                mag(d) - h < tol*h
             && mag(((mesh_.Cf()[facei] - C[own[facei]]) & n) - 0.5*h) < tol*h
             && mag(V[own[facei]]/magSf - h) < tol*h
             && mag(V[nei[facei]]/magSf - h) < tol*h;
        }
    }
    return dipLatticePtr_();
}


const Foam::scalarField& Foam::splitVelocity::faceEnthalpyDip() const
{
    if (!faceDipPtr_.valid())
    {
        faceDipPtr_.reset(new scalarField(mesh_.nInternalFaces(), Zero));
        if (hasEnthalpyDip())
        {
            // The sums only where they hold: the lattice faces
            const boolList& lattice = dipLatticeFaces();
            const vectorField& C = mesh_.C().primitiveField();
            const labelUList& own = mesh_.owner();
            const labelUList& nei = mesh_.neighbour();
            labelList faces(lattice.size());
            label n = 0;
            forAll(lattice, facei)
            {
                if (lattice[facei])
                {
                    faces[n++] = facei;
                }
            }
            faces.setSize(n);
            std::vector<double> x(n), y(n), nx(n), ny(n), h(n), values(n);
            forAll(faces, i)
            {
                const label facei = faces[i];
                const vector nf = mesh_.Sf()[facei]/mesh_.magSf()[facei];
                const point& cf = mesh_.Cf()[facei];
                x[i] = cf.x();
                y[i] = cf.y();
                nx[i] = nf.x();
                ny[i] = nf.y();
                // The cells' spacing along the normal: the step of the face value's sums
                h[i] = mag((C[nei[facei]] - C[own[facei]]) & nf);
            }
            if (n > 0)
            {
                call
                (
                    "enthalpy dip at the faces",
                    [&]
                    {
                        solver().face_enthalpy_dip
                        (
                            input(x), input(y), input(nx), input(ny), input(h),
                            output(values)
                        );
                    }
                );
            }
            scalarField& dip = faceDipPtr_.ref();
            forAll(faces, i)
            {
                dip[faces[i]] = values[i];
            }
        }
    }
    return faceDipPtr_();
}


// ************************************************************************* //
