/*---------------------------------------------------------------------------*\
    The split-velocity method for incompressible solvers; see splitVelocity.H.
\*---------------------------------------------------------------------------*/

#include "splitVelocity.H"
#include "basicSymmetryFvPatchField.H"
#include "zeroGradientFvPatchField.H"
#include "fixedValueFvPatchField.H"
#include "OFstream.H"
#include "interpolationCellPoint.H"
#include "emptyFvPatch.H"
#include "extrapolatedCalculatedFvPatchField.H"

#include <cmath>
#include <vector>

// * * * * * * * * * * * * * * * Local helpers * * * * * * * * * * * * * * * //

namespace
{

//- What the particle sampler needs: u~ interpolated from the cell centres and the mesh
//  points (volPointInterpolation), continuous across the faces, and the mid-plane z of
//  the 2D mesh
struct meshSampler
{
    const Foam::meshSearch& search;
    const Foam::interpolationCellPoint<Foam::vector>& Utilde;
    Foam::scalar z;
    //- Time spent sampling [s]
    mutable double seconds;
};

//- vpm_sampler: u~ at the points, inside = 0 where no cell holds the point
extern "C" int sampleUtilde
(
    void* ctx,
    size_t n,
    const double* x,
    const double* y,
    double* u,
    double* v,
    unsigned char* inside
)
{
    const meshSampler& s = *static_cast<const meshSampler*>(ctx);
    Foam::clockTime clock;
    Foam::label seed = -1;
    for (size_t k = 0; k < n; ++k)
    {
        const Foam::point pt(x[k], y[k], s.z);
        // Particles come in lattice order, so a walk from the previous particle's cell
        // is short; the octree answers the first point and points outside the mesh
        Foam::label celli = seed < 0 ? -1 : s.search.findCell(pt, seed, false);
        if (celli < 0)
        {
            celli = s.search.findCell(pt, -1, true);
        }
        seed = celli < 0 ? seed : celli;
        if (celli < 0)
        {
            u[k] = v[k] = 0;
            inside[k] = 0;
            continue;
        }
        const Foam::vector Ut = s.Utilde.interpolate(pt, celli);
        u[k] = Ut.x();
        v[k] = Ut.y();
        inside[k] = 1;
    }
    s.seconds += clock.elapsedTime();
    return 0;
}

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

void Foam::splitVelocity::check(int status, const char* what) const
{
    if (status != VPM_OK)
    {
        FatalErrorInFunction
            << "vortex particle library, " << what << ": " << vpm_last_error()
            << nl << "    (time " << mesh_.time().timeName() << ")"
            << exit(FatalError);
    }
}


void Foam::splitVelocity::xy
(
    const UList<point>& pts,
    std::vector<double>& x,
    std::vector<double>& y
)
{
    x.resize(pts.size());
    y.resize(pts.size());
    forAll(pts, i)
    {
        x[i] = pts[i].x();
        y[i] = pts[i].y();
    }
}


Foam::wordList Foam::splitVelocity::UtildePatchTypes()
{
    const volVectorField::Boundary& Ub = U_.boundaryField();
    wordList types(Ub.size());
    forAll(Ub, patchi)
    {
        const fvPatchVectorField& pf = Ub[patchi];
        // The fixedValue family (noSlip, uniformFixedValue, timeVaryingMapped...); mixed
        // conditions such as inletOutlet also "fix values" but switch per face: unsupported
        if (isA<fixedValueFvPatchVectorField>(pf))
        {
            types[patchi] = "fixedValue";
            fixedValuePatches_.append(patchi);
        }
        else if (isA<zeroGradientFvPatchVectorField>(pf))
        {
            types[patchi] = zeroGradientFvPatchVectorField::typeName;
        }
        else if (isA<basicSymmetryFvPatchField<vector>>(pf))
        {
            types[patchi] = pf.type();
            slipPatches_.append(patchi);
        }
        else if (polyPatch::constraintType(pf.patch().patch().type()))
        {
            types[patchi] = pf.type();
        }
        else
        {
            FatalErrorInFunction
                << "patch " << pf.patch().name() << ": velocity condition '"
                << pf.type() << "' is not supported by the split-velocity method."
                << nl << "    Supported: the fixedValue family, zeroGradient,"
                << " slip/symmetry/symmetryPlane, and constraint patches."
                << exit(FatalError);
        }
    }
    return types;
}


void Foam::splitVelocity::createSets()
{
    std::vector<double> x, y;

    // Cell centres, then face centres: internal, then each patch in order (one set, so
    // one FMM tree)
    pointField centres(mesh_.C().primitiveField());
    centres.append(mesh_.Cf().primitiveField());
    forAll(mesh_.boundary(), patchi)
    {
        centres.append(mesh_.Cf().boundaryField()[patchi]);
    }
    xy(centres, x, y);
    check
    (
        vpm_point_set_create(vpm_, x.size(), x.data(), y.data(), 0, &centreSet_),
        "cell and face centres"
    );

    // Compressible: cell centres again, with grad u^ for the energy source's u~.s_m(u^)
    // (and cellForce's debug check)
    if (cellAcceleration_)
    {
        xy(mesh_.C().primitiveField(), x, y);
        check
        (
            vpm_point_set_create
            (
                vpm_, x.size(), x.data(), y.data(), VPM_WANT_GRADIENT, &cellSet_
            ),
            "cell centres with the gradient"
        );
    }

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
        if (fp.coupled())
        {
            FatalErrorInFunction
                << "patch " << fp.name() << ": coupled patches (cyclic, processor)"
                << " are not supported by the split-velocity method yet"
                << exit(FatalError);
        }
        if (!p_.boundaryField()[patchi].fixesValue())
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
    segmentPatch_.transfer(segPatch);
    segmentFace_.transfer(segFace);
    std::vector<double> bx, by;
    xy(a, x, y);
    xy(b, bx, by);
    check
    (
        vpm_segment_set_create
        (
            vpm_, x.size(), x.data(), y.data(), bx.data(), by.data(), &segmentSet_
        ),
        "face segments"
    );
}


void Foam::splitVelocity::createSeeding()
{
    // Cell sizes sqrt(V/depth) of the one-cell-thick 2D mesh: the library's test of
    // whether the line lies in the mesh
    const scalar depth = mesh_.bounds().span().z();
    scalarField size(sqrt(mesh_.V().field()/depth));
    std::vector<double> x, y;
    xy(mesh_.C().primitiveField(), x, y);
    size_t nBand = 0;
    check
    (
        vpm_seeding_create(vpm_, x.size(), x.data(), y.data(), size.cdata(), &nBand),
        "seeding line"
    );
    std::vector<size_t> band(nBand);
    check(vpm_seeding_band(vpm_, nBand, band.data()), "seeding band");
    seedBand_.setSize(nBand);
    forAll(seedBand_, i)
    {
        seedBand_[i] = label(band[i]);
    }
    Info<< "splitVelocity: seeding line reads the vorticity of " << nBand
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


void Foam::splitVelocity::seed()
{
    seededNow_ = 0;
    seedTime_ = 0;
    if (!active() || !seeding_)
    {
        return;
    }
    const Time& runTime = mesh_.time();
    int due = 0;
    check(vpm_seeding_due(vpm_, size_t(runTime.timeIndex()), &due), "seeding due");
    if (!due)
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
    size_t seeded = 0;
    check
    (
        vpm_seed(vpm_, runTime.deltaTValue(), omega.size(), omega.data(), &seeded),
        "seeding"
    );
    seededNow_ = label(seeded);
    if (seeded > 0)
    {
        // Transfer: u^ and phi^ with the new particles; u~ and phi~ lose the difference,
        // at every stored time level, so u = u~ + u^ and the total flux do not change
        const vectorField UhatBefore(UhatPtr_().primitiveField());
        const surfaceScalarField phiHatBefore("phiHatBefore", *phiHatPtr_);
        evaluate(runTime.value(), false);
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
    seedTime_ = clock.elapsedTime();
    stepLibraryTime_ += seedTime_;
    totalLibraryTime_ += seedTime_;
}


void Foam::splitVelocity::evaluate(scalar t, bool withSource)
{
    volVectorField& Uhat = *UhatPtr_;
    surfaceScalarField& phiHat = *phiHatPtr_;

    clockTime clock;

    // u^ at cell centres, then at face centres (phi^ and the boundary values of u^)
    check(vpm_point_set_update(vpm_, centreSet_, t), "cell and face centres");
    label nPoints = mesh_.nCells() + mesh_.nInternalFaces();
    forAll(mesh_.boundary(), patchi)
    {
        // Empty patches have no face values
        nPoints += mesh_.Cf().boundaryField()[patchi].size();
    }
    std::vector<double> u(nPoints), v(nPoints);
    check(vpm_point_set_velocity(vpm_, centreSet_, u.size(), u.data(), v.data()), "u^");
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
    forAll(mesh_.boundary(), patchi)
    {
        fvsPatchScalarField& phip = phiHat.boundaryFieldRef()[patchi];
        fvPatchVectorField& Up = Uhat.boundaryFieldRef()[patchi];
        const vectorField& Sp = Sf.boundaryField()[patchi];
        vectorField values(Sp.size());
        forAll(Sp, i)
        {
            values[i] = vector(u[k], v[k], 0);
            ++k;
        }
        phip = values & Sp;
        Up == values;
    }

    if (!withSource)
    {
        return;
    }

    // The particle field along every face segment (and, compressible, at cell centres
    // with its gradient); the source then takes u~ from t^n
    clock.timeIncrement();
    check(vpm_segment_set_update(vpm_, segmentSet_, t), "face segments");
    if (cellAcceleration_)
    {
        check(vpm_point_set_update(vpm_, cellSet_, t), "cell centres with the gradient");
    }
    faceSources();
    phaseTime_[2] = clock.timeIncrement();
}


void Foam::splitVelocity::faceSources()
{
    const volVectorField& Ut = *UtildePtr_;
    const label nSeg = segmentFace_.size();
    std::vector<double> ua(nSeg), va(nSeg), ub(nSeg), vb(nSeg), lineIntegral(nSeg);
    const labelUList& own = mesh_.owner();
    const labelUList& nei = mesh_.neighbour();
    for (label s = 0; s < nSeg; ++s)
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
    std::vector<double> laplacianIntegral(rho_ && laplacian_ ? nSeg : 0);
    if (rho_)
    {
        // The inviscid acceleration and Lap(u^) apart: rho and mu_eff vary
        check
        (
            vpm_segment_set_acceleration
            (
                vpm_, segmentSet_, nSeg, ua.data(), va.data(), ub.data(), vb.data(),
                lineIntegral.data(), laplacian_ ? laplacianIntegral.data() : nullptr
            ),
            "face sources"
        );
    }
    else
    {
        check
        (
            vpm_segment_set_sources
            (
                vpm_, segmentSet_, nSeg, ua.data(), va.data(), ub.data(), vb.data(),
                lineIntegral.data()
            ),
            "face sources"
        );
    }
    if (cellAcceleration_)
    {
        const label nCells = mesh_.nCells();
        std::vector<double> uc(nCells), vc(nCells), ax(nCells), ay(nCells);
        forAll(Ut, celli)
        {
            uc[celli] = Ut[celli].x();
            vc[celli] = Ut[celli].y();
        }
        check
        (
            vpm_point_set_acceleration
            (
                vpm_, cellSet_, nCells, uc.data(), vc.data(), ax.data(), ay.data()
            ),
            "cell acceleration"
        );
        volVectorField::Internal& a = *accelerationPtr_;
        forAll(a, celli)
        {
            a[celli] = vector(ax[celli], ay[celli], 0);
        }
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


void Foam::splitVelocity::constrainUtilde()
{
    volVectorField& Ut = *UtildePtr_;
    for (const label patchi : fixedValuePatches_)
    {
        Ut.boundaryFieldRef()[patchi] ==
            U_.boundaryField()[patchi] - UhatPtr_().boundaryField()[patchi];
    }
}


// * * * * * * * * * * * * * Static Member Functions * * * * * * * * * * * * //

Foam::fileName Foam::splitVelocity::configFile(const Time& runTime)
{
    // Absolute, from the case the solver was started on (-case DIR, or the working
    // directory): constant() alone is the relative word "constant", which would be looked
    // up in the working directory and silently give the stock solver under -case. A
    // decomposed case's processor directories take the case's own file.
    const fileName local(runTime.path()/runTime.constant()/"vpmProperties.toml");
    if (isFile(local) || !runTime.processorCase())
    {
        return local;
    }
    return runTime.globalPath()/runTime.constant()/"vpmProperties.toml";
}


// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

namespace Foam
{
    defineTypeNameAndDebug(splitVelocity, 0);
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::splitVelocity::splitVelocity
(
    volVectorField& U,
    const volScalarField& p,
    const surfaceScalarField& phi,
    scalar nu,
    const volScalarField* rho
)
:
    mesh_(U.mesh()),
    U_(U),
    p_(p),
    nu_(nu),
    rho_(rho),
    vpm_(nullptr),
    centreSet_(0),
    cellSet_(0),
    segmentSet_(0),
    healthBoundFactor_(100),
    UScale_(1),
    pRef_(0),
    pScale_(1),
    rhoScale_(1),
    laplacian_(false),
    energySource_(false),
    particleOutput_(true),
    restarted_(false),
    stepLibraryTime_(0),
    totalLibraryTime_(0),
    phaseTime_(Zero),
    seeding_(false),
    seededNow_(0),
    seedTime_(0),
    transferError_(0)
{
    const fileName config(configFile(mesh_.time()));
    if (!isFile(config))
    {
        Info<< "splitVelocity: no " << config.name()
            << ", no particles: the stock solver" << nl << endl;
        return;
    }

    const Time& runTime = mesh_.time();
    clockTime clock;
    VpmSolver* vpm = nullptr;
    check
    (
        vpm_create
        (
            config.c_str(), nu_, runTime.endTime().value() - runTime.value(), &vpm
        ),
        config.c_str()
    );

    // A restart reads the particles written with the start time
    const fileName restart(runTime.timePath()/"uniform"/"vpmParticles.csv");
    if (isFile(restart))
    {
        vpm_ = vpm;
        check(vpm_read_particles(vpm_, restart.c_str()), restart.c_str());
        Info<< "splitVelocity: particles read from " << restart << endl;
    }
    size_t n = 0;
    check(vpm_particle_count(vpm, &n), "particle count");
    int hasSeeding = 0;
    check(vpm_has_seeding(vpm, &hasSeeding), "seeding");
    seeding_ = hasSeeding;
    if (n == 0 && !seeding_)
    {
        Info<< "splitVelocity: " << config.name()
            << " creates no particles: the stock solver" << nl << endl;
        vpm_destroy(vpm);
        vpm_ = nullptr;
        return;
    }
    vpm_ = vpm;
    current_ = this;
    if (Pstream::parRun())
    {
        FatalErrorInFunction
            << "the split-velocity method runs serially for now"
            << " (the particle velocity sampler is not parallel)"
            << exit(FatalError);
    }

    // The particles are 2D (Eqs. 4-6 in the x-y plane) and the samplers take the cell
    // centres' x and y: a mesh that is not one cell thick in z (3D, or 2D in x-z)
    // would be coupled wrongly without a word
    if (mesh_.nSolutionD() != 2 || mesh_.solutionD()[vector::Z] != -1)
    {
        FatalErrorInFunction
            << "the split-velocity method needs a 2D mesh in the x-y plane, one cell"
            << " thick in z with empty front and back patches; this mesh solves in "
            << mesh_.nSolutionD() << " directions (solutionD " << mesh_.solutionD()
            << ", z must be -1). Remove " << config
            << " to run the stock solver on it"
            << exit(FatalError);
    }

    char line[1024];
    check(vpm_components(vpm_, line, sizeof(line)), "components");
    components_ = line;
    check(vpm_describe(vpm_, line, sizeof(line)), "describe");
    Info<< "splitVelocity: " << line << nl
        << "    U is the total velocity u = Utilde + Uhat;"
        << " the finite-volume equations solve for Utilde" << endl;

    // A restart from a time this solver wrote reads Utilde and phiTilde (with their old
    // times, Utilde_0 and phiTilde_0, which the backward scheme and ddtCorr need), so it
    // reproduces the uninterrupted run; otherwise u~ = u - u^ below
    const wordList UtildeTypes(UtildePatchTypes());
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
                dimensionedVector(U.dimensions(), Zero),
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
            dimensionedVector(U.dimensions(), Zero),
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
    // Components ([sources], [output]): what is off is neither allocated nor evaluated
    int on = 0;
    check(vpm_wants(vpm_, "laplacian", &on), "components");
    laplacian_ = on;
    check(vpm_wants(vpm_, "energy", &on), "components");
    energySource_ = on && rho_;
    cellAcceleration_ = rho_ && (energySource_ || debug);
    check(vpm_wants(vpm_, "particle_output", &on), "components");
    particleOutput_ = on;
    if (!particleOutput_)
    {
        Info<< "splitVelocity: particle output off: this run cannot be restarted"
            << " with its particles" << endl;
    }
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

    search_.reset(new meshSearch(mesh_, polyMesh::FACE_PLANES));

    // Scales for the blow-up check (checkHealth): the largest |u|, |p - p_mean| and rho
    // at the start
    UScale_ = max(gMax(mag(U.primitiveField())()), SMALL);
    pRef_ = gAverage(p_.primitiveField());
    pScale_ = gMax(mag(p_.primitiveField() - pRef_)());
    pScale_ = max(pScale_, 0.5*sqr(UScale_)*(rho_ ? gMax(rho_->primitiveField()) : 1.0));
    rhoScale_ = rho_ ? gMax(rho_->primitiveField()) : 1.0;

    // Fluxes and face forces change sign with the face orientation
    phiHatPtr_->setOriented();
    faceForcePtr_->setOriented();

    createSets();
    if (seeding_)
    {
        createSeeding();
    }
    const fileName state(runTime.timePath()/"uniform"/"vpmState.toml");
    if (isFile(state))
    {
        check(vpm_read_state(vpm_, state.c_str()), state.c_str());
    }

    // u^ at the start; u~ = u - u^ unless read (the source is first needed after the
    // first advance)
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
    }
    else
    {
        Ut.primitiveFieldRef() = U.primitiveField() - UhatPtr_().primitiveField();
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

    if (seeding_)
    {
        // The relative threshold refers to the vortex peak on the mesh at the start
        const scalar peak =
            gMax(mag(fvc::curl(Ut)().primitiveField().component(vector::Z))());
        check(vpm_seeding_reference(vpm_, peak), "seeding reference");
        Info<< "splitVelocity: seeding threshold relative to |curl Utilde|max = " << peak
            << " 1/s at the start" << endl;
    }

    stepLibraryTime_ = clock.elapsedTime();
    totalLibraryTime_ = stepLibraryTime_;
}


Foam::splitVelocity::~splitVelocity()
{
    if (current_ == this)
    {
        current_ = nullptr;
    }
    vpm_destroy(vpm_);
}


const Foam::splitVelocity* Foam::splitVelocity::current_ = nullptr;


bool Foam::splitVelocity::hasEnthalpyDip() const
{
    int yes = 0;
    if (active())
    {
        check(vpm_has_enthalpy_dip(vpm_, &yes), "enthalpy dip");
    }
    return yes != 0;
}


const Foam::volScalarField& Foam::splitVelocity::cellEnthalpyDip() const
{
    if (!cellDipPtr_.valid())
    {
        cellDipPtr_.reset
        (
            new volScalarField
            (
                IOobject("enthalpyDip", mesh_.time().timeName(), mesh_),
                mesh_,
                dimensionedScalar("zero", dimEnergy/dimMass, Zero)
            )
        );
        if (hasEnthalpyDip())
        {
            volScalarField& dip = cellDipPtr_.ref();
            std::vector<double> x, y;
            xy(mesh_.C().primitiveField(), x, y);
            check
            (
                vpm_enthalpy_dip(vpm_, x.size(), x.data(), y.data(), dip.primitiveFieldRef().begin()),
                "enthalpy dip at the cell centres"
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
                check
                (
                    vpm_enthalpy_dip(vpm_, x.size(), x.data(), y.data(), values.begin()),
                    "enthalpy dip at the boundary faces"
                );
                pf == values;
            }
        }
    }
    return cellDipPtr_();
}


const Foam::boolList& Foam::splitVelocity::dipLatticeFaces() const
{
    if (!dipLatticePtr_.valid())
    {
        static const scalar tol = 0.01;
        const vectorField& C = mesh_.C().primitiveField();
        const scalarField& V = mesh_.V();
        const labelUList& own = mesh_.owner();
        const labelUList& nei = mesh_.neighbour();
        dipLatticePtr_.reset(new boolList(mesh_.nInternalFaces(), false));
        boolList& lattice = dipLatticePtr_.ref();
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
    return dipLatticePtr_();
}


const Foam::scalarField& Foam::splitVelocity::faceEnthalpyDip() const
{
    if (!faceDipPtr_.valid())
    {
        faceDipPtr_.reset(new scalarField(mesh_.nInternalFaces(), Zero));
        if (hasEnthalpyDip())
        {
            // The sums only where they hold: the lattice faces
            const boolList& lattice = dipLatticeFaces();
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
                check
                (
                    vpm_face_enthalpy_dip
                    (
                        vpm_, n, x.data(), y.data(), nx.data(), ny.data(), h.data(),
                        values.data()
                    ),
                    "enthalpy dip at the faces"
                );
            }
            scalarField& dip = faceDipPtr_.ref();
            forAll(faces, i)
            {
                dip[faces[i]] = values[i];
            }
        }
    }
    return faceDipPtr_();
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::splitVelocity::correct()
{
    if (!active())
    {
        return;
    }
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
            tUtParticles.ref().primitiveFieldRef() = reconstructFlux
            (
                *phiTildePtr_/fvc::interpolate(*rho_)
            )().primitiveField();
        }
        // Interpolated through the mesh points, not reconstructed linearly in each cell
        // (cell value plus gradient): that jumps at every face, and a core a cell or two
        // wide samples the jumps as a spurious strain. Continuous interpolation took the
        // L2 after 50 core radii from 0.062 to 0.049 (compressible vortex), 0.021 to
        // 0.014 (convected vortex) and the BVI lift error from 0.0235 to 0.0211
        // (docs/coupling.md, "Time levels")
        const interpolationCellPoint<vector> UtAtPoints(tUtParticles());
        meshSampler sampler
        {
            search_(),
            UtAtPoints,
            average(mesh_.C().primitiveField()).z(),
            0
        };
        check(vpm_advance(vpm_, t0, dt, sampleUtilde, &sampler), "advance");
        phaseTime_[3] = sampler.seconds;
    }
    phaseTime_[0] = clock.elapsedTime();
    cellDipPtr_.clear();
    faceDipPtr_.clear();

    // u^, phi^ and the source at t^(n+1), with u~ of t^n in the source
    evaluate(runTime.value(), true);

    // The total velocity's boundary values at t^(n+1)
    U_.correctBoundaryConditions();
    constrainUtilde();

    stepLibraryTime_ = clock.elapsedTime();
    totalLibraryTime_ += stepLibraryTime_;
}


Foam::tmp<Foam::surfaceScalarField>
Foam::splitVelocity::phiForce(const volScalarField& rAU) const
{
    return fvc::interpolate(rAU)*faceForce();
}


Foam::tmp<Foam::surfaceScalarField>
Foam::splitVelocity::totalFlux(const surfaceScalarField& phiTilde) const
{
    if (!active())
    {
        return tmp<surfaceScalarField>(phiTilde);
    }
    return phiTilde + phiHat();
}


void Foam::splitVelocity::constrainFlux(surfaceScalarField& phiHbyA) const
{
    for (const label patchi : slipPatches_)
    {
        phiHbyA.boundaryFieldRef()[patchi] = -phiHat().boundaryField()[patchi];
        if (rho_)
        {
            phiHbyA.boundaryFieldRef()[patchi] *= rho_->boundaryField()[patchi];
        }
    }
}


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
    const vectorField& C = mesh_.C().primitiveField();
    const labelUList& own = mesh_.owner();
    const labelUList& nei = mesh_.neighbour();
    // The fit's matrix sum_f |S_f| d d/|d|^2 depends on the (static) mesh only: built and
    // inverted at the first call
    const bool first = !cellForceInverse_.valid();
    if (first)
    {
        cellForceInverse_.reset(new symmTensorField(mesh_.nCells(), Zero));
    }
    symmTensorField& Minv = *cellForceInverse_;
    vectorField b(mesh_.nCells(), Zero);
    forAll(nei, facei)
    {
        const vector d = C[nei[facei]] - C[own[facei]];
        const scalar wI =
            faceForce[facei]/mesh_.nonOrthDeltaCoeffs()[facei]/magSqr(d);
        if (first)
        {
            const symmTensor wdd = mesh_.magSf()[facei]*sqr(d)/magSqr(d);
            Minv[own[facei]] += wdd;
            Minv[nei[facei]] += wdd;
        }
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
            if (first)
            {
                Minv[fc[i]] += fp.magSf()[i]*sqr(d)/magSqr(d);
            }
            b[fc[i]] += Fp[i]/fp.deltaCoeffs()[i]/magSqr(d)*d;
        }
    }
    if (first)
    {
        invertInPlane(Minv, mesh_);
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
        tF().write();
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


void Foam::splitVelocity::addHatFlux
(
    surfaceScalarField& phiHbyA,
    const surfaceScalarField& rhof
) const
{
    phiHbyA += rhof*phiHat();
    for (const label patchi : slipPatches_)
    {
        phiHbyA.boundaryFieldRef()[patchi] = Zero;
    }
}


Foam::tmp<Foam::volScalarField::Internal> Foam::splitVelocity::energySource
(
    const volScalarField& p,
    const volVectorField& divTau
) const
{
    const volVectorField::Internal& Uhat = UhatPtr_();
    const volVectorField::Internal& Ut = UtildePtr_();
    return
        (Uhat & fvc::grad(p)().internalField())
      + rho_->internalField()*(Ut & accelerationPtr_())
      - (Uhat & divTau.internalField());
}


void Foam::splitVelocity::correctU()
{
    U_ = *UtildePtr_ + *UhatPtr_;
    U_.correctBoundaryConditions();
}


Foam::tmp<Foam::volVectorField> Foam::splitVelocity::vorticity() const
{
    tmp<volVectorField> tw(new volVectorField("vorticity", fvc::curl(*UtildePtr_)));
    std::vector<double> x, y;
    xy(mesh_.C().primitiveField(), x, y);
    std::vector<double> u(x.size()), v(x.size()), omega(x.size());
    check
    (
        vpm_induce
        (
            vpm_, x.size(), x.data(), y.data(), u.data(), v.data(),
            nullptr, omega.data(), nullptr, nullptr
        ),
        "cell vorticity"
    );
    volVectorField& w = tw.ref();
    forAll(w, celli)
    {
        w[celli].z() += omega[celli];
    }
    return tw;
}


void Foam::splitVelocity::write()
{
    if (!active() || !mesh_.time().writeTime())
    {
        return;
    }
    lastWrite_ = mesh_.time().timeName();
    // (Utilde and phiTilde are written by runTime.write(), with their old times)
    UhatPtr_().write();
    tmp<volVectorField> w(vorticity());
    w().write();
    volVectorField wHat("vorticityHat", w() - fvc::curl(*UtildePtr_));
    wHat.write();

    char counts[512];
    check(vpm_counters(vpm_, counts, sizeof(counts)), "counters");
    Info<< "splitVelocity: evaluated since the start: " << counts << endl;
    if (!particleOutput_)
    {
        return;
    }
    const fileName dir(mesh_.time().timePath()/"uniform");
    mkDir(dir);
    check
    (
        vpm_write_particles(vpm_, (dir/"vpmParticles.csv").c_str()),
        "write particles"
    );
    check(vpm_write_state(vpm_, (dir/"vpmState.toml").c_str()), "write state");
}


void Foam::splitVelocity::checkField
(
    const word& name,
    const scalarField& magnitude,
    const scalar bound
) const
{
    forAll(magnitude, celli)
    {
        const scalar m = magnitude[celli];
        if (std::isfinite(m) && m <= bound)
        {
            continue;
        }
        const Time& runTime = mesh_.time();
        FatalErrorInFunction
            << "time " << runTime.timeName() << " (step " << runTime.timeIndex() << "): "
            << name << " in cell " << celli << " at " << mesh_.C()[celli] << " is "
            << (std::isfinite(m) ? "beyond the blow-up bound" : "not finite")
            << " (|" << name << "| = " << m << ", bound " << bound << ", "
            << healthBoundFactor_ << " x the largest at the start). "
            << "The fields of this step are not written; last good time written: "
            << (lastWrite_.empty() ? word("none (only the start)") : lastWrite_)
            << exit(FatalError);
    }
}


void Foam::splitVelocity::restartEnergy
(
    volScalarField& he,
    volScalarField& K,
    volScalarField* dpdt
) const
{
    // he and K enter the energy equation through ddt (backward needs two old levels),
    // and the h form also through dpdt, which the solver computes at the end of a step
    // and uses in the next. The thermo rebuilds he from T, the solver K from Utilde and
    // dpdt from p, without their old times: a restart would drift from the straight
    // run by ~1e-4 (stock rhoPimpleFoam restarts with the same drift). So they are
    // written (with their old time, <name>_0, once a second level exists) and read
    // back. Only the values inside: the patches follow T (he), Utilde (K) and p (dpdt).
    const Time& runTime = mesh_.time();
    for (volScalarField* field : {&he, &K, dpdt})
    {
        if (!field)
        {
            continue;
        }
        field->writeOpt() = IOobject::AUTO_WRITE;
        IOobject io
        (
            field->name(), runTime.timeName(), mesh_,
            IOobject::MUST_READ, IOobject::NO_WRITE, false
        );
        if (!io.typeHeaderOk<volScalarField>(true))
        {
            continue;
        }
        const volScalarField stored(io, mesh_);
        field->primitiveFieldRef() = stored.primitiveField();
        if (stored.nOldTimes())
        {
            field->oldTime().primitiveFieldRef() = stored.oldTime().primitiveField();
            // The second level, shifted in at the first step as in the straight run
            field->oldTime().oldTime();
        }
        Info<< "splitVelocity: " << field->name()
            << (stored.nOldTimes() ? " and its old time" : "") << " read from "
            << runTime.timeName() << endl;
    }
}


void Foam::splitVelocity::checkEnergy
(
    const volScalarField& he,
    const volScalarField& heAtOneKelvin
) const
{
    forAll(he, celli)
    {
        if (std::isfinite(he[celli]) && he[celli] > heAtOneKelvin[celli])
        {
            continue;
        }
        const Time& runTime = mesh_.time();
        FatalErrorInFunction
            << "time " << runTime.timeName() << " (step " << runTime.timeIndex() << "): "
            << he.name() << " in cell " << celli << " at " << mesh_.C()[celli] << " is "
            << (std::isfinite(he[celli]) ? "below its value at T = 1 K" : "not finite")
            << " (" << he.name() << " = " << he[celli] << ", at 1 K " << heAtOneKelvin[celli]
            << "): the temperature would be negative. The fields of this step are not"
            << " written; last good time written: "
            << (lastWrite_.empty() ? word("none (only the start)") : lastWrite_)
            << exit(FatalError);
    }
}


void Foam::splitVelocity::checkHealth() const
{
    // The first bad step stops the run, naming the field, the cell and where; nothing of
    // it is written (the solver writes after report())
    checkField("U", mag(U_.primitiveField())(), healthBoundFactor_*UScale_);
    checkField("Utilde", mag(UtildePtr_().primitiveField())(), healthBoundFactor_*UScale_);
    const scalarField dp(mag(p_.primitiveField() - pRef_));
    checkField("p", dp, healthBoundFactor_*max(pScale_, VSMALL));
    if (rho_)
    {
        checkField("rho", mag(rho_->primitiveField())(), healthBoundFactor_*rhoScale_);
    }
}


void Foam::splitVelocity::report() const
{
    if (!active())
    {
        return;
    }
    checkHealth();
    size_t n = 0, removed = 0, remeshes = 0;
    check(vpm_particle_count(vpm_, &n), "particle count");
    check(vpm_removed_count(vpm_, &removed), "removed count");
    check(vpm_remesh_count(vpm_, &remeshes), "remesh count");
    // Invariants: circulation (particles, mesh curl u~, total), kinetic energy
    // 1/2 sum |u|^2 V (times rho compressible), per unit depth
    const scalar depth = mesh_.bounds().span().z();
    double gammaParticles = 0;
    check(vpm_circulation(vpm_, &gammaParticles), "circulation");
    const scalar gammaMesh =
        gSum(fvc::curl(*UtildePtr_)().primitiveField().component(vector::Z)*mesh_.V().field())
       /depth;
    const scalarField ke(0.5*magSqr(U_.primitiveField())*mesh_.V().field());
    const scalar kinetic = (rho_ ? gSum(rho_->primitiveField()*ke) : gSum(ke))/depth;
    Info<< "splitVelocity: invariants: circulation particles " << gammaParticles
        << " + mesh " << gammaMesh << " = " << gammaParticles + gammaMesh
        << " m2/s, kinetic energy " << kinetic
        << (rho_ ? " J/m" : " m4/s2") << ", particles " << label(n) << endl;
    Info<< "splitVelocity: particles = " << label(n)
        << " (removed " << label(removed) << ", remeshes " << label(remeshes) << ")"
        << ", max|Uhat| = " << gMax(mag(UhatPtr_().primitiveField()))
        << ", library time = " << stepLibraryTime_ << " s"
        << " (advance " << phaseTime_[0] << " of which sampling " << phaseTime_[3]
        << ", cells+faces " << phaseTime_[1]
        << ", face sources " << phaseTime_[2] << "; total " << totalLibraryTime_ << " s)"
        << nl << "    active: " << components_.c_str() << endl;
    if (seeding_)
    {
        size_t attempts = 0, last = 0, total = 0;
        double gamma = 0;
        check(vpm_seeding_counts(vpm_, &attempts, &last, &total, &gamma), "seeding counts");
        Info<< "splitVelocity: seeded = " << seededNow_ << " (attempts "
            << label(attempts) << ", total " << label(total) << ", Gamma seeded "
            << gamma << " m2/s, " << seedTime_ << " s)";
        if (seededNow_ > 0)
        {
            Info<< "; after the transfer max|Utilde + Uhat - U|/max|U| = " << transferError_;
        }
        Info<< endl;
    }
}


// ************************************************************************* //
