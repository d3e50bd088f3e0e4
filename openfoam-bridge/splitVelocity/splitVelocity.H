/*---------------------------------------------------------------------------*\
Class
    Foam::splitVelocity

Description
    The split-velocity method (Huntley, Jones & Gaitonde, J. Aircraft 2019, Eqs. 10-15,
    20-25) for incompressible solvers: u = u~ + u^, with u^ induced by vortex particles
    (rust-vpm through the typed interface of openfoam-bridge/src/bridge.rs, whose C++
    header cxx generates) and u~ solved by the finite volume code.

    - u~ is transported by the total flux phi = phi~ + phi^, phi^ = u^_f . S_f at face
      centres, the "grid flux" of a grid moving with -u^ (the DLR-TAU form); continuity
      holds for the total flux.
    - The momentum source f = -s_m(u^) + nu Lap(u^) (Eq. 14) is integrated along the line
      between the two cell centres of every face and enters as a face force beside
      snGrad(p), as buoyancy does in buoyantBoussinesqPimpleFoam: most of s_m is the
      cyclostrophic balance (u^.grad)u^ = -grad p^, which the mesh pressure then cancels
      exactly. grad u^ and Lap u^ come from the particles (Eq. 25), never from the mesh.
    - Time levels: the particles are advanced first, with u~ of t^n sampled at each
      particle; u^, phi^ and the source are then evaluated at t^(n+1), with u~ from t^n in
      (u~ + u^).grad u^, and du^/dt by the chain rule from the particles' velocities and
      strength rates (Eqs. 20-22).
    - Boundary conditions constrain the total velocity: fixed values give u~_b = u_b - u^_b,
      slip and symmetry planes get the flux phi~_b = -phi^_b so the total normal velocity
      vanishes, zero-gradient stays zero-gradient in u~, mixed conditions (inletOutlet,
      pressureInletOutletVelocity...) keep u's fraction with u~_ref = u_ref - u^_b.
      The face force is zero on faces whose flux the velocity condition fixes (all but
      fixed-pressure patches).

    Compressible solvers (constructed with rho; Eqs. 13-15, docs/coupling.md): phi~ is the
    mass flux rho_f u~_f.S_f, the hat flux rho_f phi^ and the face force
    rho_f a + mu_f Lap(u^) (a = -s_m/rho, inviscid, from the particles; Lap(u^) integrated
    separately so a variable mu_eff multiplies it) join phiHbyA, so the transonic phid
    carries them too; the energy equation gets the source u^.grad(p) + rho u~.a
    - u^.div(tau) of the split form; and the sources are re-evaluated with the latest u~
    at every outer corrector (updateSources).

    Without constant/vpmProperties.toml the object is inactive and the solver is the
    stock one.

SourceFiles
    splitVelocity.C           the library: construction, registration, destruction
    splitVelocityParticles.C  the particle sets, the sampler, the advance, u^ and phi^
    splitVelocityFields.C     the split fields and their boundary conditions
    splitVelocityForces.C     the face forces, cellForce, reconstructFlux, and the
                              force terms of the solvers' momentum and pressure
    splitVelocityEnergy.C     compressible: the energy source, its restart and check,
                              and the particles' enthalpy dip
    splitVelocitySeeding.C    seeding
    splitVelocityReport.C     writing, restart state, health checks and the report
    splitVelocityOptions.C    the case's fvOptions
    splitVelocityNumerics.C   Utilde's schemes, solvers and relaxation from U's
    vpmDip.C                  the vpmDip interpolation scheme (vpmRhoPimpleFoam)

\*---------------------------------------------------------------------------*/

#ifndef splitVelocity_H
#define splitVelocity_H

#include "fvCFD.H"
#include "clockTime.H"
#include "meshSearch.H"
#include "tetIndices.H"
#include "regIOobject.H"
#include <string>
#include <vector>
#include "vpm_bridge/src/bridge.rs.h"

namespace Foam
{

namespace fv
{
    class optionList;
}

class splitVelocity
{
    // Private classes

