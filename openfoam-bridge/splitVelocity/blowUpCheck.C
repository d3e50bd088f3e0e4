/*---------------------------------------------------------------------------*\
    blowUpCheck: the per-step check of the fields against their scales at the
    start. See blowUpCheck.H.
\*---------------------------------------------------------------------------*/

#include "blowUpCheck.H"
#include "emptyFvPatchFields.H"
#include <cmath>

// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

Foam::word Foam::blowUpCheck::lastGoodTime() const
{
    return lastWrite_.empty() ? word("none (only the start)") : lastWrite_;
}


void Foam::blowUpCheck::checkField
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
            << factor_ << " x the largest at the start). "
            << "The fields of this step are not written; last good time written: "
            << lastGoodTime()
            << exit(FatalError);
    }
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::blowUpCheck::blowUpCheck(const fvMesh& mesh)
:
    mesh_(mesh),
    factor_(100),
    UScale_(1),
    pRef_(0),
    pScale_(1),
    rhoScale_(1)
{}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::blowUpCheck::setScales
(
    const volVectorField& U,
    const volVectorField& Uhat,
    const volScalarField& p,
    const volScalarField* rho
)
{
    scalar UMax = gMax(mag(U.primitiveField())());
    forAll(U.boundaryField(), patchi)
    {
        const fvPatchVectorField& Ub = U.boundaryField()[patchi];
        if (!isA<emptyFvPatchVectorField>(Ub) && Ub.size())
        {
            UMax = max(UMax, max(mag(Ub)));
        }
    }
    reduce(UMax, maxOp<scalar>());
    UMax = max(UMax, gMax(mag(Uhat.primitiveField())()));
    UScale_ = max(UMax, SMALL);
    rhoScale_ = rho ? gMax(rho->primitiveField()) : 1.0;
    pRef_ = gAverage(p.primitiveField());
    pScale_ = gMax(mag(p.primitiveField() - pRef_)());
    pScale_ = max(pScale_, 0.5*sqr(UScale_)*rhoScale_);
    if (rho)
    {
        const scalar c = sqrt(1.4*max(pRef_, SMALL)/max(rhoScale_, SMALL));
        pScale_ = max(pScale_, rhoScale_*c*UScale_);
    }
}


void Foam::blowUpCheck::check
(
    const volVectorField& U,
    const volVectorField& Utilde,
    const volScalarField& p,
    const volScalarField* rho
) const
{
    // The first bad step stops the run, naming the field, the cell and where; nothing of
    // it is written (the solver writes after the check)
    checkField("U", mag(U.primitiveField())(), factor_*UScale_);
    checkField("Utilde", mag(Utilde.primitiveField())(), factor_*UScale_);
    const scalarField dp(mag(p.primitiveField() - pRef_));
    checkField("p", dp, factor_*max(pScale_, VSMALL));
    if (rho)
    {
        checkField("rho", mag(rho->primitiveField())(), factor_*rhoScale_);
    }
}


void Foam::blowUpCheck::checkEnergy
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
            << " written; last good time written: " << lastGoodTime()
            << exit(FatalError);
    }
}


// ************************************************************************* //
