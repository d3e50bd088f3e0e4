/*---------------------------------------------------------------------------*\
    splitVelocity: seeding (Eqs. 26-33). The seeding line and the cells it reads, the
    mesh vorticity there, and the transfer of the new particles' velocity and flux
    out of u~ and phi~.
\*---------------------------------------------------------------------------*/

#include "splitVelocity.H"
#include "emptyFvPatch.H"
#include <vector>

// The library's slices and point lists, unqualified (vpmLibrary.H)
namespace Foam { using namespace vpmLibrary; }

// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

void Foam::splitVelocity::createSeeding()
{
    if (Pstream::parRun())
    {
        // The line's cells would have to be gathered from every rank and seeded alike
        // on all (issue 19, not built yet): refused rather than seeded per rank
        FatalErrorInFunction
            << "[seeding] in " << configFile(mesh_.time()) << " with -parallel: seeding"
            << " runs serially only for now. Run this case serially, or remove"
            << " [seeding] to run it in parallel"
            << exit(FatalError);
    }
    // Cell sizes sqrt(V/depth) of the one-cell-thick 2D mesh: the library's test of
    // whether the line lies in the mesh
    const scalar depth = mesh_.bounds().span().z();
    scalarField size(sqrt(mesh_.V().field()/depth));
    std::vector<double> x, y;
    xy(mesh_.C().primitiveField(), x, y);
    const rust::Vec<size_t> band
    (
        call
        (
            "seeding line",
            [&]{ return solver().seeding_create(input(x), input(y), input(size)); }
        )
    );
    seedBand_.setSize(label(band.size()));
    forAll(seedBand_, i)
    {
        seedBand_[i] = label(band[i]);
    }
    Info<< "splitVelocity: seeding line reads the vorticity of " << band.size()
        << " cells" << endl;
}


Foam::scalar Foam::splitVelocity::curlZ(const label celli) const
{
    // Gauss linear, as fvc::curl, on one cell: (1/V) sum_f S_f x u~_f
    const volVectorField& Ut = *UtildePtr_;
    const cell& faces = mesh_.cells()[celli];
    const surfaceScalarField& w = mesh_.weights();
    scalar sum = 0;
    for (const label facei : faces)
    {
        vector Uf, Sf;
        if (mesh_.isInternalFace(facei))
        {
            const label o = mesh_.owner()[facei], n = mesh_.neighbour()[facei];
            Uf = w[facei]*Ut[o] + (1 - w[facei])*Ut[n];
            Sf = mesh_.Sf()[facei]*(o == celli ? 1 : -1);
        }
        else
        {
            const label patchi = mesh_.boundaryMesh().whichPatch(facei);
            const fvPatch& fp = mesh_.boundary()[patchi];
            if (isA<emptyFvPatch>(fp))
            {
                continue;
            }
            const label i = facei - fp.start();
            Uf = Ut.boundaryField()[patchi][i];
            Sf = mesh_.Sf().boundaryField()[patchi][i];
        }
        sum += Sf.x()*Uf.y() - Sf.y()*Uf.x();
    }
    return sum/mesh_.V()[celli];
}


void Foam::splitVelocity::seedingReference()
{
    // The relative threshold refers to the vortex peak on the mesh at the start
    const scalar peak =
        gMax(mag(fvc::curl(*UtildePtr_)().primitiveField().component(vector::Z))());
    call("seeding reference", [&]{ solver().seeding_reference(peak); });
    Info<< "splitVelocity: seeding threshold relative to |curl Utilde|max = " << peak
        << " 1/s at the start" << endl;
}


void Foam::splitVelocity::transferSeeded()
{
    // Transfer: u^ and phi^ with the new particles; u~ and phi~ lose the difference,
    // at every stored time level, so u = u~ + u^ and the total flux do not change
    const vectorField UhatBefore(UhatPtr_().primitiveField());
    const surfaceScalarField phiHatBefore("phiHatBefore", *phiHatPtr_);
    evaluate(mesh_.time().value(), false);
    const vectorField dUhat(UhatPtr_().primitiveField() - UhatBefore);
    surfaceScalarField dPhi("dPhiHat", *phiHatPtr_ - phiHatBefore);
    if (rho_)
    {
        dPhi = fvc::interpolate(*rho_)*dPhi;
    }

    volVectorField& Ut = *UtildePtr_;
    surfaceScalarField& phiT = *phiTildePtr_;
    for (label level = 0; level <= Ut.nOldTimes(); ++level)
    {
        volVectorField& Ul = level == 0 ? Ut : (level == 1 ? Ut.oldTime() : Ut.oldTime().oldTime());
        Ul.primitiveFieldRef() -= dUhat;
    }
    for (label level = 0; level <= phiT.nOldTimes(); ++level)
    {
        surfaceScalarField& phil =
            level == 0 ? phiT : (level == 1 ? phiT.oldTime() : phiT.oldTime().oldTime());
        phil -= dPhi;
    }
    constrainUtilde();
    Ut.correctBoundaryConditions();
    constrainFlux(phiT);

    // The transfer's own check: u~ + u^ is still u
    transferError_ =
        gMax(mag(Ut.primitiveField() + UhatPtr_().primitiveField() - U_.primitiveField())())
       /max(gMax(mag(U_.primitiveField())()), VSMALL);
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::splitVelocity::seed()
{
    seededNow_ = 0;
    seedTime_ = 0;
    if (!active() || !seeding_)
    {
        return;
    }
    const Time& runTime = mesh_.time();
    const size_t step = size_t(runTime.timeIndex());
    if (!call("seeding due", [&]{ return solver().seeding_due(step); }))
    {
        return;
    }
    clockTime clock;

    // The mesh's own vorticity, curl u~ (what the particles do not carry yet), at the
    // cells next to the line
    std::vector<double> omega(seedBand_.size());
    forAll(seedBand_, i)
    {
        omega[i] = curlZ(seedBand_[i]);
    }
    const size_t seeded = call
    (
        "seeding",
        [&]{ return solver().seed(runTime.deltaTValue(), input(omega)); }
    );
    seededNow_ = label(seeded);
    if (seeded > 0)
    {
        transferSeeded();
    }
    seedTime_ = clock.elapsedTime();
    stepLibraryTime_ += seedTime_;
    totalLibraryTime_ += seedTime_;
}


// ************************************************************************* //