        //- The active coupling's entry in its mesh's object registry, under the name
        //  splitVelocity::typeName: how the vpmDip interpolation scheme, which sees
        //  only the mesh, finds the coupling (findActive). A holder rather than
        //  splitVelocity itself: as a regIOobject the class would take on IOobject's
        //  interface, and its write() (the particles at write times) would hide
        //  regIOobject::write.
        class registryEntry
        :
            public regIOobject
        {
            const splitVelocity& coupling_;

        public:

            TypeNameNoDebug("splitVelocityRegistryEntry");

            //- Register the coupling with its mesh (never read or written)
            explicit registryEntry(const splitVelocity& coupling);

            const splitVelocity& coupling() const
            {
                return coupling_;
            }

            //- Nothing to write: the entry is NO_WRITE
            virtual bool writeData(Ostream&) const
            {
                return true;
            }
        };


    // Private data

        const fvMesh& mesh_;

        //- The physical velocity u (read from and written to "U")
        volVectorField& U_;

        //- Pressure, to know which patches fix it
        const volScalarField& p_;

        //- Laminar kinematic viscosity [m2/s], for the particles' diffusion (and the
        //  incompressible source)
        scalar nu_;

        //- Density, for compressible solvers (null for incompressible ones)
        const volScalarField* rho_;

        //- The particle solver, empty when inactive
        autoPtr<rust::Box<vpm::Solver>> vpm_;

        //- u~ [m/s]: what the finite volume equations solve for
        autoPtr<volVectorField> UtildePtr_;

        //- phi~ [m3/s]
        autoPtr<surfaceScalarField> phiTildePtr_;

        //- u^ at cell centres and boundary faces [m/s]
        autoPtr<volVectorField> UhatPtr_;

        //- phi^ = u^_f . S_f [m3/s]
        autoPtr<surfaceScalarField> phiHatPtr_;

        //- Face force of the source, f . d |S_f| / (n . d) [m3/s2], the analogue of
        //  snGrad(p) |S_f|
        autoPtr<surfaceScalarField> faceForcePtr_;

        //- Compressible: integral of Lap(u^).dl x deltaCoeff x |S_f| [m2/s], which the
        //  face mu_eff multiplies
        autoPtr<surfaceScalarField> faceLaplacianPtr_;

        //- The inverse of cellForce's least-squares matrix per cell (mesh only; built at
        //  its first call)
        mutable autoPtr<symmTensorField> cellForceInverse_;

        //- The inverse of reconstructFlux's matrix sum_f S_f S_f/|S_f| per cell (mesh
        //  only; built at its first call)
        mutable autoPtr<symmTensorField> reconstructInverse_;

        //- Compressible: the inviscid acceleration a = -s_m(u^)/rho at cell centres
        //  [m/s2], for the energy source
        autoPtr<volVectorField::Internal> accelerationPtr_;

        //- Compressible: this outer corrector's momentum face force (momentumFaceForce)
        //  [kg m/s2] and, with splitPressureGradient gauss, its cell fit (cellForce)
        //  [kg/m2/s2] (updateMomentumForce)
        autoPtr<surfaceScalarField> momentumForcePtr_;
        autoPtr<volVectorField> cellMomentumForcePtr_;

        //- Compressible: splitPressureGradient gauss (the pressure by fvc::grad(p)
        //  and the particles' force by cellForce) rather than reconstruct
        bool gaussGradp_ = false;

        //- The active components, for the log
        std::string components_;

        //- The entries inheritNumerics gave Utilde ("divSchemes/div(phi,Utilde)",
        //  "solvers/Utilde"...), and whether it has run
        List<string> numericsTaken_;
        bool numericsChecked_ = false;

        //- Cell search for the particle sampler
        autoPtr<meshSearch> search_;

        //- The particle sampler's caches (splitVelocityParticles.C): every cell's
        //  tetrahedra (polyMeshTetDecomposition::cellTetIndices, once: the mesh is
        //  static), and the cell and tetrahedron that held each particle at the last
        //  sample, tried first at the next
        List<List<tetIndices>> cellTets_;
        std::vector<label> particleCell_;
        std::vector<label> particleTet_;

        //- Library point and segment sets (cellSet_: compressible, with the gradient)
        size_t centreSet_;
        size_t cellSet_;
        size_t segmentSet_;

