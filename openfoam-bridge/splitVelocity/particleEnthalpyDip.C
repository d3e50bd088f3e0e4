/*---------------------------------------------------------------------------*\
    particleEnthalpyDip: the particles' enthalpy dip at the cells and faces, for
    the vpmDip scheme. See particleEnthalpyDip.H.
\*---------------------------------------------------------------------------*/

#include "particleEnthalpyDip.H"
#include "processorFvPatch.H"
#include <vector>

// The library's slices and point lists, unqualified (vpmLibrary.H)
namespace Foam { using namespace vpmLibrary; }

// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::particleEnthalpyDip::particleEnthalpyDip
(
    const fvMesh& mesh,
    const vpm::Solver& solver
)
:
    mesh_(mesh),
    solver_(solver)
{}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::particleEnthalpyDip::clear()
{
    cellDip_.clear();
    faceDip_.clear();
    patchFaceDip_.clear();
    kept_.clear();
    keptCells_.clear();
    ++revision_;
}


const Foam::surfaceScalarField* Foam::particleEnthalpyDip::kept
(
    const word& name,
    const labelList& from
) const
{
    const auto it = kept_.find(name);
    if (it == kept_.end() || !it->second.value.valid() || it->second.from != from)
    {
        return nullptr;
    }
    return &it->second.value();
}


void Foam::particleEnthalpyDip::keep
(
    const word& name,
    const labelList& from,
    const surfaceScalarField& value
) const
{
    keptValue& k = kept_[name];
    k.from = from;
    k.value.reset(new surfaceScalarField(value));
}


const Foam::volScalarField* Foam::particleEnthalpyDip::keptCells
(
    const word& name,
    const labelList& from
) const
{
    const auto it = keptCells_.find(name);
    if (it == keptCells_.end() || !it->second.value.valid() || it->second.from != from)
    {
        return nullptr;
    }
    return &it->second.value();
}


void Foam::particleEnthalpyDip::keepCells
(
    const word& name,
    const labelList& from,
    const volScalarField& value
) const
{
    keptCellValue& k = keptCells_[name];
    k.from = from;
    k.value.reset(new volScalarField(value));
}


bool Foam::particleEnthalpyDip::carried() const
{
    return solver_.has_enthalpy_dip();
}


const Foam::volScalarField& Foam::particleEnthalpyDip::cells() const
{
    if (!cellDip_.valid())
    {
        cellDip_.reset
        (
            new volScalarField
            (
                IOobject("enthalpyDip", mesh_.time().timeName(), mesh_),
                mesh_,
                dimensionedScalar("zero", dimEnergy/dimMass, Zero)
            )
        );
        if (carried())
        {
            volScalarField& dip = cellDip_.ref();
            std::vector<double> x, y;
            xy(mesh_.C().primitiveField(), x, y);
            vpmLibrary::call
            (
                mesh_.time(),
                "enthalpy dip at the cell centres",
                [&]
                {
                    solver_.enthalpy_dip
                    (
                        input(x), input(y), output(dip.primitiveFieldRef())
                    );
                }
            );
            forAll(dip.boundaryField(), patchi)
            {
                fvPatchScalarField& pf = dip.boundaryFieldRef()[patchi];
                // (a processor patch's values are the neighbour's cells', below)
                if (pf.empty() || pf.coupled())
                {
                    continue;
                }
                xy(mesh_.boundary()[patchi].Cf(), x, y);
                scalarField values(pf.size());
                vpmLibrary::call
                (
                    mesh_.time(),
                    "enthalpy dip at the boundary faces",
                    [&]{ solver_.enthalpy_dip(input(x), input(y), output(values)); }
                );
                pf == values;
            }
            if (Pstream::parRun())
            {
                dip.correctBoundaryConditions();
            }
        }
    }
    return cellDip_();
}


bool Foam::particleEnthalpyDip::onLattice
(
    const vector& Sf,
    const point& Cf,
    const point& Cown,
    const point& Cnei,
    const scalar Vown,
    const scalar Vnei
)
{
    static const scalar tol = 0.01;
    const scalar magSf = mag(Sf);
    const vector n = Sf/magSf;
    const vector d = Cnei - Cown;
    const scalar h = mag(d & n);
    return
        mag(d) - h < tol*h
     && mag(((Cf - Cown) & n) - 0.5*h) < tol*h
     && mag(Vown/magSf - h) < tol*h
     && mag(Vnei/magSf - h) < tol*h;
}


