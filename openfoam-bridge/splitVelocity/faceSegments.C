/*---------------------------------------------------------------------------*\
    faceSegments: the segments of the momentum source's line integrals. See
    faceSegments.H.
\*---------------------------------------------------------------------------*/

#include "faceSegments.H"
#include "processorFvPatch.H"
#include "processorFaces.H"

// The library's slices and point lists, unqualified (vpmLibrary.H)
namespace Foam { using namespace vpmLibrary; }

// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::faceSegments::faceSegments(const volScalarField& p, vpm::Solver& solver)
:
    mesh_(p.mesh()),
    set_(0)
{
    // Segments owner -> neighbour of internal faces, and owner -> face centre on
    // fixed-pressure patches (elsewhere the velocity condition fixes the flux)
    const labelUList& own = mesh_.owner();
    const labelUList& nei = mesh_.neighbour();
    const volVectorField& C = mesh_.C();
    DynamicList<point> a, b;
    DynamicList<label> segPatch, segFace;
    forAll(nei, facei)
    {
        a.append(C[own[facei]]);
        b.append(C[nei[facei]]);
        segPatch.append(-1);
        segFace.append(facei);
    }
    forAll(mesh_.boundary(), patchi)
    {
        const fvPatch& fp = mesh_.boundary()[patchi];
        if (isA<processorFvPatch>(fp))
        {
            // An internal face of the whole mesh: owner -> the neighbour rank's cell
            // centre (processorFvPatch::delta)
            const labelUList& fc = fp.faceCells();
            const vectorField d(fp.delta());
            forAll(fc, i)
            {
                a.append(C[fc[i]]);
                b.append(C[fc[i]] + d[i]);
                segPatch.append(patchi);
                segFace.append(i);
            }
            continue;
        }
        if (fp.coupled())
        {
            FatalErrorInFunction
                << "patch " << fp.name() << ": coupled patches other than processor"
                << " ones (cyclic...) are not supported by the split-velocity method yet"
                << exit(FatalError);
        }
        if (!p.boundaryField()[patchi].fixesValue())
        {
            continue;
        }
        const labelUList& fc = fp.faceCells();
        forAll(fc, i)
        {
            a.append(C[fc[i]]);
            b.append(fp.Cf()[i]);
            segPatch.append(patchi);
            segFace.append(i);
        }
    }
    patch_.transfer(segPatch);
    face_.transfer(segFace);
    std::vector<double> x, y, bx, by;
    xy(a, x, y);
    xy(b, bx, by);
    set_ = vpmLibrary::call
    (
        mesh_.time(),
        "face segments",
        [&]
        {
            return solver.segment_set_create
            (
                input(x), input(y), input(bx), input(by)
            );
        }
    );
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::faceSegments::ends
(
    const volVectorField& Ut,
    std::vector<double>& ua,
    std::vector<double>& va,
    std::vector<double>& ub,
    std::vector<double>& vb
) const
{
    const labelUList& own = mesh_.owner();
    const labelUList& nei = mesh_.neighbour();
    forAll(face_, s)
    {
        const label patchi = patch_[s];
        const label facei = face_[s];
        vector Ua, Ub;
        if (patchi < 0)
        {
            Ua = Ut[own[facei]];
            Ub = Ut[nei[facei]];
        }
        else
        {
            // (on a processor patch the values are the neighbour's cells')
            Ua = Ut[mesh_.boundary()[patchi].faceCells()[facei]];
            Ub = Ut.boundaryField()[patchi][facei];
        }
        ua[s] = Ua.x();
        va[s] = Ua.y();
        ub[s] = Ub.x();
        vb[s] = Ub.y();
    }
}


void Foam::faceSegments::toFaces
(
    const std::vector<double>& lineIntegral,
    surfaceScalarField& faceValue
) const
{
    faceValue = dimensionedScalar(faceValue.dimensions(), Zero);
    const surfaceScalarField& magSf = mesh_.magSf();
    const surfaceScalarField& nonOrthDeltaCoeffs = mesh_.nonOrthDeltaCoeffs();
    forAll(face_, s)
    {
        const label patchi = patch_[s];
        const label facei = face_[s];
        if (patchi < 0)
        {
            faceValue[facei] =
                lineIntegral[s]*nonOrthDeltaCoeffs[facei]*magSf[facei];
        }
        else
        {
            // A processor face's coefficient as an internal face's
            const fvPatch& fp = mesh_.boundary()[patchi];
            const scalar deltaCoeff = fp.coupled()
              ? nonOrthDeltaCoeffs.boundaryField()[patchi][facei]
              : fp.deltaCoeffs()[facei];
            faceValue.boundaryFieldRef()[patchi][facei] =
                lineIntegral[s]*deltaCoeff*fp.magSf()[facei];
        }
    }

    // Each side integrated a processor face's segment one way: both take half the
    // difference, F_A = (F_A - F_B)/2 = -F_B, one face force seen from either side
    // (x - y is -(y - x) to the bit)
    List<scalarField> patchValues(mesh_.boundary().size());
    forAll(patchValues, patchi)
    {
        if (mesh_.boundary()[patchi].coupled())
        {
            patchValues[patchi] = faceValue.boundaryField()[patchi];
        }
    }
    combineProcessorFaces
    (
        mesh_,
        patchValues,
        [](scalar& x, const scalar& y) { x = 0.5*(x - y); }
    );
    forAll(patchValues, patchi)
    {
        if (mesh_.boundary()[patchi].coupled())
        {
            faceValue.boundaryFieldRef()[patchi] = patchValues[patchi];
        }
    }
}


// ************************************************************************* //
