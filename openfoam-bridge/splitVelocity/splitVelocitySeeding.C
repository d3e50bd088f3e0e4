/*---------------------------------------------------------------------------*\
    splitVelocity: seeding (Eqs. 26-33). The seeding line and the cells it reads, the
    mesh vorticity there, and the transfer of the new particles' velocity and flux
    out of u~ and phi~.
\*---------------------------------------------------------------------------*/

#include "splitVelocity.H"
#include "profiling.H"
#include "emptyFvPatch.H"
#include "ListListOps.H"
#include <vector>

// The library's slices and point lists, unqualified (vpmLibrary.H)
namespace Foam { using namespace vpmLibrary; }

// * * * * * * * * * * * * * * * Local helpers * * * * * * * * * * * * * * * //

namespace
{

//- The processor patches' values of a field from the neighbours' cells, as
//  correctBoundaryConditions does them, without touching the other patches
void swapProcessorValues(Foam::volVectorField& vf)
{
    using namespace Foam;
    volVectorField::Boundary& bf = vf.boundaryFieldRef();
    const label nReq = Pstream::nRequests();
    forAll(bf, patchi)
    {
        if (bf[patchi].coupled())
        {
            bf[patchi].initEvaluate(Pstream::defaultCommsType);
        }
    }
    if (Pstream::defaultCommsType == Pstream::commsTypes::nonBlocking)
    {
        Pstream::waitRequests(nReq);
    }
    forAll(bf, patchi)
    {
        if (bf[patchi].coupled())
        {
            bf[patchi].evaluate(Pstream::defaultCommsType);
        }
    }
}

} // End anonymous namespace


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

void Foam::splitVelocity::createSeeding()
{
    // Cell sizes sqrt(V/depth) of the one-cell-thick 2D mesh: the library's test of
    // whether the line lies in the mesh
    const scalar depth = mesh_.bounds().span().z();
    pointField centres(mesh_.C().primitiveField());
    scalarField size(sqrt(mesh_.V().field()/depth));

    // Parallel: every rank sets the line up on the whole mesh's cells, rank by rank, so
    // that all find the same band and seed the same particles; each reads the band's
    // cells of its own (seedBand_ -1 for the others')
    label offset = 0;
    if (Pstream::parRun())
    {
        List<pointField> allCentres(Pstream::nProcs());
        List<scalarField> allSizes(Pstream::nProcs());
        allCentres[Pstream::myProcNo()] = centres;
        allSizes[Pstream::myProcNo()] = size;
        Pstream::gatherList(allCentres);
        Pstream::scatterList(allCentres);
        Pstream::gatherList(allSizes);
        Pstream::scatterList(allSizes);
        for (label proci = 0; proci < Pstream::myProcNo(); ++proci)
        {
            offset += allCentres[proci].size();
        }
        centres = ListListOps::combine<pointField>(allCentres, accessOp<pointField>());
        size = ListListOps::combine<scalarField>(allSizes, accessOp<scalarField>());
    }
    std::vector<double> x, y;
    xy(centres, x, y);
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
        const label celli = label(band[i]) - offset;
        seedBand_[i] = celli >= 0 && celli < mesh_.nCells() ? celli : -1;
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
            if (fp.coupled())
            {
                // A processor patch's values are the neighbour's cells': the face value
                // as an internal face's
                const scalar wf = w.boundaryField()[patchi][i];
                Uf = wf*Ut[celli] + (1 - wf)*Uf;
            }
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
        if (level > 0 && Pstream::parRun())
        {
            // An old time's processor values are the neighbour's cells' (ddtCorr
            // interpolates it to the faces): swapped again, the other patches as they are
            swapProcessorValues(Ul);
        }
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
    addProfiling(splitVelocity, "splitVelocity::seed");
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
    scalarList omega(seedBand_.size(), Zero);
    forAll(seedBand_, i)
    {
        if (seedBand_[i] >= 0)
        {
            omega[i] = curlZ(seedBand_[i]);
        }
    }
    if (Pstream::parRun())
    {
        // Each band cell is one rank's: the sum is its value to the bit
        Pstream::listCombineGather(omega, plusEqOp<scalar>());
        Pstream::listCombineScatter(omega);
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
