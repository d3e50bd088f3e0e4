/*---------------------------------------------------------------------------*\
    splitVelocity: the particle field on the mesh. The library's point and segment
    sets, the particles' advance with u~ sampled at each particle (particleSampler,
    which the library calls), and u^, phi^ (and the face sources' particle part)
    evaluated from them.
\*---------------------------------------------------------------------------*/

#include "splitVelocity.H"
#include "profiling.H"
#include "processorFaces.H"
#include <vector>

// The library's slices and point lists, unqualified (vpmLibrary.H)
namespace Foam { using namespace vpmLibrary; }

// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

void Foam::splitVelocity::createPointSets()
{
    std::vector<double> x, y;

    // Cell centres, then each face's points (faceFluxPoints): internal faces, then
    // each patch's in order (one set, so one FMM tree)
    faceFlux_.reset(new faceFluxPoints(mesh_, *dip_));
    pointField centres(mesh_.C().primitiveField());
    centres.append(faceFlux_->points());
    xy(centres, x, y);
    centreSet_ = call
    (
        "cell and face centres",
        [&]{ return solver().point_set_create(input(x), input(y), false); }
    );

    // Compressible: cell centres again, with grad u^ for the energy source's u~.s_m(u^)
    // (and cellForce's debug check)
    if (cellAcceleration_)
    {
        xy(mesh_.C().primitiveField(), x, y);
        cellSet_ = call
        (
            "cell centres with the gradient",
            [&]{ return solver().point_set_create(input(x), input(y), true); }
        );
    }
}


void Foam::splitVelocity::evaluate(scalar t, bool withSource)
{
    addProfiling(splitVelocity, "splitVelocity::evaluate");
    volVectorField& Uhat = *UhatPtr_;
    surfaceScalarField& phiHat = *phiHatPtr_;

    clockTime clock;

    // u^ at cell centres, then on the faces (phi^ and the boundary values of u^)
    call("cell and face centres", [&]{ solver().point_set_update(centreSet_, t); });
    const label nPoints = mesh_.nCells() + faceFlux_->points().size();
    std::vector<double> u(nPoints), v(nPoints);
    call("u^", [&]{ solver().point_set_velocity(centreSet_, output(u), output(v)); });
    // Each face's mean u^ (its centre's, or its Gauss points' mean), face by face
    // from nCells on
    faceFlux_->average(u, v, mesh_.nCells());
    phaseTime_[1] = clock.timeIncrement();
    forAll(Uhat, celli)
    {
        Uhat[celli] = vector(u[celli], v[celli], 0);
    }

    const surfaceVectorField& Sf = mesh_.Sf();
    label k = mesh_.nCells();
    forAll(phiHat, facei)
    {
        phiHat[facei] = u[k]*Sf[facei].x() + v[k]*Sf[facei].y();
        ++k;
    }
    List<vectorField> faceUhat(mesh_.boundary().size());
    forAll(mesh_.boundary(), patchi)
    {
        vectorField& values = faceUhat[patchi];
        values.setSize(Sf.boundaryField()[patchi].size());
        forAll(values, i)
        {
            values[i] = vector(u[k], v[k], 0);
            ++k;
        }
    }
    // Both sides of a processor face: the mean of their two evaluations, so that phi^
    // is one flux seen from either side (a + b is b + a to the bit)
    combineProcessorFaces
    (
        mesh_,
        faceUhat,
        [](vector& x, const vector& y) { x = 0.5*(x + y); }
    );
    forAll(mesh_.boundary(), patchi)
    {
        phiHat.boundaryFieldRef()[patchi] = faceUhat[patchi] & Sf.boundaryField()[patchi];
        // A processor patch's values are the neighbour's cells' (OpenFOAM's
        // convention), set by correctBoundaryConditions below
        if (!mesh_.boundary()[patchi].coupled())
        {
            Uhat.boundaryFieldRef()[patchi] == faceUhat[patchi];
        }
    }
    if (Pstream::parRun())
    {
        Uhat.correctBoundaryConditions();
    }

    if (!withSource)
    {
        return;
    }

    // The particle field along every face segment (and, compressible, at cell centres
    // with its gradient); the source then takes u~ from t^n
    clock.timeIncrement();
    call("face segments", [&]{ solver().segment_set_update(segments_->set(), t); });
    if (cellAcceleration_)
    {
        call
        (
            "cell centres with the gradient",
            [&]{ solver().point_set_update(cellSet_, t); }
        );
    }
    faceSources();
    phaseTime_[2] = clock.timeIncrement();
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::splitVelocity::correct()
{
    addProfiling(splitVelocity, "splitVelocity::correct");
    if (!active())
    {
        return;
    }
    // (a re-read fvSchemes or fvSolution has lost Utilde's entries taken from U's)
    inheritNumerics();
    clockTime clock;
    const Time& runTime = mesh_.time();
    const scalar dt = runTime.deltaTValue();
    const scalar t0 = runTime.value() - dt;

    // Particles move with u^_p + u~^n (Eq. 7)
    {
        // Compressible: the particles take u~ from the mass flux that carries the mesh's
        // density, reconstruct(phi~/rho_f), not the cell-centred u~. On a core one or two
        // cells wide the two differ by a radial pattern (the cell-centred u~ converged at
        // 1% of the core's rotation rate), which shrank the particle core by 10% over 50
        // core radii (docs/coupling.md, "Which u~ moves the particles")
        tmp<volVectorField> tUtParticles(*UtildePtr_);
        if (rho_)
        {
            tUtParticles = tmp<volVectorField>
            (
                new volVectorField("UtildeParticles", *UtildePtr_)
            );
            tUtParticles.ref().primitiveFieldRef() = fits_->reconstructFlux
            (
                *phiTildePtr_/fvc::interpolate(*rho_)
            )().primitiveField();
        }
        // Sampled through the mesh points (particleSampler.H)
        sampler_->setVelocity(tUtParticles());
        call("advance", [&]{ solver().advance(t0, dt, sampler_()); });
        phaseTime_[3] = sampler_->seconds();
        sampler_->clearVelocity();
    }
    phaseTime_[0] = clock.elapsedTime();
    dip_->clear();

    // u^, phi^ and the source at t^(n+1), with u~ of t^n in the source
    evaluate(runTime.value(), true);

    // The total velocity's boundary values at t^(n+1)
    U_.correctBoundaryConditions();
    constrainUtilde();

    stepLibraryTime_ = clock.elapsedTime();
    totalLibraryTime_ += stepLibraryTime_;
}


// ************************************************************************* //
