volScalarField rAU(1.0/UEqn.A());
volVectorField HbyA(constrainHbyA(rAU*UEqn.H(), Ut, p));
surfaceScalarField phiHbyA
(
    "phiHbyA",
    fvc::flux(HbyA)
  + MRF.zeroFilter(fvc::interpolate(rAU)*fvc::ddtCorr(Ut, phiT))
);

// Split velocity: the particle source's face force joins phiHbyA beside snGrad(p);
// on slip and symmetry patches phiTilde = -phiHat (no total flux through them)
tmp<surfaceScalarField> phiForce;
if (vpm.active())
{
    phiForce = vpm.phiForce(rAU);
    phiHbyA += phiForce();
    vpm.constrainFlux(phiHbyA);
}

MRF.makeRelative(phiHbyA);

adjustPhi(phiHbyA, Ut, p);

// Update the pressure BCs to ensure flux consistency
constrainPressure(p, Ut, phiHbyA, rAU, MRF);

// Non-orthogonal pressure corrector loop
while (piso.correctNonOrthogonal())
{
    // Pressure corrector

    // Split velocity: continuity of the total flux, div(phiTilde + phiHat) = 0
    fvScalarMatrix pEqn
    (
        fvm::laplacian(rAU, p)
     == fvc::div(vpm.totalFlux(phiHbyA))
    );

    pEqn.setReference(pRefCell, pRefValue);

    pEqn.solve(mesh.solver(p.select(piso.finalInnerIter())));

    if (piso.finalNonOrthogonalIter())
    {
        phiT = phiHbyA - pEqn.flux();

        if (vpm.active())
        {
            phi = phiT + vpm.phiHat();
            // The pressure by its cell gradient, as stock pisoFoam; only the
            // particles' face force is reconstructed. reconstruct(-pEqn.flux()/rAUf)
            // (the buoyant-solver form) is the same on uniform Cartesian cells, but on
            // non-orthogonal ones it amplified round-off exponentially even without
            // particles (cases/naca0021-seeding/README.md, "Solver change").
            Ut = HbyA - rAU*fvc::grad(p)
              + rAU*vpm.reconstructFlux(phiForce()/fvc::interpolate(rAU));
        }
    }
}

#include "continuityErrs.H"

if (vpm.active())
{
    Ut.correctBoundaryConditions();
    vpm.correctOptions(fvOptions);
    vpm.correctU();
}
else
{
    U = HbyA - rAU*fvc::grad(p);
    U.correctBoundaryConditions();
    fvOptions.correct(U);
}
