/*---------------------------------------------------------------------------*\
    splitVelocity: the fields' boundary conditions. The patch types of u~ from those
    of u, u~_b = u_b - u^_b on fixed-value patches, no total flux through slip and
    symmetry patches, the total flux and u = u~ + u^.
\*---------------------------------------------------------------------------*/

#include "splitVelocity.H"
#include "basicSymmetryFvPatchField.H"
#include "zeroGradientFvPatchField.H"
#include "fixedValueFvPatchField.H"

// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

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


void Foam::splitVelocity::constrainUtilde()
{
    volVectorField& Ut = *UtildePtr_;
    for (const label patchi : fixedValuePatches_)
    {
        Ut.boundaryFieldRef()[patchi] ==
            U_.boundaryField()[patchi] - UhatPtr_().boundaryField()[patchi];
    }
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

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


void Foam::splitVelocity::correctU()
{
    U_ = *UtildePtr_ + *UhatPtr_;
    U_.correctBoundaryConditions();
}


// ************************************************************************* //