        //- The blow-up check: a field beyond this factor times its scale at the start
        //  (|u| of cells, boundaries and u^; |p - p_mean|, 1/2 rho |u|^2 or rho c |u|;
        //  rho) stops the run
        scalar healthBoundFactor_;
        scalar UScale_;
        scalar pRef_;
        scalar pScale_;
        scalar rhoScale_;

        //- The last time written, for the message of a failed step
        word lastWrite_;

        //- Components ([sources], [output] of vpmProperties.toml): mu Lap(u^) in the
        //  compressible face force, the compressible energy source, particle files
        bool laplacian_;
        bool energySource_;
        bool particleOutput_;

        //- a at the cell centres from the particles (the cell set with grad u^): for
        //  the energy source, and for cellForce's debug output (vpmCellRhoA)
        bool cellAcceleration_ = false;

        //- Faces of the segment set: internal faces, then (patch, face) of fixed-p patches
        labelList segmentPatch_;
        labelList segmentFace_;

        //- Started from a time this solver wrote (Utilde and phiTilde read)?
        bool restarted_;

        //- The particles read from the start time's uniform/vpmParticles.csv (not
        //  made from [[vortex]]): the case's U then holds them
        bool particlesRead_ = false;

        //- Patches whose velocity condition is a slip or symmetry one
        labelList slipPatches_;

        //- Patches whose velocity condition fixes the value
        labelList fixedValuePatches_;

        //- Patches whose velocity condition is mixed or directionMixed
        labelList mixedPatches_;
        labelList directionMixedPatches_;

        //- The particles' enthalpy dip h^ [J/kg] at the cell centres and boundary
        //  faces, and its face values at the internal faces (enthalpyDip); valid until
        //  the particles next move (correct)
        mutable autoPtr<volScalarField> cellDipPtr_;
        mutable autoPtr<scalarField> faceDipPtr_;

        //- The internal faces where the face values' sums hold (dipLatticeFaces);
        //  the mesh is static, so once per run
        mutable autoPtr<boolList> dipLatticePtr_;

        //- This object in the mesh's registry while it is active
        autoPtr<registryEntry> registryEntry_;

        //- Wall time spent in the library this step and in total [s]
        scalar stepLibraryTime_;
        scalar totalLibraryTime_;

        //- This step's time in advance, cell and face u^, face sources, and the
        //  sampling of u~ within advance [s]
        FixedList<scalar, 4> phaseTime_;

        //- Seeding ([seeding] in vpmProperties.toml): the cells next to the line whose
        //  vorticity the library reads, empty without seeding
        bool seeding_;
        labelList seedBand_;
        //- Particles seeded this step, and the seeding's wall time this step [s]
        label seededNow_;
        scalar seedTime_;
        //- max|u~ + u^ - u|/max|u| after this step's transfer
        scalar transferError_;


    // Private Member Functions

        // Construction, in the constructor's order (splitVelocity.C and the files
        // of each step's concern)

            //- The library from the case's vpmProperties.toml, with the particles
            //  written with the start time on a restart, and the object registered
            //  with the mesh; false (the library freed, the object inactive and not
            //  registered) if it neither has particles nor seeds any
            bool createLibrary(const fileName& config);

            //- Stop unless the run is serial and the mesh 2D in the x-y plane
            void checkCase(const fileName& config) const;

            //- The library's active components and description, to the log
            void describe();

            //- Utilde's schemes, solvers and relaxation factors from U's where the
            //  case gives none (splitVelocityNumerics.C); again at each step if the
            //  dictionaries were re-read (numericsInherited false)
            void inheritNumerics();

            //- Whether every entry inheritNumerics took is still there
            bool numericsInherited() const;

            //- u~ (read on a restart from a time this solver wrote), u^, phi^ and
            //  the face force
            void createFields();

            //- The components' switches, and the fields of those that are on
            void readComponents();

            //- Register the library's point sets: cell and face centres (and,
            //  compressible, cell centres with the gradient)
            void createPointSets();

            //- Register the library's segment set: owner -> neighbour of internal
            //  faces, owner -> face centre on fixed-pressure patches
            void createSegmentSet();

            //- The seeding line and the cells it reads
            void createSeeding();

