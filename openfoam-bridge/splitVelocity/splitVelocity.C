/*---------------------------------------------------------------------------*\
    splitVelocity: the coupling's life with the particle library: the case's
    constant/vpmProperties.toml, the construction (library, restart, checks of the
    case, fields, sets, the initial u~), the library's status checks and the
    destruction. See splitVelocity.H.
\*---------------------------------------------------------------------------*/

#include "splitVelocity.H"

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


const Foam::splitVelocity* Foam::splitVelocity::current_ = nullptr;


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


// * * * * * * * * * * * * * * * * Destructor  * * * * * * * * * * * * * * * //

Foam::splitVelocity::~splitVelocity()
{
    if (current_ == this)
    {
        current_ = nullptr;
    }
    vpm_destroy(vpm_);
}


// ************************************************************************* //
