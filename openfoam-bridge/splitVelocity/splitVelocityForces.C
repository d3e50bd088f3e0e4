/*---------------------------------------------------------------------------*\
    splitVelocity: the momentum source as face forces. The line integrals of the
    particles' source along the face segments turned into face forces (the analogue
    of snGrad(p)|S_f|), their share of phiHbyA, and the two cell-centred fits of a
    face force or flux: cellForce and reconstructFlux.
\*---------------------------------------------------------------------------*/

#include "splitVelocity.H"
#include "extrapolatedCalculatedFvPatchField.H"
#include <vector>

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

void Foam::splitVelocity::segmentEndsUtilde
(
    std::vector<double>& ua,
    std::vector<double>& va,
    std::vector<double>& ub,
    std::vector<double>& vb
) const
{
    const volVectorField& Ut = *UtildePtr_;
    const labelUList& own = mesh_.owner();
    const labelUList& nei = mesh_.neighbour();
    forAll(segmentFace_, s)
    {
        const label patchi = segmentPatch_[s];
        const label facei = segmentFace_[s];
        vector Ua, Ub;
        if (patchi < 0)
        {
            Ua = Ut[own[facei]];
            Ub = Ut[nei[facei]];
        }
        else
        {
            Ua = Ut[mesh_.boundary()[patchi].faceCells()[facei]];
            Ub = Ut.boundaryField()[patchi][facei];
        }
        ua[s] = Ua.x();
        va[s] = Ua.y();
        ub[s] = Ub.x();
        vb[s] = Ub.y();
    }
}


void Foam::splitVelocity::evaluateCellAcceleration()
{
    const volVectorField& Ut = *UtildePtr_;
    const label nCells = mesh_.nCells();
    std::vector<double> uc(nCells), vc(nCells), ax(nCells), ay(nCells);
    forAll(Ut, celli)
    {
        uc[celli] = Ut[celli].x();
        vc[celli] = Ut[celli].y();
    }
    call
    (
        "cell acceleration",
        [&]
        {
            solver().point_set_acceleration
            (
                cellSet_, input(uc), input(vc), output(ax), output(ay)
            );
        }
    );
    volVectorField::Internal& a = *accelerationPtr_;
    forAll(a, celli)
    {
        a[celli] = vector(ax[celli], ay[celli], 0);
    }
}


void Foam::splitVelocity::faceSources()
{
    const label nSeg = segmentFace_.size();
    std::vector<double> ua(nSeg), va(nSeg), ub(nSeg), vb(nSeg), lineIntegral(nSeg);
    segmentEndsUtilde(ua, va, ub, vb);
    std::vector<double> laplacianIntegral(rho_ && laplacian_ ? nSeg : 0);
    if (rho_)
    {
        // The inviscid acceleration and Lap(u^) apart: rho and mu_eff vary
        call
        (
            "face sources",
            [&]
            {
                solver().segment_set_acceleration
                (
                    segmentSet_, input(ua), input(va), input(ub), input(vb),
                    output(lineIntegral)
                );
                if (laplacian_)
                {
                    solver().segment_set_laplacian
                    (
                        segmentSet_, output(laplacianIntegral)
                    );
                }
            }
        );
    }
    else
    {
        call
        (
            "face sources",
            [&]
            {
                solver().segment_set_sources
                (
                    segmentSet_, input(ua), input(va), input(ub), input(vb),
                    output(lineIntegral)
                );
            }
        );
    }
    if (cellAcceleration_)
    {
        evaluateCellAcceleration();
    }

    // Face force = (integral of f along the segment) x deltaCoeff x |S_f|: what
    // snGrad(p)|S_f| is for p, with the coefficients the pressure Laplacian uses
    toFaces(lineIntegral, *faceForcePtr_);
    if (faceLaplacianPtr_.valid())
    {
        toFaces(laplacianIntegral, *faceLaplacianPtr_);
    }
}


void Foam::splitVelocity::toFaces
(
    const std::vector<double>& lineIntegral,
    surfaceScalarField& faceValue
) const
{
    faceValue = dimensionedScalar(faceValue.dimensions(), Zero);
    const surfaceScalarField& magSf = mesh_.magSf();
    const surfaceScalarField& nonOrthDeltaCoeffs = mesh_.nonOrthDeltaCoeffs();
    forAll(segmentFace_, s)
    {
        const label patchi = segmentPatch_[s];
        const label facei = segmentFace_[s];
        if (patchi < 0)
        {
            faceValue[facei] =
                lineIntegral[s]*nonOrthDeltaCoeffs[facei]*magSf[facei];
        }
        else
        {
            const fvPatch& fp = mesh_.boundary()[patchi];
            faceValue.boundaryFieldRef()[patchi][facei] =
                lineIntegral[s]*fp.deltaCoeffs()[facei]*fp.magSf()[facei];
        }
    }
}


Foam::tmp<Foam::surfaceScalarField> Foam::splitVelocity::momentumFaceForce
(
    const surfaceScalarField& rhof,
    const volScalarField& muEff
) const
{
    if (!faceLaplacianPtr_.valid())
    {
        return rhof*faceForce();
    }
    return rhof*faceForce() + fvc::interpolate(muEff)*faceLaplacianPtr_();
}


