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

// Split velocity: how the pressure force enters the cell-centred Utilde (PIMPLE
// splitPressureGradient). "reconstruct" (default): reconstructed from snGrad(p)|S_f|
// together with the particles' face force, which keeps the two in discrete balance.
// "gauss": the particles' face force fitted to the cells (splitVelocity::cellForce),
// the pressure by fvc::grad(p) as in stock rhoPimpleFoam. Reconstruction sees zero
// normal gradient at a zeroGradient wall and misses the wall-normal pressure gradient
// of a curved wall (rho u_t^2/R at a leading edge); the BVI airfoil then diverges in
// a few steps (cases/bvi-naca0012/README.md), so that case sets "gauss".
const word splitPressureGradient
(
    pimple.dict().lookupOrDefault<word>("splitPressureGradient", "reconstruct")
);
if (splitPressureGradient != "reconstruct" && splitPressureGradient != "gauss")
{
    FatalIOErrorInFunction(pimple.dict())
        << "splitPressureGradient " << splitPressureGradient
        << ": expected reconstruct or gauss" << exit(FatalIOError);
}
const bool vpmGaussGradp = (splitPressureGradient == "gauss");

// Split velocity: the u^.grad(p) of the energy source (e form only; PIMPLE
// splitPressureWork). "cell" (default): the cell-centred product. "flux":
// div(phiHat, p), which cancels the u^ part of the e equation's div(phiv,p) face by
// face (grad p ~ 1e7 Pa/m at the BVI leading edge; there it delayed, but did not
// prevent, the coupled run's divergence: cases/bvi-naca0012/README.md).
const word splitPressureWork
(
    pimple.dict().lookupOrDefault<word>("splitPressureWork", "cell")
);
if (splitPressureWork != "cell" && splitPressureWork != "flux")
{
    FatalIOErrorInFunction(pimple.dict())
        << "splitPressureWork " << splitPressureWork
        << ": expected cell or flux" << exit(FatalIOError);
}
const bool vpmFluxPressureWork = (splitPressureWork == "flux");
