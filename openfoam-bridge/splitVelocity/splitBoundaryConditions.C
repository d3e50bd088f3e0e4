/*---------------------------------------------------------------------------*\
    splitBoundaryConditions: u~'s conditions from u's. See
    splitBoundaryConditions.H.
\*---------------------------------------------------------------------------*/

#include "splitBoundaryConditions.H"
#include "basicSymmetryFvPatchField.H"
#include "zeroGradientFvPatchField.H"
#include "fixedValueFvPatchField.H"
#include "mixedFvPatchFields.H"
#include "directionMixedFvPatchFields.H"

// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::splitBoundaryConditions::splitBoundaryConditions(const volVectorField& U)
:
    UtildeTypes_(U.boundaryField().size())
{
    const volVectorField::Boundary& Ub = U.boundaryField();
    wordList& types = UtildeTypes_;
    forAll(Ub, patchi)
    {
        const fvPatchVectorField& pf = Ub[patchi];
        // The fixedValue family (noSlip, uniformFixedValue, timeVaryingMapped,
        // flowRateInletVelocity, turbulentInlet...)
        if (isA<fixedValueFvPatchVectorField>(pf))
        {
            types[patchi] = "fixedValue";
            fixedValuePatches_.append(patchi);
        }
        // The mixed families (inletOutlet, freestream, freestreamVelocity, and
        // pressureInletOutletVelocity's directionMixed): u~ gets a plain mixed
        // condition whose coefficients follow u's at every step (constrainUtilde)
        else if (isA<mixedFvPatchVectorField>(pf))
        {
            types[patchi] = mixedFvPatchVectorField::typeName;
            mixedPatches_.append(patchi);
        }
        else if (isA<directionMixedFvPatchVectorField>(pf))
        {
            types[patchi] = directionMixedFvPatchVectorField::typeName;
            directionMixedPatches_.append(patchi);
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
                << nl << "    Supported: the fixedValue family (noSlip,"
                << " flowRateInletVelocity, turbulentInlet...), the mixed family"
                << " (inletOutlet, freestream, freestreamVelocity...),"
                << " directionMixed (pressureInletOutletVelocity), zeroGradient,"
                << " slip/symmetry/symmetryPlane, and constraint patches."
                << exit(FatalError);
        }
    }
}


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

template<class MixedPatch>
void Foam::splitBoundaryConditions::followMixed
(
    const label patchi,
    const volVectorField& U,
    const volVectorField& Uhat,
    volVectorField& Utilde
)
{
    const MixedPatch& Up = refCast<const MixedPatch>(U.boundaryField()[patchi]);
    MixedPatch& Utp = refCast<MixedPatch>(Utilde.boundaryFieldRef()[patchi]);
    Utp.refValue() = Up.refValue() - Uhat.boundaryField()[patchi];
    Utp.refGrad() = Up.refGrad();
    Utp.valueFraction() = Up.valueFraction();
    Utp.evaluate();
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::splitBoundaryConditions::constrain
(
    const volVectorField& U,
    const volVectorField& Uhat,
    volVectorField& Utilde
) const
{
    const volVectorField::Boundary& Uhatb = Uhat.boundaryField();
    for (const label patchi : fixedValuePatches_)
    {
        Utilde.boundaryFieldRef()[patchi] == U.boundaryField()[patchi] - Uhatb[patchi];
    }

    // A mixed condition on u, u_b = f u_ref + (1 - f)(u_P + g/delta), holds for u~ with
    // u~_ref = u_ref - u^_b, the same fraction f (u's own, which inletOutlet and
    // pressureInletOutletVelocity set from the total flux phi) and the same gradient:
    // where u is fixed, u~ + u^ is; where it is zero-gradient, u~ is, as on zeroGradient
    // patches (the gradient of u^ across the face is not added)
    for (const label patchi : mixedPatches_)
    {
        followMixed<mixedFvPatchVectorField>(patchi, U, Uhat, Utilde);
    }
    for (const label patchi : directionMixedPatches_)
    {
        followMixed<directionMixedFvPatchVectorField>(patchi, U, Uhat, Utilde);
    }
}


// ************************************************************************* //
