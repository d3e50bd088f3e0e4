/*---------------------------------------------------------------------------*\
    particleEnthalpyDip: the particles' enthalpy dip at the cells and faces, for
    the vpmDip scheme. See particleEnthalpyDip.H.
\*---------------------------------------------------------------------------*/

#include "particleEnthalpyDip.H"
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
                if (pf.empty())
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
        }
    }
    return cellDip_();
}


const Foam::boolList& Foam::particleEnthalpyDip::latticeFaces() const
{
    if (!lattice_.valid())
    {
        static const scalar tol = 0.01;
        const vectorField& C = mesh_.C().primitiveField();
        const scalarField& V = mesh_.V();
        const labelUList& own = mesh_.owner();
        const labelUList& nei = mesh_.neighbour();
        lattice_.reset(new boolList(mesh_.nInternalFaces(), false));
        boolList& lattice = lattice_.ref();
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
    return lattice_();
}


const Foam::scalarField& Foam::particleEnthalpyDip::faces() const
{
    if (!faceDip_.valid())
    {
        faceDip_.reset(new scalarField(mesh_.nInternalFaces(), Zero));
        if (carried())
        {
            // The sums only where they hold: the lattice faces
            const boolList& lattice = latticeFaces();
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
                vpmLibrary::call
                (
                    mesh_.time(),
                    "enthalpy dip at the faces",
                    [&]
                    {
                        solver_.face_enthalpy_dip
                        (
                            input(x), input(y), input(nx), input(ny), input(h),
                            output(values)
                        );
                    }
                );
            }
            scalarField& dip = faceDip_.ref();
            forAll(faces, i)
            {
                dip[faces[i]] = values[i];
            }
        }
    }
    return faceDip_();
}


// ************************************************************************* //
