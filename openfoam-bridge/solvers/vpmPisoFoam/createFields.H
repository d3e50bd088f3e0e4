Info<< "Reading field p\n" << endl;
volScalarField p
(
    IOobject
    (
        "p",
        runTime.timeName(),
        mesh,
        IOobject::MUST_READ,
        IOobject::AUTO_WRITE
    ),
    mesh
);

Info<< "Reading field U\n" << endl;
volVectorField U
(
    IOobject
    (
        "U",
        runTime.timeName(),
        mesh,
        IOobject::MUST_READ,
        IOobject::AUTO_WRITE
    ),
    mesh
);

#include "createPhi.H"


label pRefCell = 0;
scalar pRefValue = 0.0;
setRefCell(p, piso.dict(), pRefCell, pRefValue);
mesh.setFluxRequired(p.name());


singlePhaseTransportModel laminarTransport(U, phi);

autoPtr<incompressible::turbulenceModel> turbulence
(
    incompressible::turbulenceModel::New(U, phi, laminarTransport)
);

#include "createMRF.H"
#include "createFvOptions.H"

// Split velocity: u = Utilde + Uhat, Uhat from the vortex particles of
// constant/vpmProperties.toml. Without that file (or without particles) it is
// inactive: the stock solver.
splitVelocity vpm(U, p, phi, gMax(laminarTransport.nu()().primitiveField()));
if (vpm.active())
{
    // phi is the total flux: continuity holds for it, and it convects Utilde
    phi = vpm.phiTilde() + vpm.phiHat();
}