            //- The library's state written with the start time, if any
            void readState();

            //- u^ at the start, then u~ = u - u^ (or u~ = U and u = U + u^, the
            //  vortex superposed: initialVortexSuperposed) and phi~, unless read
            void initialiseUtilde();

            //- Whether the [[vortex]] particles are added to the case's initial U
            //  ([initial] vortex; auto: from U's circulation around the particles
            //  against theirs)
            bool initialVortexSuperposed() const;

            //- The scales of the blow-up check (checkHealth) from the start, with
            //  u^ evaluated
            void setHealthScales();

            //- The seeding's relative threshold from the start's mesh vorticity
            void seedingReference();


        // Writing (splitVelocityReport.C)

            //- The mark of a time being written: timePath/uniform/vpmWriting
            static fileName writingMark(const fileName& timePath);

        // The library (splitVelocity.C)

            //- The particle solver (the object must be active)
            vpm::Solver& solver()
            {
                return *vpm_();
            }

            const vpm::Solver& solver() const
            {
                return *vpm_();
            }

            //- The result of a library call, f(); the library's error (a
            //  rust::Error naming the call and the cause) stops the run with a
            //  FatalError that says what was asked for
            template<class Call>
            auto call(const char* what, const Call& f) const -> decltype(f())
            {
                try
                {
                    return f();
                }
                catch (const rust::Error& err)
                {
                    libraryError(what, err);
                }
            }

            //- Stop the run with a library error (what was asked for, and the
            //  library's message)
            [[noreturn]] void libraryError
            (
                const char* what,
                const rust::Error& err
            ) const;

            //- A read-only or writable view of doubles, for the library
            static rust::Slice<const double> input(const std::vector<double>& v)
            {
                return rust::Slice<const double>(v.data(), v.size());
            }

            static rust::Slice<const double> input(const UList<scalar>& v)
            {
                return rust::Slice<const double>(v.cdata(), size_t(v.size()));
            }

            static rust::Slice<double> output(std::vector<double>& v)
            {
                return rust::Slice<double>(v.data(), v.size());
            }

            static rust::Slice<double> output(UList<scalar>& v)
            {
                return rust::Slice<double>(v.data(), size_t(v.size()));
            }

            //- x, y of a list of points
            static void xy
            (
                const UList<point>& pts,
                std::vector<double>& x,
                std::vector<double>& y
            );

            //- The case's constant/vpmProperties.toml as an absolute path (the -case
            //  directory's, or the undecomposed case's for a processor directory
            //  without one)
            static fileName configFile(const Time& runTime);


        // The particle field on the mesh (splitVelocityParticles.C)

            //- Evaluate u^, phi^ and (withSource) the face force at time t, with u~
            //  from the previous level
            void evaluate(scalar t, bool withSource);


        // Boundary conditions (splitVelocityFields.C)

            //- Patch field types of u~ from those of u (FatalError for unsupported
            //  ones)
            wordList UtildePatchTypes();

            //- u~_b = u_b - u^_b on fixed-value patches; on mixed ones, u's fraction
            //  and gradient with u~_ref = u_ref - u^_b
            void constrainUtilde();

            //- On a mixed or directionMixed patch: u~ takes u's fraction and
            //  gradient, with u~_ref = u_ref - u^_b
            template<class MixedPatch>
            void followMixed(const label patchi);

            //- Set phi~ on slip and symmetry patches to -phi^ (zero total normal flux)
            void constrainFlux(surfaceScalarField& phiHbyA) const;

            //- Compressible: phiHbyA += rho_f phi^, and no total flux through slip and
            //  symmetry patches
            void addHatFlux
            (
                surfaceScalarField& phiHbyA,
                const surfaceScalarField& rhof
            ) const;


        // Face forces (splitVelocityForces.C)

            //- The face force (and, compressible, the face Laplacian and the cell
            //  acceleration) from the latest particle evaluation and the current u~
            void faceSources();

            //- u~ (x and y) at the two ends of every segment
            void segmentEndsUtilde
            (
                std::vector<double>& ua,
                std::vector<double>& va,
                std::vector<double>& ub,
                std::vector<double>& vb
            ) const;

            //- Compressible: a at the cell centres, with the current u~
            void evaluateCellAcceleration();

