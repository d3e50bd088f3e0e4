/*---------------------------------------------------------------------------*\
    splitVelocity: the momentum source as face forces. The line integrals of the
    particles' source along the face segments turned into face forces (the analogue
    of snGrad(p)|S_f|), their share of phiHbyA and of the momentum equation (through
    the cell-centred fits of faceFits.H).
\*---------------------------------------------------------------------------*/

#include "splitVelocity.H"
#include "profiling.H"
#include <vector>

// The library's slices and point lists, unqualified (vpmLibrary.H)
namespace Foam { using namespace vpmLibrary; }

// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

void Foam::splitVelocity::evaluateCellAcceleration()
{
    addProfiling(splitVelocity, "splitVelocity::evaluateCellAcceleration");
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
    addProfiling(splitVelocity, "splitVelocity::faceSources");
    const label nSeg = segments_->size();
    std::vector<double> ua(nSeg), va(nSeg), ub(nSeg), vb(nSeg), lineIntegral(nSeg);
    segments_->ends(*UtildePtr_, ua, va, ub, vb);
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
                    segments_->set(), input(ua), input(va), input(ub), input(vb),
                    output(lineIntegral)
                );
                if (laplacian_)
                {
                    solver().segment_set_laplacian
                    (
                        segments_->set(), output(laplacianIntegral)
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
                    segments_->set(), input(ua), input(va), input(ub), input(vb),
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
    segments_->toFaces(lineIntegral, *faceForcePtr_);
    if (faceLaplacianPtr_.valid())
    {
        segments_->toFaces(laplacianIntegral, *faceLaplacianPtr_);
    }
}


Foam::tmp<Foam::surfaceScalarField> Foam::splitVelocity::momentumFaceForce
(
    const surfaceScalarField& rhof,
    const volScalarField& muEff
) const
{
    addProfiling(splitVelocity, "splitVelocity::momentumFaceForce");
    if (!faceLaplacianPtr_.valid())
    {
        return rhof*faceForce();
    }
    return rhof*faceForce() + fvc::interpolate(muEff)*faceLaplacianPtr_();
}


void Foam::splitVelocity::writeCellForceChecks
(
    const volVectorField& cellF,
    const surfaceScalarField& faceForce
) const
{
    cellF.write();
    volVectorField reconstructed(fits_->reconstructFlux(faceForce));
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


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::splitVelocity::updateSources()
{
    addProfiling(splitVelocity, "splitVelocity::updateSources");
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
    addProfiling(splitVelocity, "splitVelocity::updateMomentumForce");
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
        cellMomentumForcePtr_.reset(fits_->cellForce(*momentumForcePtr_).ptr());
        if (debug && mesh_.time().writeTime())
        {
            writeCellForceChecks(*cellMomentumForcePtr_, *momentumForcePtr_);
        }
    }
}


Foam::tmp<Foam::volVectorField> Foam::splitVelocity::momentumForce
(
    const volScalarField& p
) const
{
    addProfiling(splitVelocity, "splitVelocity::momentumForce");
    if (!active())
    {
        return -fvc::grad(p);
    }
    if (!rho_)
    {
        // The particle source as a face force (reconstructed), the pressure by its
        // cell gradient as in stock pisoFoam (see addForce)
        return fits_->reconstructFlux(faceForce()) - fvc::grad(p);
    }
    if (gaussGradp_)
    {
        return *cellMomentumForcePtr_ - fvc::grad(p);
    }
    return fits_->reconstructFlux(*momentumForcePtr_ - fvc::snGrad(p)*mesh_.magSf());
}


void Foam::splitVelocity::addToPhiHbyA
(
    surfaceScalarField& phiHbyA,
    const surfaceScalarField& rAUf
) const
{
    addProfiling(splitVelocity, "splitVelocity::addToPhiHbyA");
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
    Ut += rAU*fits_->reconstructFlux(rAUf*faceForce()/rAUf);
}


// ************************************************************************* //