void Foam::particleEnthalpyDip::buildLattice() const
{
    const vectorField& C = mesh_.C().primitiveField();
    const scalarField& V = mesh_.V();
    const labelUList& own = mesh_.owner();
    const labelUList& nei = mesh_.neighbour();
    lattice_.reset(new boolList(mesh_.nInternalFaces(), false));
    boolList& lattice = lattice_.ref();
    forAll(own, facei)
    {
        lattice[facei] = onLattice
        (
            mesh_.Sf()[facei], mesh_.Cf()[facei], C[own[facei]], C[nei[facei]],
            V[own[facei]], V[nei[facei]]
        );
    }

    // Processor faces are internal faces of the whole mesh: the neighbour's centre by
    // the patch's delta, its volume from the other side
    volScalarField cellV
    (
        IOobject("vpmDipCellVolume", mesh_.time().timeName(), mesh_),
        mesh_,
        dimensionedScalar(dimVolume, Zero)
    );
    cellV.primitiveFieldRef() = V;
    cellV.correctBoundaryConditions();
    patchLattice_.reset(new List<boolList>(mesh_.boundary().size()));
    forAll(mesh_.boundary(), patchi)
    {
        const fvPatch& fp = mesh_.boundary()[patchi];
        if (!isA<processorFvPatch>(fp))
        {
            continue;
        }
        const labelUList& fc = fp.faceCells();
        const vectorField d(fp.delta());
        const scalarField& Vnei = cellV.boundaryField()[patchi];
        boolList& on = patchLattice_.ref()[patchi];
        on.setSize(fp.size());
        forAll(on, i)
        {
            on[i] = onLattice
            (
                fp.Sf()[i], fp.Cf()[i], C[fc[i]], C[fc[i]] + d[i], V[fc[i]], Vnei[i]
            );
        }
    }
}


const Foam::boolList& Foam::particleEnthalpyDip::latticeFaces() const
{
    if (!lattice_.valid())
    {
        buildLattice();
    }
    return lattice_();
}


const Foam::List<Foam::boolList>& Foam::particleEnthalpyDip::patchLatticeFaces() const
{
    if (!patchLattice_.valid())
    {
        buildLattice();
    }
    return patchLattice_();
}


void Foam::particleEnthalpyDip::evaluateFaces() const
{
    faceDip_.reset(new scalarField(mesh_.nInternalFaces(), Zero));
    patchFaceDip_.reset(new List<scalarField>(mesh_.boundary().size()));
    const boolList& lattice = latticeFaces();
    const List<boolList>& patchLattice = patchLatticeFaces();
    forAll(patchLattice, patchi)
    {
        patchFaceDip_.ref()[patchi].setSize(patchLattice[patchi].size(), Zero);
    }
    if (!carried())
    {
        return;
    }

    // The sums only where they hold: the lattice faces, internal then processor ones,
    // each with the cells' spacing along its normal (the step of the sums)
    std::vector<double> x, y, nx, ny, h;
    DynamicList<scalar*> target;
    const auto add = [&](const vector& Sf, const point& Cf, const vector& d, scalar* to)
    {
        const vector nf = Sf/mag(Sf);
        x.push_back(Cf.x());
        y.push_back(Cf.y());
        nx.push_back(nf.x());
        ny.push_back(nf.y());
        h.push_back(mag(d & nf));
        target.append(to);
    };
    const vectorField& C = mesh_.C().primitiveField();
    const labelUList& own = mesh_.owner();
    const labelUList& nei = mesh_.neighbour();
    forAll(lattice, facei)
    {
        if (lattice[facei])
        {
            add
            (
                mesh_.Sf()[facei], mesh_.Cf()[facei], C[nei[facei]] - C[own[facei]],
                &faceDip_.ref()[facei]
            );
        }
    }
    forAll(patchLattice, patchi)
    {
        if (patchLattice[patchi].empty())
        {
            continue;
        }
        const fvPatch& fp = mesh_.boundary()[patchi];
        const vectorField d(fp.delta());
        forAll(patchLattice[patchi], i)
        {
            if (patchLattice[patchi][i])
            {
                add(fp.Sf()[i], fp.Cf()[i], d[i], &patchFaceDip_.ref()[patchi][i]);
            }
        }
    }
    std::vector<double> values(x.size());
    if (!x.empty())
    {
        vpmLibrary::call
        (
            mesh_.time(),
            "enthalpy dip at the faces",
            [&]
            {
                solver_.face_enthalpy_dip
                (
                    input(x), input(y), input(nx), input(ny), input(h), output(values)
                );
            }
        );
    }
    forAll(target, i)
    {
        *target[i] = values[i];
    }
}


const Foam::scalarField& Foam::particleEnthalpyDip::faces() const
{
    if (!faceDip_.valid())
    {
        evaluateFaces();
    }
    return faceDip_();
}


const Foam::List<Foam::scalarField>& Foam::particleEnthalpyDip::patchFaces() const
{
    if (!patchFaceDip_.valid())
    {
        evaluateFaces();
    }
    return patchFaceDip_();
}


// ************************************************************************* //
