volScalarField rAU(1.0/UEqn.A());
// Split velocity: U's patch types decide where HbyA is fixed (Ut's mixed patches)
volVectorField HbyA(vpm.constrainHbyA(rAU*UEqn.H(), Ut, p));
surfaceScalarField phiHbyA
(
    "phiHbyA",
    fvc::flux(HbyA)
  + MRF.zeroFilter(fvc::interpolate(rAU)*fvc::ddtCorr(Ut, phiT))
);

// Split velocity: the particle source's face force joins phiHbyA beside snGrad(p);
// on slip and symmetry patches phiTilde = -phiHat (no total flux through them)
vpm.addToPhiHbyA(phiHbyA, fvc::interpolate(rAU));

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
        fvm::laplacian(rAU, p) == fvc::div(vpm.totalFlux(phiHbyA))
    );

    pEqn.setReference(pRefCell, pRefValue);

    pEqn.solve(mesh.solver(p.select(piso.finalInnerIter())));

    if (piso.finalNonOrthogonalIter())
    {
        phiT = phiHbyA - pEqn.flux();

        // Split velocity: the total flux phiTilde + phiHat (phiT is phi itself when
        // inactive: the assignment is then a no-op)
        phi = vpm.totalFlux(phiT);
    }
}

#include "continuityErrs.H"

Ut = HbyA - rAU*fvc::grad(p);
// Split velocity: plus the particles' face force, reconstructed (splitVelocity::addForce)
vpm.addForce(Ut, rAU);
Ut.correctBoundaryConditions();
vpm.correctOptions(fvOptions);
// Split velocity: u = Utilde + Uhat
vpm.correctU();
