/*---------------------------------------------------------------------------*\
    splitVelocity: the coupling's life with the particle library. The case's
    constant/vpmProperties.toml, the construction as a sequence of steps (the library
    with a restart's particles, checks of the case, then the steps of the other files:
    fields, sets, seeding, the initial u~), the registration with the mesh that the
    vpmDip scheme looks up, the library's status checks and the destruction. See
    splitVelocity.H.
\*---------------------------------------------------------------------------*/

#include "splitVelocity.H"

// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

namespace Foam
{
    defineTypeNameAndDebug(splitVelocity, 0);
    defineTypeNameWithName
    (
        splitVelocity::registryEntry,
        splitVelocity::registryEntry::typeName_()
    );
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


const Foam::splitVelocity* Foam::splitVelocity::findActive(const objectRegistry& mesh)
{
    const registryEntry* entry = mesh.cfindObject<registryEntry>(typeName);
    return entry ? &entry->coupling() : nullptr;
}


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


bool Foam::splitVelocity::createLibrary(const fileName& config)
{
    const Time& runTime = mesh_.time();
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
        return false;
    }
    vpm_ = vpm;
    registryEntry_.reset(new registryEntry(*this));
    return true;
}


void Foam::splitVelocity::checkCase(const fileName& config) const
{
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
}


void Foam::splitVelocity::describe()
{
    char line[1024];
    check(vpm_components(vpm_, line, sizeof(line)), "components");
    components_ = line;
    check(vpm_describe(vpm_, line, sizeof(line)), "describe");
    Info<< "splitVelocity: " << line << nl
        << "    U is the total velocity u = Utilde + Uhat;"
        << " the finite-volume equations solve for Utilde" << endl;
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

    clockTime clock;
    if (!createLibrary(config))
    {
        return;
    }
    checkCase(config);
    describe();
    createFields();
    readComponents();
    search_.reset(new meshSearch(mesh_, polyMesh::FACE_PLANES));
    setHealthScales();
    createPointSets();
    createSegmentSet();
    if (seeding_)
    {
        createSeeding();
    }
    readState();
    initialiseUtilde();
    if (seeding_)
    {
        seedingReference();
    }

    stepLibraryTime_ = clock.elapsedTime();
    totalLibraryTime_ = stepLibraryTime_;
}


Foam::splitVelocity::registryEntry::registryEntry(const splitVelocity& coupling)
:
    regIOobject
    (
        IOobject
        (
            splitVelocity::typeName,
            coupling.mesh_.time().timeName(),
            coupling.mesh_,
            IOobject::NO_READ,
            IOobject::NO_WRITE
        )
    ),
    coupling_(coupling)
{}


// * * * * * * * * * * * * * * * * Destructor  * * * * * * * * * * * * * * * //

Foam::splitVelocity::~splitVelocity()
{
    // Out of the registry before the library goes
    registryEntry_.clear();
    vpm_destroy(vpm_);
}


// ************************************************************************* //
