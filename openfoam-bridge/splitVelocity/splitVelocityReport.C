/*---------------------------------------------------------------------------*\
    splitVelocity: what a run writes and says, and reads back. The fields and the
    particle files at write times, the library's state read back on a restart, the
    health check (its scales from the start, the per-step check of the fields) and the
    per-step report.
\*---------------------------------------------------------------------------*/

#include "splitVelocity.H"
#include "profiling.H"
#include "OFstream.H"
#include <cmath>
#include <vector>

// The library's slices and point lists, unqualified (vpmLibrary.H)
namespace Foam { using namespace vpmLibrary; }

// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

void Foam::splitVelocity::readState()
{
    // The library's state written with the start time (beside its particles, read in
    // createLibrary)
    const Time& runTime = mesh_.time();
    const fileName state(runTime.timePath()/"uniform"/"vpmState.toml");
    if (isFile(state))
    {
        call(state.c_str(), [&]{ solver().read_state(state); });
    }
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::tmp<Foam::volVectorField> Foam::splitVelocity::vorticity() const
{
    tmp<volVectorField> tw(new volVectorField("vorticity", fvc::curl(*UtildePtr_)));
    std::vector<double> x, y;
    xy(mesh_.C().primitiveField(), x, y);
    std::vector<double> omega(x.size());
    call
    (
        "cell vorticity",
        [&]{ solver().vorticity_at(input(x), input(y), output(omega)); }
    );
    volVectorField& w = tw.ref();
    forAll(w, celli)
    {
        w[celli].z() += omega[celli];
    }
    return tw;
}


Foam::fileName Foam::splitVelocity::writingMark(const fileName& timePath)
{
    return timePath/"uniform"/"vpmWriting";
}


void Foam::splitVelocity::checkStartWritten(const Time& runTime)
{
    // The start time must have been written completely: beginWrite's mark gone (the
    // particles and the state were written after the fields), and, if a coupled solver
    // wrote its fields (Utilde), its particles with them. Before any field is read, so
    // that a partial time gets this message rather than a missing field's; only for a
    // coupled run (with vpmProperties.toml)
    if (!isFile(configFile(runTime)))
    {
        return;
    }
    const fileName mark(writingMark(runTime.timePath()));
    const fileName particles(runTime.timePath()/"uniform"/"vpmParticles.csv");
    const bool marked = isFile(mark);
    const bool orphan =
        !marked && isFile(runTime.timePath()/"Utilde") && !isFile(particles);
    if (!marked && !orphan)
    {
        return;
    }
    // The latest earlier time that is complete, for the message
    word previous("none");
    for (const instant& t : runTime.times())
    {
        const fileName dir(runTime.path()/t.name());
        if
        (
            t.value() < runTime.value() - 0.5*runTime.deltaTValue()
         && !isFile(writingMark(dir))
         && (isFile(dir/"uniform"/"vpmParticles.csv") || !isFile(dir/"Utilde"))
        )
        {
            previous = t.name();
        }
    }
    FatalErrorInFunction
        << "time " << runTime.timeName() << " was not completely written: "
        << (marked
            ? mark + " is still there (the run stopped while writing this time:"
              " its fields or particles may be partial)"
            : "it has Utilde (written by a coupled solver) but no " + particles
              + " (written with [output] particles = false, or stopped before them)")
        << ". Restart from an earlier time (the latest complete one: " << previous
        << "), e.g. remove " << runTime.timePath() << exit(FatalError);
}


void Foam::splitVelocity::beginWrite() const
{
    if (!active() || !mesh_.time().writeTime())
    {
        return;
    }
    const fileName mark(writingMark(mesh_.time().timePath()));
    mkDir(mark.path());
    OFstream os(mark);
    os  << "// Written by splitVelocity::beginWrite before this time's fields and removed"
        << " after its particles: a time that still has it was not completely written"
        << endl;
    if (!os.good())
    {
        FatalErrorInFunction
            << "cannot write " << mark << exit(FatalError);
    }
}


void Foam::splitVelocity::write()
{
    addProfiling(splitVelocity, "splitVelocity::write");
    if (!active() || !mesh_.time().writeTime())
    {
        return;
    }
    // (Utilde and phiTilde are written by runTime.write(), with their old times)
    UhatPtr_().write();
    tmp<volVectorField> w(vorticity());
    w().write();
    volVectorField wHat("vorticityHat", w() - fvc::curl(*UtildePtr_));
    wHat.write();

    Info<< "splitVelocity: evaluated since the start: "
        << std::string(solver().counters()).c_str() << endl;
    const fileName dir(mesh_.time().timePath()/"uniform");
    if (particleOutput_)
    {
        mkDir(dir);
        call("write particles", [&]{ solver().write_particles(dir/"vpmParticles.csv"); });
        call("write state", [&]{ solver().write_state(dir/"vpmState.toml"); });
    }
    rm(writingMark(mesh_.time().timePath()));
    health_.written(mesh_.time().timeName());
}


void Foam::splitVelocity::report() const
{
    addProfiling(splitVelocity, "splitVelocity::report");
    if (!active())
    {
        return;
    }
    health_.check(U_, *UtildePtr_, p_, rho_);
    const size_t n = solver().particle_count();
    const size_t removed = solver().removed_count();
    const size_t remeshes = solver().remesh_count();
    // Invariants: circulation (particles, mesh curl u~, total), kinetic energy
    // 1/2 sum |u|^2 V (times rho compressible), per unit depth
    const scalar depth = mesh_.bounds().span().z();
    const double gammaParticles =
        call("circulation", [&]{ return solver().circulation(); });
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
    // The particle steps within this CFD step (rust_vpm::coupling::substeps): said when
    // there were several, warned when [substeps] max_count held them short
    const vpm::Substeps sub = solver().substeps();
    if (sub.limited)
    {
        WarningInFunction
            << "time " << mesh_.time().timeName() << ": the particles took the most"
            << " sub-steps allowed, [substeps] max_count = " << label(sub.max_count)
            << ", and the fastest core still turned " << sub.rotation << " rad in each"
            << " (max_rotation " << sub.max_rotation << "): their integration is"
            << " coarser than asked. Raise max_count or shorten deltaT" << endl;
    }
    else if (sub.count > 1)
    {
        Info<< "splitVelocity: particle sub-steps = " << label(sub.count)
            << " (the fastest core turns " << sub.rotation << " rad in each, [substeps]"
            << " max_rotation " << sub.max_rotation << ")" << endl;
    }
    if (seeding_)
    {
        const vpm::SeedingCounts c =
            call("seeding counts", [&]{ return solver().seeding_counts(); });
        Info<< "splitVelocity: seeded = " << seededNow_ << " (attempts "
            << label(c.attempts) << ", total " << label(c.total) << ", Gamma seeded "
            << c.gamma << " m2/s, " << seedTime_ << " s)";
        if (seededNow_ > 0)
        {
            Info<< "; after the transfer max|Utilde + Uhat - U|/max|U| = " << transferError_;
        }
        Info<< endl;
    }
}


// ************************************************************************* //
