/*---------------------------------------------------------------------------*\
Class
    Foam::splitVelocity

Description
    The split-velocity method (Huntley, Jones & Gaitonde, J. Aircraft 2019, Eqs. 10-15,
    20-25): u = u~ + u^, with u^ induced by vortex particles (rust-vpm, through the
    interface cxx generates from openfoam-bridge/src/bridge.rs) and u~ solved by the
    finite volume code. u~ is transported by the total flux phi~ + phi^ (phi^ the
    "grid flux" of a grid moving with -u^, the DLR-TAU form); the momentum source
    (Eq. 14) enters as a face force beside snGrad(p); boundary conditions constrain
    the total velocity. Compressible solvers (constructed with rho) carry the mass
    flux, the hat mass flux, the energy source of the split form, and re-evaluate the
    sources at every outer corrector. docs/coupling.md gives the formulation and
    docs/architecture.md one step's call sequence.

    Without constant/vpmProperties.toml the object is inactive and the solver is the
    stock one.

SourceFiles
    splitVelocity.C           the library: construction, registration, destruction
    splitVelocityI.H          inline access
    splitVelocityParticles.C  the particle sets, the advance, u^ and phi^
    splitVelocityFields.C     the split fields, the total flux and u = u~ + u^
    splitVelocityForces.C     the face forces and the solvers' force terms
    splitVelocityEnergy.C     compressible: the energy source, its restart and check
    splitVelocitySeeding.C    seeding
    splitVelocityReport.C     writing, restart state and the report
    splitVelocityOptions.C    the case's fvOptions
    splitVelocityNumerics.C   Utilde's schemes, solvers and relaxation from U's
    The parts it owns, each a class (.H, .C) of its own: splitBoundaryConditions,
    faceSegments, faceFits, particleSampler, particleEnthalpyDip, blowUpCheck,
    splitVelocityRegistryEntry; vpmLibrary, the library's calls and errors

\*---------------------------------------------------------------------------*/

#ifndef splitVelocity_H
#define splitVelocity_H

#include "fvCFD.H"
#include "clockTime.H"
#include <string>
#include "vpmLibrary.H"
#include "particleSampler.H"
#include "faceFits.H"
#include "particleEnthalpyDip.H"
#include "faceFluxPoints.H"
#include "splitBoundaryConditions.H"
#include "blowUpCheck.H"
#include "faceSegments.H"
#include "splitVelocityRegistryEntry.H"

namespace Foam
{

namespace fv
{
    class optionList;
}

class splitVelocity
{
    // Private data

        //- The mesh, u (read from and written to "U"), p (which patches fix it),
        //  the laminar nu [m2/s] (the particles' diffusion, the incompressible
        //  source) and rho (compressible solvers; null for incompressible ones)
        const fvMesh& mesh_;
        volVectorField& U_;
        const volScalarField& p_;
        scalar nu_;
        const volScalarField* rho_;

        //- The particle solver, empty when inactive
        autoPtr<rust::Box<vpm::Solver>> vpm_;

        //- The split fields: u~ [m/s], what the finite volume equations solve
        //  for, and phi~ [m3/s]; u^ at cell centres and boundary faces [m/s] and
        //  phi^ = u^_f.S_f [m3/s]
        autoPtr<volVectorField> UtildePtr_;
        autoPtr<surfaceScalarField> phiTildePtr_;
        autoPtr<volVectorField> UhatPtr_;
        autoPtr<surfaceScalarField> phiHatPtr_;

        //- The face force of the source, f.d|S_f|/(n.d) [m3/s2], the analogue of
        //  snGrad(p)|S_f|; compressible, the integral of Lap(u^).dl x deltaCoeff x
        //  |S_f| [m2/s] apart, which the face mu_eff multiplies
        autoPtr<surfaceScalarField> faceForcePtr_;
        autoPtr<surfaceScalarField> faceLaplacianPtr_;

        //- Compressible: the inviscid acceleration a = -s_m(u^)/rho at cell
        //  centres [m/s2], for the energy source; this outer corrector's momentum
        //  face force [kg m/s2] and, with splitPressureGradient gauss (gaussGradp_:
        //  the pressure by fvc::grad(p), the particles' force by cellForce), its
        //  cell fit [kg/m2/s2] (updateMomentumForce)
        autoPtr<volVectorField::Internal> accelerationPtr_;
        autoPtr<surfaceScalarField> momentumForcePtr_;
        autoPtr<volVectorField> cellMomentumForcePtr_;
        bool gaussGradp_ = false;