            //- Line integrals along the segments -> face values x deltaCoeff x |S_f|
            void toFaces
            (
                const std::vector<double>& lineIntegral,
                surfaceScalarField& faceValue
            ) const;

            //- Compressible: the momentum face force rho_f a.d|S_f|/(n.d)
            //  + mu_f Lap(u^)... [kg m/s2], the analogue of snGrad(p)*magSf
            tmp<surfaceScalarField> momentumFaceForce
            (
                const surfaceScalarField& rhof,
                const volScalarField& muEff
            ) const;

            //- The cell-centred force of a face force (momentumFaceForce) [kg/m2/s2]:
            //  the vector whose components along the segments owner -> neighbour best
            //  fit the face force's line integrals (least squares, weights
            //  |S_f|/|d|^2). The same as fvc::reconstruct on orthogonal cells off the
            //  boundary (walls, with no segment, do not count as a zero force); on
            //  sliver cells whose face normals are nearly parallel it stays bounded,
            //  where reconstruct does not
            tmp<volVectorField> cellForce(const surfaceScalarField& faceForce) const;

            //- The inverse of cellForce's least-squares matrix (mesh only; built at
            //  the first call)
            const symmTensorField& cellForceInverse() const;

            //- With the debug switch, at write times: cellForce's result,
            //  fvc::reconstruct of the same face force and (compressible) rho a from
            //  the particles
            void writeCellForceChecks
            (
                const volVectorField& cellF,
                const surfaceScalarField& faceForce
            ) const;

            //- fvc::reconstruct of a face flux (the vector whose normal components
            //  best fit flux/|S_f|), with the empty direction of a 2D mesh made
            //  invertible cell by cell. On a mesh of parallelograms (27 degrees)
            //  fvc::reconstruct of fvc::flux(U) came out wrong at every other cell
            //  (v = 8,600 m/s for U = 174 m/s; v1912's inv(tensorField) handles the
            //  empty direction by a test on the first cell only, the likely cause,
            //  not traced further), and the particles, moving with it, left the
            //  vortex in one step (tests/test_cell_force.py)
            tmp<volVectorField> reconstructFlux(const surfaceScalarField& flux) const;


        // Compressible energy (splitVelocityEnergy.C)

            //- The energy source of the split form per unit volume [W/m3],
            //  u^.grad(p) + rho u~.a - u^.divTau (docs/coupling.md), which joins the
            //  right of the he equation (a at the cell centres, from the particles)
            tmp<volScalarField::Internal> energySource
            (
                const volScalarField& p,
                const volVectorField& divTau
            ) const;


        // Seeding (splitVelocitySeeding.C)

            //- After seeding: u^ and phi^ with the new particles, the difference
            //  taken out of u~ and phi~ at every stored time level
            void transferSeeded();

            //- (curl u~).z of one cell, Gauss linear as fvc::curl [1/s]
            scalar curlZ(const label celli) const;


        // Health checks (splitVelocityReport.C)

            //- Stop with a message naming the cell if a magnitude is not finite or
            //  beyond the bound
            void checkField
            (
                const word& name,
                const scalarField& magnitude,
                const scalar bound
            ) const;


public:

    //- Runtime type information, for the debug switch: with
    //  DebugSwitches { splitVelocity 1; } in controlDict, cellForce also writes, at the
    //  write times, vpmCellForce, fvc::reconstruct of the same face force
    //  (vpmCellForceReconstruct) and, compressible, rho a at the cell centres from the
    //  particles (vpmCellRhoA): the fields tests/test_cell_force.py compares
    ClassName("splitVelocity");


    // Constructors

        //- Read constant/vpmProperties.toml if present; inactive otherwise. With rho,
        //  the compressible form: phi is then the mass flux.
        splitVelocity
        (
            volVectorField& U,
            const volScalarField& p,
            const surfaceScalarField& phi,
            scalar nu,
            const volScalarField* rho = nullptr
        );

        splitVelocity(const splitVelocity&) = delete;
        void operator=(const splitVelocity&) = delete;


    //- Destructor
    ~splitVelocity();


    // Member Functions

