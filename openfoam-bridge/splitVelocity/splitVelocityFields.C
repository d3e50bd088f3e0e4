/*---------------------------------------------------------------------------*\
    splitVelocity: the split fields and their boundary conditions. u~, u^, phi^ and
    the face force (u~ and phi~ read on a restart, otherwise u~ = u - u^ at the start),
    the fields of the optional components, the patch types of u~ from those of u,
    u~_b = u_b - u^_b on fixed-value patches, no total flux through slip and symmetry
    patches, the total flux, phi~ from the compressible total and u = u~ + u^.
\*---------------------------------------------------------------------------*/

#include "splitVelocity.H"
#include "profiling.H"
#include "fvcCurl.H"
#include "constrainHbyA.H"
#include "fixedFluxExtrapolatedPressureFvPatchScalarField.H"

// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

void Foam::splitVelocity::createFields()
{
    const Time& runTime = mesh_.time();

    // A restart from a time this solver wrote reads Utilde and phiTilde (with their old
    // times, Utilde_0 and phiTilde_0, which the backward scheme and ddtCorr need), so it
    // reproduces the uninterrupted run; otherwise u~ = u - u^ (initialiseUtilde)
    boundaries_.reset(new splitBoundaryConditions(U_));
    const wordList& UtildeTypes = boundaries_->UtildeTypes();
    IOobject UtildeIO
    (
        "Utilde",
        runTime.timeName(),
        mesh_,
        IOobject::MUST_READ,
        IOobject::AUTO_WRITE
    );
    restarted_ =
        UtildeIO.typeHeaderOk<volVectorField>(true)
     && IOobject
        (
            "phiTilde", runTime.timeName(), mesh_, IOobject::MUST_READ
        ).typeHeaderOk<surfaceScalarField>(true);
    if (restarted_)
    {
        UtildePtr_.reset(new volVectorField(UtildeIO, mesh_));
    }
    else
    {
        UtildeIO.readOpt() = IOobject::NO_READ;
        UtildePtr_.reset
        (
            new volVectorField
            (
                UtildeIO,
                mesh_,
                dimensionedVector(U_.dimensions(), Zero),
                UtildeTypes
            )
        );
    }
    UhatPtr_.reset
    (
        new volVectorField
        (
            IOobject("Uhat", runTime.timeName(), mesh_),
            mesh_,
            dimensionedVector(U_.dimensions(), Zero),
            calculatedFvPatchVectorField::typeName
        )
    );
    phiHatPtr_.reset
    (
        new surfaceScalarField
        (
            IOobject("phiHat", runTime.timeName(), mesh_),
            mesh_,
            dimensionedScalar(dimVolume/dimTime, Zero)
        )
    );
    faceForcePtr_.reset
    (
        new surfaceScalarField
        (
            IOobject("faceForce", runTime.timeName(), mesh_),
            mesh_,
            dimensionedScalar(dimVolume/dimTime/dimTime, Zero)
        )
    );

    // Fluxes and face forces change sign with the face orientation
    phiHatPtr_->setOriented();
    faceForcePtr_->setOriented();
}


void Foam::splitVelocity::readComponents()
{
    // Components ([sources], [output]): what is off is neither allocated nor evaluated
    laplacian_ = solver().wants_laplacian();
    energySource_ = solver().wants_energy() && rho_;
    cellAcceleration_ = rho_ && (energySource_ || debug);
    particleOutput_ = solver().wants_particle_output();
    if (!particleOutput_)
    {
        Info<< "splitVelocity: particle output off: this run cannot be restarted"
            << " with its particles" << endl;
    }
    const Time& runTime = mesh_.time();
    if (rho_ && laplacian_)
    {
        faceLaplacianPtr_.reset
        (
            new surfaceScalarField
            (
                IOobject("faceLaplacian", runTime.timeName(), mesh_),
                mesh_,
                dimensionedScalar(dimVelocity, Zero)
            )
        );
        faceLaplacianPtr_->setOriented();
    }
    if (cellAcceleration_)
    {
        accelerationPtr_.reset
        (
            new volVectorField::Internal
            (
                IOobject("vpmAcceleration", runTime.timeName(), mesh_),
                mesh_,
                dimensionedVector(dimAcceleration, Zero)
            )
        );
    }
}


