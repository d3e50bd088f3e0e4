#include "createRDeltaT.H"

Info<< "Reading thermophysical properties\n" << endl;

autoPtr<fluidThermo> pThermo
(
    fluidThermo::New(mesh)
);
fluidThermo& thermo = pThermo();
thermo.validate(args.executable(), "h", "e");

volScalarField& p = thermo.p();

volScalarField rho
(
    IOobject
    (
        "rho",
        runTime.timeName(),
        mesh,
        IOobject::READ_IF_PRESENT,
        IOobject::AUTO_WRITE
    ),
    thermo.rho()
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

#include "compressibleCreatePhi.H"

pressureControl pressureControl(p, rho, pimple.dict(), false);

mesh.setFluxRequired(p.name());

Info<< "Creating turbulence model\n" << endl;
autoPtr<compressible::turbulenceModel> turbulence
(
    compressible::turbulenceModel::New
    (
        rho,
        U,
        phi,
        thermo
    )
);

#include "createDpdt.H"

#include "createK.H"

#include "createMRF.H"

const dimensionedScalar rhoMax("rhoMax", dimDensity, GREAT, pimple.dict());
const dimensionedScalar rhoMin("rhoMin", dimDensity, Zero, pimple.dict());

#include "createFvOptions.H"

// Split velocity: u = Utilde + Uhat, Uhat from the vortex particles of
// constant/vpmProperties.toml. Without that file (or without particles) it is
// inactive: the stock solver.
splitVelocity vpm
(
    U, p, phi, gMax((thermo.mu()/rho)().primitiveField()), &rho
);
if (vpm.active())
{
    if (LTS || mesh.dynamic())
    {
        FatalErrorInFunction
            << "the split-velocity method needs a static mesh and real time"
            << " stepping (no LTS)" << exit(FatalError);
    }
    // phi is the total mass flux (as written, on a restart: phiTilde was taken from it
    // with the density of the last pressure corrector); K the kinetic energy of Utilde
    // (split energy form)
    if (!vpm.restarted())
    {
        phi = vpm.phiTilde() + fvc::interpolate(rho)*vpm.phiHat();
    }
    K = 0.5*magSqr(vpm.Utilde());
    vpm.restartEnergy(thermo.he(), K, thermo.dpdt() ? &dpdt : nullptr);
}