        //- Before the fields are read: stop unless the start time of a coupled run
        //  (one with vpmProperties.toml) was written completely (beginWrite's mark gone;
        //  particles beside a coupled solver's Utilde), naming the latest complete
        //  earlier time
        static void checkStartWritten(const Time& runTime);


        // Access

            //- Is the coupling on?
            bool active() const
            {
                return vpm_.valid();
            }

            //- Did the run start from a time this solver wrote (Utilde and phiTilde
            //  read)?
            bool restarted() const
            {
                return restarted_;
            }

            //- Compressible: is the energy source on ([sources] energy)?
            bool energySourceOn() const
            {
                return active() && energySource_;
            }

            volVectorField& Utilde()
            {
                return *UtildePtr_;
            }

            surfaceScalarField& phiTilde()
            {
                return *phiTildePtr_;
            }

            const volVectorField& Uhat() const
            {
                return *UhatPtr_;
            }

            const surfaceScalarField& phiHat() const
            {
                return *phiHatPtr_;
            }

            //- The face force, the analogue of snGrad(p)*magSf [m3/s2]
            const surfaceScalarField& faceForce() const
            {
                return *faceForcePtr_;
            }

            //- The active coupling on this mesh (registered with it under
            //  splitVelocity::typeName), or null: what the vpmDip scheme reads
            static const splitVelocity* findActive(const objectRegistry& mesh);


        // The time step

            //- Start of a time step: advance the particles from t^n to t^(n+1) with
            //  u~^n, then u^, phi^, the face force and the u~ boundary values at
            //  t^(n+1) (splitVelocityParticles.C)
            void correct();

            //- Compressible, within an outer corrector: the sources again with the
            //  latest u~ (the particle field is evaluated once a step, in correct())
            void updateSources();

            //- End of a time step, on seeding steps: particles from the mesh vorticity
            //  on the seeding line (Eqs. 26-33), then their velocity and flux taken out
            //  of u~ and phi~ (and their stored old times), so u and the total flux
            //  are unchanged (splitVelocitySeeding.C)
            void seed();


        // The solvers' terms: where stock writes -grad(p), phiHbyA and U's
        // corrector. Each is the stock term, or nothing, when inactive.
        // (splitVelocityForces.C, splitVelocityFields.C, splitVelocityEnergy.C)

            //- Compressible, in UEqn.H of every outer corrector: the momentum face
            //  force rho_f a.d|S_f|/(n.d) + mu_f Lap(u^) with this corrector's rho
            //  and mu_eff, kept for momentumForce and addToPhiHbyA; with gaussGradp
            //  (PIMPLE splitPressureGradient gauss) also its cell fit, cellForce
            void updateMomentumForce(const volScalarField& muEff, const bool gaussGradp);

            //- The explicit force per unit volume of the momentum equation (of u~,
            //  per unit mass when incompressible): -grad(p) when inactive.
            //  Incompressible: reconstructFlux(faceForce) - grad(p). Compressible:
            //  reconstructFlux(momentum face force - snGrad(p)|S_f|), which keeps the
            //  two in discrete balance, or with splitPressureGradient gauss
            //  cellForce(momentum face force) - grad(p)
            tmp<volVectorField> momentumForce(const volScalarField& p) const;

            //- phiHbyA += rAUf times the face force (the momentum face force,
            //  compressible), beside snGrad(p); no total flux through slip and
            //  symmetry patches; compressible, the hat mass flux rho_f phi^ too, so
            //  that phiHbyA is the total mass flux (the transonic phid carries both)
            void addToPhiHbyA
            (
                surfaceScalarField& phiHbyA,
                const surfaceScalarField& rAUf
            ) const;

            //- Incompressible, after the pressure equation: Ut (HbyA - rAU grad(p))
            //  += rAU times the face force reconstructed
            void addForce(volVectorField& Ut, const volScalarField& rAU) const;

            //- Foam::constrainHbyA for the equation of Ut, with the velocity's own
            //  patch types deciding which patches fix HbyA (the stock one when
            //  inactive)
            tmp<volVectorField> constrainHbyA
            (
                const tmp<volVectorField>& tHbyA,
                const volVectorField& Ut,
                const volScalarField& p
            ) const;

