/*---------------------------------------------------------------------------*\
    splitVelocity, compressible: the energy equation's source of the split form, the
    restart and the check of the energy, and the particles' enthalpy dip that the
    vpmDip interpolation scheme (vpmDip.C) reads.
\*---------------------------------------------------------------------------*/

#include "splitVelocity.H"
#include "profiling.H"
#include <cmath>
#include <vector>

// The library's slices and point lists, unqualified (vpmLibrary.H)
namespace Foam { using namespace vpmLibrary; }

// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

Foam::tmp<Foam::volScalarField::Internal> Foam::splitVelocity::energySource
(
    const volScalarField& p,
    const volVectorField& divTau
) const
{
    addProfiling(splitVelocity, "splitVelocity::energySource");
    const volVectorField::Internal& Uhat = UhatPtr_();
    const volVectorField::Internal& Ut = UtildePtr_();
    return
        (Uhat & fvc::grad(p)().internalField())
      + rho_->internalField()*(Ut & accelerationPtr_())
      - (Uhat & divTau.internalField());
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::splitVelocity::addEnergySource
(
    fvScalarMatrix& EEqn,
    const volScalarField& p,
    const volVectorField& divTau,
    const bool fluxPressureWork
) const
{
    addProfiling(splitVelocity, "splitVelocity::addEnergySource");
    EEqn -= energySource(p, divTau);
    if (fluxPressureWork)
    {
        // u^.grad(p) of the source in the flux form div(phiHat, p) (phiHat is
        // divergence-free face by face), with the scheme of div(phiv,p): it then
        // cancels the u^ part of div(phiv,p) exactly, and the pressure work left
        // is that of Utilde (PIMPLE splitPressureWork)
        const volScalarField::Internal work
        (
            (Uhat().internalField() & fvc::grad(p)().internalField())
          - fvc::div(phiHat(), p, "div(phiv,p)")().internalField()
        );
        EEqn += work;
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
    addProfiling(splitVelocity, "splitVelocity::checkEnergy");
    health_.checkEnergy(he, heAtOneKelvin);
}


// ************************************************************************* //
