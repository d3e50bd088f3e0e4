/*---------------------------------------------------------------------------*\
    faceFits: the cell-centred fits of face forces and fluxes. See faceFits.H.
\*---------------------------------------------------------------------------*/

#include "faceFits.H"
#include "processorFvPatch.H"
#include "extrapolatedCalculatedFvPatchField.H"

// * * * * * * * * * * * * * * * Local helpers * * * * * * * * * * * * * * * //

namespace
{

//- Invert each cell's least-squares matrix in place. The mesh's empty directions (z
//  of a one-cell-thick mesh) have no faces in the sums: a unit diagonal there makes the
//  matrix invertible and leaves the result's component along them zero
void invertInPlane(Foam::symmTensorField& M, const Foam::fvMesh& mesh)
{
    const Foam::Vector<Foam::label>& solD = mesh.solutionD();
    Foam::symmTensor emptyDiag(Foam::Zero);
    emptyDiag.xx() = solD.x() < 0 ? 1 : 0;
    emptyDiag.yy() = solD.y() < 0 ? 1 : 0;
    emptyDiag.zz() = solD.z() < 0 ? 1 : 0;
    forAll(M, celli)
    {
        M[celli] = Foam::inv(M[celli] + emptyDiag);
    }
}

} // End anonymous namespace


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

bool Foam::faceFits::hasSegments(const fvPatch& fp) const
{
    return
        isA<processorFvPatch>(fp)
     || (!fp.coupled() && p_.boundaryField()[fp.index()].fixesValue());
}


Foam::tmp<Foam::vectorField> Foam::faceFits::segments(const fvPatch& fp) const
{
    // Processor faces: to the neighbour rank's cell centre, as an internal face's
    return isA<processorFvPatch>(fp) ? fp.delta() : fp.Cf() - fp.Cn();
}