            //- phiTilde + phiHat (phiTilde itself when inactive)
            tmp<surfaceScalarField> totalFlux(const surfaceScalarField& phiTilde) const;

            //- Compressible, after the pressure equation: phi~ = phi - rho_f phi^ of
            //  the total mass flux phi
            void correctPhiTilde(const surfaceScalarField& phi);

            //- u = u~ + u^ (U's fixed-value patches keep u_b)
            void correctU();

            //- Compressible, with energySourceOn(): EEqn -= energySource; with
            //  fluxPressureWork (PIMPLE splitPressureWork flux) its u^.grad(p) in the
            //  flux form div(phiHat, p) besides
            void addEnergySource
            (
                fvScalarMatrix& EEqn,
                const volScalarField& p,
                const volVectorField& divTau,
                const bool fluxPressureWork
            ) const;


        // The case's fvOptions (splitVelocityOptions.C): options that name U act on
        // the total velocity of the equation solved for Utilde; those that name Utilde
        // act on it; without the coupling each is the stock call on U

            //- Does any option name U while the coupling is on?
            bool optionsOnU(const fv::optionList& fvOptions) const;

            //- The options' sources for the momentum equation, fvOptions(U) in stock
            tmp<fvVectorMatrix> momentumOptions(fv::optionList& fvOptions);

            //- The same for the compressible momentum equation, fvOptions(rho, U)
            tmp<fvVectorMatrix> momentumOptions
            (
                fv::optionList& fvOptions,
                const volScalarField& rho
            );

            //- The options' constraints on the momentum equation,
            //  fvOptions.constrain(UEqn) in stock
            void constrainOptions(fv::optionList& fvOptions, fvVectorMatrix& UEqn);

            //- The options' corrections of the velocity, fvOptions.correct(U) in stock
            void correctOptions(fv::optionList& fvOptions);


        // Compressible energy: restart and check (splitVelocityEnergy.C)

            //- At the start: he, K (and dpdt, when the h form uses it) are written
            //  with their old times and, on a restart from a time that has them, read
            //  back, so that the restart reproduces the straight run
            void restartEnergy
            (
                volScalarField& he,
                volScalarField& K,
                volScalarField* dpdt
            ) const;

            //- After the energy equation: stop, naming the cell, where he is not
            //  finite or below its value at T = 1 K (before the thermo turns it into a
            //  negative temperature without saying where)
            void checkEnergy
            (
                const volScalarField& he,
                const volScalarField& heAtOneKelvin
            ) const;


        // The particles' enthalpy dip, for the vpmDip scheme (splitVelocityEnergy.C)

            //- Do the particles carry the core's enthalpy dip (rust_vpm::dip)?
            bool hasEnthalpyDip() const;

            //- The particles' enthalpy dip h^ [J/kg] at the cell centres (and at the
            //  boundary faces), and its face values at the internal faces: those whose
            //  flux difference is the derivative of h^ at the cell centres, where point
            //  values of h^ would lag (rust_vpm::dip; docs/coupling.md, "The core's
            //  thermodynamic dip"). Evaluated once per particle move.
            const volScalarField& cellEnthalpyDip() const;
            const scalarField& faceEnthalpyDip() const;

            //- The internal faces in a uniform orthogonal lattice along their normal,
            //  to 1%: the face orthogonal, midway between the cell centres, and both
            //  cells as wide along the normal as the centres are apart. Only there do
            //  the face values' sums hold; faceEnthalpyDip is zero on the other faces.
            const boolList& dipLatticeFaces() const;


        // Output (splitVelocityReport.C)

            //- Total vorticity: curl of u~ plus omega^ of the particles at cell
            //  centres
            tmp<volVectorField> vorticity() const;

            //- The per-step health check of U, Utilde, p (and rho)
            void checkHealth() const;

            //- At a write time, before runTime.write(): mark the time incomplete
            //  (uniform/vpmWriting) until write() has written the particles
            void beginWrite() const;

            //- Write Utilde, Uhat, vorticity, vorticityHat and the particles at write
            //  times, then remove beginWrite's mark
            void write();

            //- One log line per step: particles, max|u^|, time in the library
            void report() const;
};


} // End namespace Foam

#endif