void Foam::splitVelocity::initialiseUtilde()
{
    // u^ at the start; u~ = u - u^ unless read (the source is first needed after the
    // first advance)
    const Time& runTime = mesh_.time();
    evaluate(runTime.value(), false);
    volVectorField& Ut = *UtildePtr_;
    if (restarted_)
    {
        Info<< "splitVelocity: Utilde and phiTilde read from " << runTime.timeName()
            << endl;
        phiTildePtr_.reset
        (
            new surfaceScalarField
            (
                IOobject
                (
                    "phiTilde", runTime.timeName(), mesh_,
                    IOobject::MUST_READ, IOobject::AUTO_WRITE
                ),
                mesh_
            )
        );
        return;
    }

    if (initialVortexSuperposed())
    {
        // u~ = U of the case: the vortex is added to its flow, u = U + u^ (the
        // boundary values stay the case's)
        Ut.primitiveFieldRef() = U_.primitiveField();
        U_.primitiveFieldRef() += UhatPtr_().primitiveField();
        U_.correctBoundaryConditions();
    }
    else
    {
        Ut.primitiveFieldRef() = U_.primitiveField() - UhatPtr_().primitiveField();
    }
    constrainUtilde();
    Ut.correctBoundaryConditions();

    // phi~: the volume flux, or (compressible) the mass flux rho_f u~_f.S_f
    phiTildePtr_.reset
    (
        new surfaceScalarField
        (
            IOobject
            (
                "phiTilde", runTime.timeName(), mesh_,
                IOobject::NO_READ, IOobject::AUTO_WRITE
            ),
            rho_ ? fvc::interpolate(*rho_)*fvc::flux(Ut) : fvc::flux(Ut)
        )
    );
    constrainFlux(*phiTildePtr_);
}


bool Foam::splitVelocity::initialVortexSuperposed() const
{
    // A restart's U (particles read) and a start without particles (seeding only) hold
    // nothing to add
    if (particlesRead_ || solver().particle_count() == 0)
    {
        return false;
    }
    const std::string mode(solver().initial_vortex());
    if (mode != "auto")
    {
        Info<< "splitVelocity: [initial] vortex = \"" << mode.c_str() << "\": "
            << (mode == "superposed"
                ? "the [[vortex]] particles are added to the case's U (u = U + Uhat)"
                : "the case's U holds the [[vortex]] vortices (Utilde = U - Uhat)")
            << endl;
        return mode == "superposed";
    }

    // U's circulation around the particles, the sum of its curl over the cells of their
    // bounding box widened by two cells (a line integral around the region: a coarse
    // mesh smears a vortex held in U but keeps its circulation), against the particles'
    // own: equal if U holds them, zero if its flow has no vorticity there
    const rust::Vec<double> box(solver().particle_extent());
    const scalar depth = mesh_.bounds().span().z();
    const scalarField omegaU(fvc::curl(U_)().primitiveField().component(vector::Z));
    const scalarField& V = mesh_.V();
    const vectorField& C = mesh_.C().primitiveField();
    scalar gammaU = 0;
    forAll(V, celli)
    {
        const scalar margin = 2*sqrt(V[celli]/depth);
        if
        (
            C[celli].x() >= box[0] - margin && C[celli].x() <= box[2] + margin
         && C[celli].y() >= box[1] - margin && C[celli].y() <= box[3] + margin
        )
        {
            gammaU += omegaU[celli]*V[celli];
        }
    }
    reduce(gammaU, sumOp<scalar>());
    gammaU /= depth;
    const scalar gammaHat = call("circulation", [&]{ return solver().circulation(); });
    // (vortices of both signs whose circulations nearly cancel leave nothing to compare)
    const scalar q = mag(gammaHat) > 0.1*box[4] ? gammaU/gammaHat : GREAT;
    Info<< "splitVelocity: [initial] vortex = \"auto\": around the particles, U's"
        << " circulation is " << gammaU << " m2/s against theirs " << gammaHat
        << " (ratio " << q << "): ";
    if (mag(q - 1) <= 0.25)
    {
        Info<< "the case's U holds the vortex (Utilde = U - Uhat)" << endl;
        return false;
    }
    if (mag(q) <= 0.25)
    {
        Info<< "the vortex is added to the case's U (u = U + Uhat)" << endl;
        return true;
    }
    FatalErrorInFunction
        << "[initial] vortex = \"auto\" cannot tell whether the case's initial U holds"
        << " the [[vortex]] vortices: around the particles, U's circulation is "
        << gammaU << " m2/s against theirs " << gammaHat
        << " (ratio " << q << "; within 0.25 of 1: held, within 0.25 of 0: added;"
        << " vortices whose circulations cancel cannot be told apart)."
        << nl << "    Set [initial] vortex = \"superposed\" (add them to U) or \"in-u\""
        << " (U holds them) in " << configFile(mesh_.time())
        << exit(FatalError);
    return false;
}