const Foam::symmTensorField& Foam::faceFits::cellForceInverse() const
{
    // The fit's matrix sum_f |S_f| d d/|d|^2 depends on the (static) mesh only: built and
    // inverted at the first call
    if (cellForceInverse_.valid())
    {
        return *cellForceInverse_;
    }
    const vectorField& C = mesh_.C().primitiveField();
    const labelUList& own = mesh_.owner();
    const labelUList& nei = mesh_.neighbour();
    cellForceInverse_.reset(new symmTensorField(mesh_.nCells(), Zero));
    symmTensorField& M = *cellForceInverse_;
    forAll(nei, facei)
    {
        const vector d = C[nei[facei]] - C[own[facei]];
        const symmTensor wdd = mesh_.magSf()[facei]*sqr(d)/magSqr(d);
        M[own[facei]] += wdd;
        M[nei[facei]] += wdd;
    }
    forAll(mesh_.boundary(), patchi)
    {
        const fvPatch& fp = mesh_.boundary()[patchi];
        if (!hasSegments(fp))
        {
            continue;
        }
        const labelUList& fc = fp.faceCells();
        const vectorField d(segments(fp));
        forAll(fc, i)
        {
            M[fc[i]] += fp.magSf()[i]*sqr(d[i])/magSqr(d[i]);
        }
    }
    invertInPlane(M, mesh_);
    return M;
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::faceFits::faceFits(const volScalarField& p)
:
    mesh_(p.mesh()),
    p_(p)
{}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::tmp<Foam::volVectorField> Foam::faceFits::cellForce
(
    const surfaceScalarField& faceForce
) const
{
    // Face force F_f = I_f |S_f| / (n.d) with I_f the line integral of the force along
    // d (toFaces); each cell takes the A minimising sum_f |S_f|/|d|^2 (A.d - I_f)^2 over
    // its segments. With d = |d| n this is reconstruct's sum S S/|S| and sum S F/|S|;
    // at the BVI's H-grid leading edge (non-orthogonality 79 deg, three of a cell's
    // four normals along x) reconstruct amplified the face force 1e4-fold across them
    // (1.4e7 N/m3 against rho a = 900; cases/bvi-naca0012/README.md), the segments
    // span both directions. Faces without a segment (walls, fixed-velocity inlets) say
    // nothing about A, where reconstruct read them as a zero normal force.
    const symmTensorField& Minv = cellForceInverse();
    const vectorField& C = mesh_.C().primitiveField();
    const labelUList& own = mesh_.owner();
    const labelUList& nei = mesh_.neighbour();
    vectorField b(mesh_.nCells(), Zero);
    forAll(nei, facei)
    {
        const vector d = C[nei[facei]] - C[own[facei]];
        const scalar wI =
            faceForce[facei]/mesh_.nonOrthDeltaCoeffs()[facei]/magSqr(d);
        b[own[facei]] += wI*d;
        b[nei[facei]] += wI*d;
    }
    forAll(mesh_.boundary(), patchi)
    {
        const fvPatch& fp = mesh_.boundary()[patchi];
        if (!hasSegments(fp))
        {
            continue;
        }
        const labelUList& fc = fp.faceCells();
        const scalarField& Fp = faceForce.boundaryField()[patchi];
        const vectorField d(segments(fp));
        // (a processor face's coefficient as an internal face's, faceSegments::toFaces)
        const scalarField deltaCoeffs
        (
            fp.coupled()
          ? mesh_.nonOrthDeltaCoeffs().boundaryField()[patchi]
          : fp.deltaCoeffs()
        );
        forAll(fc, i)
        {
            b[fc[i]] += Fp[i]/deltaCoeffs[i]/magSqr(d[i])*d[i];
        }
    }

    tmp<volVectorField> tF
    (
        new volVectorField
        (
            IOobject("vpmCellForce", mesh_.time().timeName(), mesh_),
            mesh_,
            dimensionedVector(faceForce.dimensions()/dimArea, Zero)
        )
    );
    tF.ref().primitiveFieldRef() = Minv & b;
    return tF;
}


Foam::tmp<Foam::volVectorField> Foam::faceFits::reconstructFlux
(
    const surfaceScalarField& flux
) const
{
    const labelUList& own = mesh_.owner();
    const labelUList& nei = mesh_.neighbour();
    const surfaceVectorField& Sf = mesh_.Sf();
    const surfaceScalarField& magSf = mesh_.magSf();
    const bool first = !reconstructInverse_.valid();
    if (first)
    {
        reconstructInverse_.reset(new symmTensorField(mesh_.nCells(), Zero));
    }
    symmTensorField& Minv = *reconstructInverse_;
    vectorField b(mesh_.nCells(), Zero);
    forAll(nei, facei)
    {
        const vector w = Sf[facei]/magSf[facei];
        if (first)
        {
            const symmTensor SS = sqr(Sf[facei])/magSf[facei];
            Minv[own[facei]] += SS;
            Minv[nei[facei]] += SS;
        }
        b[own[facei]] += w*flux[facei];
        b[nei[facei]] += w*flux[facei];
    }
    forAll(mesh_.boundary(), patchi)
    {
        // Empty patches have no faces here
        const labelUList& fc = mesh_.boundary()[patchi].faceCells();
        const vectorField& Sp = Sf.boundaryField()[patchi];
        const scalarField& magSp = magSf.boundaryField()[patchi];
        const scalarField& fp = flux.boundaryField()[patchi];
        forAll(fp, i)
        {
            if (first)
            {
                Minv[fc[i]] += sqr(Sp[i])/magSp[i];
            }
            b[fc[i]] += Sp[i]/magSp[i]*fp[i];
        }
    }
    if (first)
    {
        invertInPlane(Minv, mesh_);
    }

    tmp<volVectorField> tU
    (
        new volVectorField
        (
            IOobject("reconstruct(" + flux.name() + ')', mesh_.time().timeName(), mesh_),
            mesh_,
            dimensioned<vector>(flux.dimensions()/dimArea, Zero),
            extrapolatedCalculatedFvPatchField<vector>::typeName
        )
    );
    tU.ref().primitiveFieldRef() = Minv & b;
    tU.ref().correctBoundaryConditions();
    return tU;
}


// ************************************************************************* //
