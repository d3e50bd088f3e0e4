/*---------------------------------------------------------------------------*\
    splitVelocity: the split fields and their boundary conditions. u~, u^, phi^ and
    the face force (u~ and phi~ read on a restart, otherwise u~ = u - u^ at the start),
    the fields of the optional components, the patch types of u~ from those of u,
    u~_b = u_b - u^_b on fixed-value patches, no total flux through slip and symmetry
    patches, the total flux, phi~ from the compressible total and u = u~ + u^.
\*---------------------------------------------------------------------------*/

#include "splitVelocity.H"
#include "basicSymmetryFvPatchField.H"
#include "zeroGradientFvPatchField.H"
#include "fixedValueFvPatchField.H"

// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

void Foam::splitVelocity::createFields()
{
    const Time& runTime = mesh_.time();

    // A restart from a time this solver wrote reads Utilde and phiTilde (with their old
    // times, Utilde_0 and phiTilde_0, which the backward scheme and ddtCorr need), so it
    // reproduces the uninterrupted run; otherwise u~ = u - u^ (initialiseUtilde)
    const wordList UtildeTypes(UtildePatchTypes());
    IOobject UtildeIO
    (
        "Utilde",
        runTime.timeName(),
        mesh_,
        IOobject::MUST_READ,
        IOobject::AUTO_WRITE
    );
    restarted_ =
        UtildeIO.typeHeaderOk<volVectorField>(true)
     && IOobject
        (
            "phiTilde", runTime.timeName(), mesh_, IOobject::MUST_READ
        ).typeHeaderOk<surfaceScalarField>(true);
    if (restarted_)
    {
        UtildePtr_.reset(new volVectorField(UtildeIO, mesh_));
    }
    else
    {
        UtildeIO.readOpt() = IOobject::NO_READ;
        UtildePtr_.reset
        (
            new volVectorField
            (
                UtildeIO,
                mesh_,
                dimensionedVector(U_.dimensions(), Zero),
                UtildeTypes
            )
        );
    }
    UhatPtr_.reset
    (
        new volVectorField
        (
            IOobject("Uhat", runTime.timeName(), mesh_),
            mesh_,
            dimensionedVector(U_.dimensions(), Zero),
            calculatedFvPatchVectorField::typeName
        )
    );
    phiHatPtr_.reset
    (
        new surfaceScalarField
        (
            IOobject("phiHat", runTime.timeName(), mesh_),
            mesh_,
            dimensionedScalar(dimVolume/dimTime, Zero)
        )
    );
    faceForcePtr_.reset
    (
        new surfaceScalarField
        (
            IOobject("faceForce", runTime.timeName(), mesh_),
            mesh_,
            dimensionedScalar(dimVolume/dimTime/dimTime, Zero)
        )
    );

    // Fluxes and face forces change sign with the face orientation
    phiHatPtr_->setOriented();
    faceForcePtr_->setOriented();
}


void Foam::splitVelocity::readComponents()
{
    // Components ([sources], [output]): what is off is neither allocated nor evaluated
    laplacian_ = solver().wants_laplacian();
    energySource_ = solver().wants_energy() && rho_;
    cellAcceleration_ = rho_ && (energySource_ || debug);
    particleOutput_ = solver().wants_particle_output();
    if (!particleOutput_)
    {
        Info<< "splitVelocity: particle output off: this run cannot be restarted"
            << " with its particles" << endl;
    }
    const Time& runTime = mesh_.time();
    if (rho_ && laplacian_)
    {
        faceLaplacianPtr_.reset
        (
            new surfaceScalarField
            (
                IOobject("faceLaplacian", runTime.timeName(), mesh_),
                mesh_,
                dimensionedScalar(dimVelocity, Zero)
            )
        );
        faceLaplacianPtr_->setOriented();
    }
    if (cellAcceleration_)
    {
        accelerationPtr_.reset
        (
            new volVectorField::Internal
            (
                IOobject("vpmAcceleration", runTime.timeName(), mesh_),
                mesh_,
                dimensionedVector(dimAcceleration, Zero)
            )
        );
    }
}


void Foam::splitVelocity::initialiseUtilde()
{
    // u^ at the start; u~ = u - u^ unless read (the source is first needed after the
    // first advance)
    const Time& runTime = mesh_.time();
    evaluate(runTime.value(), false);
    volVectorField& Ut = *UtildePtr_;
    if (restarted_)
    {
        Info<< "splitVelocity: Utilde and phiTilde read from " << runTime.timeName()
            << endl;
        phiTildePtr_.reset
        (
            new surfaceScalarField
            (
                IOobject
                (
                    "phiTilde", runTime.timeName(), mesh_,
                    IOobject::MUST_READ, IOobject::AUTO_WRITE
                ),
                mesh_
            )
        );
        return;
    }

    Ut.primitiveFieldRef() = U_.primitiveField() - UhatPtr_().primitiveField();
    constrainUtilde();
    Ut.correctBoundaryConditions();

    // phi~: the volume flux, or (compressible) the mass flux rho_f u~_f.S_f
    phiTildePtr_.reset
    (
        new surfaceScalarField
        (
            IOobject
            (
                "phiTilde", runTime.timeName(), mesh_,
                IOobject::NO_READ, IOobject::AUTO_WRITE
            ),
            rho_ ? fvc::interpolate(*rho_)*fvc::flux(Ut) : fvc::flux(Ut)
        )
    );
    constrainFlux(*phiTildePtr_);
}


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


void Foam::splitVelocity::correctPhiTilde(const surfaceScalarField& phi)
{
    if (!active())
    {
        return;
    }
    *phiTildePtr_ = phi - fvc::interpolate(*rho_)*phiHat();
}


void Foam::splitVelocity::correctU()
{
    if (!active())
    {
        return;
    }
    U_ = *UtildePtr_ + *UhatPtr_;
    U_.correctBoundaryConditions();
}


// ************************************************************************* //