void Foam::splitVelocity::constrainUtilde()
{
    addProfiling(splitVelocity, "splitVelocity::constrainUtilde");
    boundaries_->constrain(U_, *UhatPtr_, *UtildePtr_);
}


void Foam::splitVelocity::constrainFlux(surfaceScalarField& phiHbyA) const
{
    for (const label patchi : boundaries_->slipPatches())
    {
        phiHbyA.boundaryFieldRef()[patchi] = -phiHat().boundaryField()[patchi];
        if (rho_)
        {
            phiHbyA.boundaryFieldRef()[patchi] *= rho_->boundaryField()[patchi];
        }
    }
}


void Foam::splitVelocity::addHatFlux
(
    surfaceScalarField& phiHbyA,
    const surfaceScalarField& rhof
) const
{
    phiHbyA += rhof*phiHat();
    for (const label patchi : boundaries_->slipPatches())
    {
        phiHbyA.boundaryFieldRef()[patchi] = Zero;
    }
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::tmp<Foam::surfaceScalarField>
Foam::splitVelocity::totalFlux(const surfaceScalarField& phiTilde) const
{
    if (!active())
    {
        return tmp<surfaceScalarField>(phiTilde);
    }
    return phiTilde + phiHat();
}


Foam::tmp<Foam::volVectorField> Foam::splitVelocity::constrainHbyA
(
    const tmp<volVectorField>& tHbyA,
    const volVectorField& Ut,
    const volScalarField& p
) const
{
    addProfiling(splitVelocity, "splitVelocity::constrainHbyA");
    if (!active())
    {
        return Foam::constrainHbyA(tHbyA, Ut, p);
    }
    // Foam::constrainHbyA with u's patch types deciding where HbyA takes the boundary
    // values of u~: the plain mixed conditions of u~ stand for inletOutlet and
    // pressureInletOutletVelocity, which are assignable (HbyA of the equation there,
    // as in the stock solver), where mixed itself is not
    tmp<volVectorField> tHbyANew
    (
        tHbyA.isTmp()
      ? tHbyA
      : tmp<volVectorField>(new volVectorField("HbyA", tHbyA))
    );
    volVectorField& HbyA = tHbyANew.ref();
    HbyA.rename("HbyA");
    volVectorField::Boundary& HbyAbf = HbyA.boundaryFieldRef();
    forAll(U_.boundaryField(), patchi)
    {
        if
        (
           !U_.boundaryField()[patchi].assignable()
        && !isA<fixedFluxExtrapolatedPressureFvPatchScalarField>(p.boundaryField()[patchi])
        )
        {
            HbyAbf[patchi] = Ut.boundaryField()[patchi];
        }
    }
    return tHbyANew;
}


void Foam::splitVelocity::correctPhiTilde(const surfaceScalarField& phi)
{
    addProfiling(splitVelocity, "splitVelocity::correctPhiTilde");
    if (!active())
    {
        return;
    }
    *phiTildePtr_ = phi - fvc::interpolate(*rho_)*phiHat();
}


void Foam::splitVelocity::correctU()
{
    addProfiling(splitVelocity, "splitVelocity::correctU");
    if (!active())
    {
        return;
    }
    U_ = *UtildePtr_ + *UhatPtr_;
    U_.correctBoundaryConditions();
}


// ************************************************************************* //