        //- The parts, each a class of its own: u~'s boundary conditions, the
        //  face sources' segments, the cell-centred fits, u~ at the particles,
        //  the particles' enthalpy dip, the blow-up check, and this object's
        //  entry in the mesh's registry while it is active
        autoPtr<splitBoundaryConditions> boundaries_;
        autoPtr<faceSegments> segments_;
        autoPtr<faceFits> fits_;
        autoPtr<particleSampler> sampler_;
        autoPtr<particleEnthalpyDip> dip_;
        autoPtr<faceFluxPoints> faceFlux_;
        blowUpCheck health_;
        autoPtr<splitVelocityRegistryEntry> registryEntry_;

        //- Library point sets: cell centres and the faces' points; compressible, cell
        //  centres with the gradient
        size_t centreSet_;
        size_t cellSet_;

        //- The active components, for the log; the components' switches
        //  ([sources], [output] of vpmProperties.toml): mu Lap(u^) in the
        //  compressible face force, the compressible energy source, particle
        //  files; a at the cell centres (cellSet_: for the energy source, and for
        //  cellForce's debug output vpmCellRhoA)
        std::string components_;
        bool laplacian_;
        bool energySource_;
        bool particleOutput_;
        bool cellAcceleration_ = false;

        //- The entries inheritNumerics gave Utilde ("divSchemes/div(phi,Utilde)",
        //  "solvers/Utilde"...), and whether it has run
        List<string> numericsTaken_;
        bool numericsChecked_ = false;

        //- Started from a time this solver wrote (Utilde and phiTilde read)? The
        //  particles read from the start time's uniform/vpmParticles.csv (not made
        //  from [[vortex]]: the case's U then holds them)?
        bool restarted_;
        bool particlesRead_ = false;

        //- Wall time in the library this step and in total [s]; this step's in
        //  advance, cell and face u^, face sources, and the sampling of u~ within
        //  advance [s]
        scalar stepLibraryTime_;
        scalar totalLibraryTime_;
        FixedList<scalar, 4> phaseTime_;

        //- Seeding ([seeding]): the cells next to the line whose vorticity the
        //  library reads (-1: another rank's; empty without seeding); this step's
        //  particles seeded, wall time [s], and max|u~ + u^ - u|/max|u| after the
        //  transfer
        bool seeding_;
        labelList seedBand_;
        label seededNow_;
        scalar seedTime_;
        scalar transferError_;


    // Private Member Functions

        // Construction, in the constructor's order (splitVelocity.C and the files
        // of each step's concern)

            //- The library from the case's vpmProperties.toml, with a restart's
            //  particles, registered with the mesh; false (the library freed, the
            //  object inactive) if it neither has particles nor seeds any
            bool createLibrary(const fileName& config);

            //- Stop unless the mesh is 2D in the x-y plane;
            //  the library's components and description to the log
            void checkCase(const fileName& config) const;
            void describe();

            //- Utilde's schemes, solvers and relaxation factors from U's where the
            //  case gives none (splitVelocityNumerics.C), again at a step whose
            //  re-read dictionaries lost an entry taken (numericsInherited false)
            void inheritNumerics();
            bool numericsInherited() const;

            //- u~ (read on a restart from a time this solver wrote), u^, phi^ and
            //  the face force; the components' switches and their fields
            void createFields();
            void readComponents();

            //- The library's point sets: cell and face centres (and, compressible,
            //  cell centres with the gradient); the seeding line and the cells it
            //  reads; the library's state written with the start time, if any
            void createPointSets();
            void createSeeding();
            void readState();

            //- u^ at the start, then u~ = u - u^ (or u~ = U and u = U + u^, the
            //  vortex superposed: initialVortexSuperposed) and phi~, unless read
            void initialiseUtilde();

            //- Whether the [[vortex]] particles are added to the case's initial U
            //  ([initial] vortex; auto: from U's circulation around the particles
            //  against theirs); the seeding's relative threshold from the start's
            //  mesh vorticity
            bool initialVortexSuperposed() const;
            void seedingReference();


        // The library and the case's files (splitVelocity.C, splitVelocityReport.C)