const Foam::symmTensorField& Foam::splitVelocity::cellForceInverse() const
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
        if (fp.coupled() || !p_.boundaryField()[patchi].fixesValue())
        {
            continue;
        }
        const labelUList& fc = fp.faceCells();
        forAll(fc, i)
        {
            const vector d = fp.Cf()[i] - C[fc[i]];
            M[fc[i]] += fp.magSf()[i]*sqr(d)/magSqr(d);
        }
    }
    invertInPlane(M, mesh_);
    return M;
}


void Foam::splitVelocity::writeCellForceChecks
(
    const volVectorField& cellF,
    const surfaceScalarField& faceForce
) const
{
    cellF.write();
    volVectorField reconstructed(reconstructFlux(faceForce));
    reconstructed.rename("vpmCellForceReconstruct");
    reconstructed.write();
    if (rho_ && accelerationPtr_.valid())
    {
        volVectorField rhoA
        (
            IOobject("vpmCellRhoA", mesh_.time().timeName(), mesh_),
            mesh_,
            dimensionedVector(faceForce.dimensions()/dimArea, Zero)
        );
        rhoA.primitiveFieldRef() = rho_->primitiveField()*accelerationPtr_().field();
        rhoA.write();
    }
}


Foam::tmp<Foam::volVectorField> Foam::splitVelocity::cellForce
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
        if (fp.coupled() || !p_.boundaryField()[patchi].fixesValue())
        {
            continue;
        }
        const labelUList& fc = fp.faceCells();
        const scalarField& Fp = faceForce.boundaryField()[patchi];
        forAll(fc, i)
        {
            const vector d = fp.Cf()[i] - C[fc[i]];
            b[fc[i]] += Fp[i]/fp.deltaCoeffs()[i]/magSqr(d)*d;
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
    if (debug && mesh_.time().writeTime())
    {
        writeCellForceChecks(tF(), faceForce);
    }
    return tF;
}


Foam::tmp<Foam::volVectorField> Foam::splitVelocity::reconstructFlux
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


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::splitVelocity::updateSources()
{
    if (!active())
    {
        return;
    }
    clockTime clock;
    faceSources();
    const scalar t = clock.elapsedTime();
    phaseTime_[2] += t;
    stepLibraryTime_ += t;
    totalLibraryTime_ += t;
}


void Foam::splitVelocity::updateMomentumForce
(
    const volScalarField& muEff,
    const bool gaussGradp
)
{
    if (!active())
    {
        return;
    }
    // The particle source rho a + mu_eff Lap(Uhat) as a face force beside snGrad(p), as
    // buoyancy, with this corrector's rho and mu_eff
    momentumForcePtr_.reset(momentumFaceForce(fvc::interpolate(*rho_), muEff).ptr());

    // With splitPressureGradient gauss, also on the cell-centred Utilde, by the least
    // squares fit of cellForce: fvc::reconstruct of the face force (the default's) grew
    // 1e4-fold on the BVI airfoil's leading-edge cells, whose face normals are nearly
    // parallel, and heated them until the run stopped
    gaussGradp_ = gaussGradp;
    cellMomentumForcePtr_.clear();
    if (gaussGradp_)
    {
        cellMomentumForcePtr_.reset(cellForce(*momentumForcePtr_).ptr());
    }
}


Foam::tmp<Foam::volVectorField> Foam::splitVelocity::momentumForce
(
    const volScalarField& p
) const
{
    if (!active())
    {
        return -fvc::grad(p);
    }
    if (!rho_)
    {
        // The particle source as a face force (reconstructed), the pressure by its
        // cell gradient as in stock pisoFoam (see addForce)
        return reconstructFlux(faceForce()) - fvc::grad(p);
    }
    if (gaussGradp_)
    {
        return *cellMomentumForcePtr_ - fvc::grad(p);
    }
    return reconstructFlux(*momentumForcePtr_ - fvc::snGrad(p)*mesh_.magSf());
}


void Foam::splitVelocity::addToPhiHbyA
(
    surfaceScalarField& phiHbyA,
    const surfaceScalarField& rAUf
) const
{
    if (!active())
    {
        return;
    }
    if (!rho_)
    {
        phiHbyA += rAUf*faceForce();
        constrainFlux(phiHbyA);
        return;
    }
    addHatFlux(phiHbyA, fvc::interpolate(*rho_));
    phiHbyA += rAUf*(*momentumForcePtr_);
}


void Foam::splitVelocity::addForce
(
    volVectorField& Ut,
    const volScalarField& rAU
) const
{
    if (!active())
    {
        return;
    }
    // The pressure by its cell gradient, as stock pisoFoam (the caller's HbyA -
    // rAU grad(p)); only the particles' face force is reconstructed.
    // reconstruct(-pEqn.flux()/rAUf) (the buoyant-solver form) is the same on uniform
    // Cartesian cells, but on non-orthogonal ones it amplified round-off exponentially
    // even without particles (cases/naca0021-seeding/README.md, "Solver change").
    // The face force is the one phiHbyA carries divided back, (rAU_f F)/rAU_f, as this
    // term has always been computed; F itself differs from it by round-off.
    const surfaceScalarField rAUf(fvc::interpolate(rAU));
    Ut += rAU*reconstructFlux(rAUf*faceForce()/rAUf);
}


// ************************************************************************* //
