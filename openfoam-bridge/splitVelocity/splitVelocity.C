/*---------------------------------------------------------------------------*\
    splitVelocity: the coupling's life with the particle library. The case's
    constant/vpmProperties.toml, the construction as a sequence of steps (the library
    with a restart's particles, checks of the case, then the steps of the other files:
    fields, sets, seeding, the initial u~), the registration with the mesh that the
    vpmDip scheme looks up, the library's status checks and the destruction. See
    splitVelocity.H.
\*---------------------------------------------------------------------------*/

#include "splitVelocity.H"
#include <cstdlib>

// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

namespace Foam
{
    defineTypeNameAndDebug(splitVelocity, 0);
    defineTypeNameWithName
    (
        splitVelocityRegistryEntry,
        splitVelocityRegistryEntry::typeName_()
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
    const splitVelocityRegistryEntry* entry =
        mesh.cfindObject<splitVelocityRegistryEntry>(typeName);
    return entry ? &entry->coupling() : nullptr;
}


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

bool Foam::splitVelocity::createLibrary(const fileName& config)
{
    const Time& runTime = mesh_.time();
    const scalar duration = runTime.endTime().value() - runTime.value();
    vpm_.reset
    (
        new rust::Box<vpm::Solver>
        (
            call(config.c_str(), [&]{ return vpm::create(config, nu_, duration, rho_ != nullptr, size_t(Pstream::nProcs())); })
        )
    );

    // A restart reads the particles written with the start time
    const fileName restart(runTime.timePath()/"uniform"/"vpmParticles.csv");
    if (isFile(restart))
    {
        call(restart.c_str(), [&]{ solver().read_particles(restart); });
        particlesRead_ = true;
        Info<< "splitVelocity: particles read from " << restart << endl;
    }
    seeding_ = solver().has_seeding();
    if (solver().particle_count() == 0 && !seeding_)
    {
        Info<< "splitVelocity: " << config.name()
            << " creates no particles: the stock solver" << nl << endl;
        vpm_.clear();
        return false;
    }
    dip_.reset(new particleEnthalpyDip(mesh_, solver()));
    registryEntry_.reset(new splitVelocityRegistryEntry(mesh_, *this));
    return true;
}


void Foam::splitVelocity::checkCase(const fileName& config) const
{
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
    components_ = std::string(solver().components());
    Info<< "splitVelocity: " << std::string(solver().describe()).c_str() << nl
        << "    U is the total velocity u = Utilde + Uhat;"
        << " the finite-volume equations solve for Utilde" << endl;
    if (Pstream::parRun())
    {
        // Every rank holds every particle (docs/coupling.md, "Parallel runs")
        Info<< "splitVelocity: " << Pstream::nProcs() << " ranks, each with the whole"
            << " particle set; the library on " << solver().threads()
            << " thread(s) per rank ([parallel] threads)" << endl;
    }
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
    vpm_(),
    health_(mesh_),
    centreSet_(0),
    cellSet_(0),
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
    inheritNumerics();
    createFields();
    readComponents();
    fits_.reset(new faceFits(p_));
    sampler_.reset(new particleSampler(mesh_));
    createPointSets();
    segments_.reset(new faceSegments(p_, solver()));
    if (seeding_)
    {
        createSeeding();
    }
    readState();
    initialiseUtilde();
    health_.setScales(U_, *UhatPtr_, p_, rho_);
    if (seeding_)
    {
        seedingReference();
    }

    stepLibraryTime_ = clock.elapsedTime();
    totalLibraryTime_ = stepLibraryTime_;
}


Foam::splitVelocityRegistryEntry::splitVelocityRegistryEntry
(
    const fvMesh& mesh,
    const splitVelocity& coupling
)
:
    regIOobject
    (
        IOobject
        (
            splitVelocity::typeName,
            mesh.time().timeName(),
            mesh,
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
    dip_.clear();
    vpm_.clear();
}


// ************************************************************************* //
