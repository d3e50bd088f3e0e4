/*---------------------------------------------------------------------------*\
    splitVelocity: the case's fvOptions on the momentum equation the solver solves.

    A stock case's fvOptions name U (explicitPorositySource, meanVelocityForce,
    actuationDiskSource, limitVelocity...). With the coupling on, the finite-volume
    equation is for Utilde, so OpenFOAM's optionList, which selects options by the name
    of the equation's field, would skip every one of them without a word (the porous
    blockage of a stock tutorial vanished from the coupled run). Here an option on U acts
    on the total velocity u = Utilde + Uhat:

    - sources (addSup) are assembled on U, where they see the total velocity, and the
      matrix is moved onto Utilde: M[u] = M'[u~] when u = u~ + u^, with the same
      coefficients and the source less M's linear part applied to u^;
    - constraints (constrain) act on the Utilde equation written for U, by the same
      move there and back, so a fixed value or a mean-velocity rescaling holds for u;
    - corrections (correct) act on U = Utilde + Uhat, and Utilde = U - Uhat after.

    Options that name Utilde still act on it directly. Without the coupling each call is
    the stock one, so the solver is stock, byte for byte.
\*---------------------------------------------------------------------------*/

#include "splitVelocity.H"
#include "profiling.H"
#include "fvOptionList.H"

// * * * * * * * * * * * * * * * Local helpers * * * * * * * * * * * * * * * //

namespace
{

//- M's linear part applied to x, without the source: diag x - H(x) plus the patch
//  coefficients (internalCoeffs on the patch cells, and for coupled patches the
//  neighbour's boundaryCoeffs), i.e. the volume-integrated M[x] + source
Foam::tmp<Foam::vectorField> linearPart
(
    const Foam::fvVectorMatrix& M,
    const Foam::volVectorField& x
)
{
    using namespace Foam;

    tmp<vectorField> tLx(new vectorField(x.size(), Zero));
    vectorField& Lx = tLx.ref();
    if (M.hasDiag())
    {
        Lx = M.diag()*x.primitiveField();
    }
    if (M.hasUpper() || M.hasLower())
    {
        Lx -= M.lduMatrix::H(x.primitiveField());
    }
    forAll(x.boundaryField(), patchi)
    {
        const vectorField& ic = M.internalCoeffs()[patchi];
        if (ic.empty())
        {
            continue;
        }
        const labelUList& cells = M.lduAddr().patchAddr(patchi);
        forAll(cells, facei)
        {
            Lx[cells[facei]] += cmptMultiply(ic[facei], x[cells[facei]]);
        }
        const fvPatchVectorField& xp = x.boundaryField()[patchi];
        if (xp.coupled())
        {
            const vectorField xNbr(xp.patchNeighbourField());
            const vectorField& bc = M.boundaryCoeffs()[patchi];
            forAll(cells, facei)
            {
                Lx[cells[facei]] -= cmptMultiply(bc[facei], xNbr[facei]);
            }
        }
    }
    return tLx;
}


//- Copy M's coefficients into Mto, a matrix of the same dimensions on another field,
//  with the source shifted by sign L(shift): with sign -1, M[to + shift] = Mto[to]
void moveMatrix
(
    const Foam::fvVectorMatrix& M,
    Foam::fvVectorMatrix& Mto,
    const Foam::volVectorField& shift,
    const Foam::scalar sign
)
{
    Mto.Foam::lduMatrix::operator=(M);
    Mto.internalCoeffs() = M.internalCoeffs();
    Mto.boundaryCoeffs() = M.boundaryCoeffs();
    Mto.source() = M.source() + sign*linearPart(M, shift);
}

} // End anonymous namespace


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

bool Foam::splitVelocity::optionsOnU(const fv::optionList& fvOptions) const
{
    return active() && fvOptions.appliesToField(U_.name());
}


Foam::tmp<Foam::fvVectorMatrix> Foam::splitVelocity::momentumOptions
(
    fv::optionList& fvOptions
)
{
    addProfiling(splitVelocity, "splitVelocity::momentumOptions");
    if (!active())
    {
        return fvOptions(U_);
    }
    tmp<fvVectorMatrix> tSource(fvOptions(*UtildePtr_));
    if (optionsOnU(fvOptions))
    {
        const tmp<fvVectorMatrix> tOnU(fvOptions(U_));
        fvVectorMatrix moved(*UtildePtr_, tOnU().dimensions());
        moveMatrix(tOnU(), moved, *UhatPtr_, -1);
        tSource.ref() += moved;
    }
    return tSource;
}


Foam::tmp<Foam::fvVectorMatrix> Foam::splitVelocity::momentumOptions
(
    fv::optionList& fvOptions,
    const volScalarField& rho
)
{
    addProfiling(splitVelocity, "splitVelocity::momentumOptions");
    if (!active())
    {
        return fvOptions(rho, U_);
    }
    tmp<fvVectorMatrix> tSource(fvOptions(rho, *UtildePtr_));
    if (optionsOnU(fvOptions))
    {
        const tmp<fvVectorMatrix> tOnU(fvOptions(rho, U_));
        fvVectorMatrix moved(*UtildePtr_, tOnU().dimensions());
        moveMatrix(tOnU(), moved, *UhatPtr_, -1);
        tSource.ref() += moved;
    }
    return tSource;
}


void Foam::splitVelocity::constrainOptions
(
    fv::optionList& fvOptions,
    fvVectorMatrix& UEqn
)
{
    addProfiling(splitVelocity, "splitVelocity::constrainOptions");
    fvOptions.constrain(UEqn);
    if (!optionsOnU(fvOptions))
    {
        return;
    }
    // UEqn written for U (UEqn[U - u^]), constrained there, and moved back
    fvVectorMatrix onU(U_, UEqn.dimensions());
    moveMatrix(UEqn, onU, *UhatPtr_, 1);
    const vectorField U0(U_.primitiveField());
    fvOptions.constrain(onU);
    moveMatrix(onU, UEqn, *UhatPtr_, -1);

    // A fixed value (fvMatrix::setValues) is also written into the equation's field,
    // the solver's first guess: the same for Utilde, or the solution would differ from
    // stock's by the solver's relative tolerance
    volVectorField& Ut = *UtildePtr_;
    const vectorField& Uh = UhatPtr_().primitiveField();
    forAll(U0, celli)
    {
        if (U_[celli] != U0[celli])
        {
            Ut[celli] = U_[celli] - Uh[celli];
        }
    }
}


void Foam::splitVelocity::correctOptions(fv::optionList& fvOptions)
{
    addProfiling(splitVelocity, "splitVelocity::correctOptions");
    if (!active())
    {
        fvOptions.correct(U_);
        return;
    }
    volVectorField& Ut = *UtildePtr_;
    fvOptions.correct(Ut);
    if (!optionsOnU(fvOptions))
    {
        return;
    }
    U_.primitiveFieldRef() = Ut.primitiveField() + UhatPtr_().primitiveField();
    fvOptions.correct(U_);
    Ut.primitiveFieldRef() = U_.primitiveField() - UhatPtr_().primitiveField();
}


// ************************************************************************* //