            //- The particle solver (the object must be active)
            inline vpm::Solver& solver();
            inline const vpm::Solver& solver() const;

            //- vpmLibrary::call at this run's time
            template<class Call>
            auto call(const char* what, const Call& f) const -> decltype(f());

            //- The case's constant/vpmProperties.toml as an absolute path (the -case
            //  directory's, or the undecomposed case's for a processor directory
            //  without one)
            static fileName configFile(const Time& runTime);

            //- The mark of a time being written: timePath/uniform/vpmWriting
            static fileName writingMark(const fileName& timePath);


        // The particle field on the mesh (splitVelocityParticles.C)

            //- Evaluate u^, phi^ and (withSource) the face force at time t, with u~
            //  from the previous level
            void evaluate(scalar t, bool withSource);


        // Boundary conditions (splitVelocityFields.C)

            //- u~'s boundary values from u's and u^'s (boundaries_)
            void constrainUtilde();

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
            //  acceleration a, evaluateCellAcceleration) from the latest particle
            //  evaluation and the current u~
            void faceSources();
            void evaluateCellAcceleration();

            //- Compressible: the momentum face force rho_f a.d|S_f|/(n.d)
            //  + mu_f Lap(u^)... [kg m/s2], the analogue of snGrad(p)*magSf
            tmp<surfaceScalarField> momentumFaceForce
            (
                const surfaceScalarField& rhof,
                const volScalarField& muEff
            ) const;

            //- With the debug switch, at write times: faceFits::cellForce's result
            //  (vpmCellForce), fvc::reconstruct of the same face force
            //  (vpmCellForceReconstruct) and, compressible, rho a from the particles
            //  (vpmCellRhoA)
            void writeCellForceChecks
            (
                const volVectorField& cellF,
                const surfaceScalarField& faceForce
            ) const;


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
            //  taken out of u~ and phi~ at every stored time level; (curl u~).z of
            //  one cell, Gauss linear as fvc::curl [1/s]
            void transferSeeded();
            scalar curlZ(const label celli) const;


public:

    //- Runtime type information, for the debug switch: with DebugSwitches
    //  { splitVelocity 1; } in controlDict, the write times get writeCellForceChecks'
    //  fields, which tests/test_cell_force.py compares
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


        // Access (splitVelocityI.H)

            //- Is the coupling on? Did the run start from a time this solver
            //  wrote (Utilde, phiTilde)? Compressible: is the energy source on
            //  ([sources] energy)?
            inline bool active() const;
            inline bool restarted() const;
            inline bool energySourceOn() const;

            //- The split fields, and the face force (the analogue of
            //  snGrad(p)*magSf [m3/s2])
            inline volVectorField& Utilde();
            inline surfaceScalarField& phiTilde();
            inline const volVectorField& Uhat() const;
            inline const surfaceScalarField& phiHat() const;
            inline const surfaceScalarField& faceForce() const;

            //- The particles' enthalpy dip (the coupling must be active)
            inline const particleEnthalpyDip& enthalpyDip() const;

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

            //- Incompressible, after the pressure equation: Ut += rAU times the
            //  face force reconstructed (Ut = HbyA - rAU grad(p))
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
            //  the total mass flux phi. correctU: u = u~ + u^ (U's fixed values kept)
            void correctPhiTilde(const surfaceScalarField& phi);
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

            //- The options' constraints on the momentum equation and corrections
            //  of the velocity: fvOptions.constrain(UEqn), fvOptions.correct(U)
            void constrainOptions(fv::optionList& fvOptions, fvVectorMatrix& UEqn);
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

            //- After the energy equation: blowUpCheck::checkEnergy
            void checkEnergy
            (
                const volScalarField& he,
                const volScalarField& heAtOneKelvin
            ) const;


        // Output (splitVelocityReport.C)

            //- Total vorticity: curl of u~ plus omega^ of the particles at cell
            //  centres
            tmp<volVectorField> vorticity() const;

            //- At a write time, before runTime.write(), beginWrite marks the time
            //  incomplete (uniform/vpmWriting); after it, write writes Uhat,
            //  vorticity, vorticityHat and the particles, then removes the mark
            void beginWrite() const;
            void write();

            //- One log line per step: particles, max|u^|, time in the library
            void report() const;
};


} // End namespace Foam

#include "splitVelocityI.H"

#endif
