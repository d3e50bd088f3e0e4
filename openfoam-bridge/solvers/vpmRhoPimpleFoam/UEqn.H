// Solve the Momentum equation

// Split velocity: Ut is Utilde (convected by the total mass flux phi) or U itself

MRF.correctBoundaryVelocity(Ut);

tmp<fvVectorMatrix> tUEqn
(
    fvm::ddt(rho, Ut) + fvm::div(phi, Ut)
  + MRF.DDt(rho, Ut)
  + turbulence->divDevRhoReff(Ut)
 ==
    vpm.momentumOptions(fvOptions, rho)
);
fvVectorMatrix& UEqn = tUEqn.ref();

UEqn.relax();

vpm.constrainOptions(fvOptions, UEqn);

// Split velocity: the particle source rho a + mu_eff Lap(Uhat) as a face force
// beside snGrad(p), as buoyancy
tmp<surfaceScalarField> vpmForce;
if (vpm.active())
{
    vpmForce = vpm.momentumFaceForce(fvc::interpolate(rho), turbulence->muEff());
}
// ... and, with splitPressureGradient gauss, on the cell-centred Utilde by the least
// squares fit of splitVelocity::cellForce: fvc::reconstruct of the face force (the
// default's) grew 1e4-fold on the BVI airfoil's leading-edge cells, whose face normals
// are nearly parallel, and heated them until the run stopped
tmp<volVectorField> vpmCellForce;
if (vpm.active() && vpmGaussGradp)
{
    vpmCellForce = vpm.cellForce(vpmForce());
}

if (pimple.momentumPredictor())
{
    if (vpm.active())
    {
        solve
        (
            UEqn
         == (
                vpmGaussGradp
              ? vpmCellForce() - fvc::grad(p)
              : vpm.reconstructFlux(vpmForce() - fvc::snGrad(p)*mesh.magSf())
            )
        );
    }
    else
    {
        solve(UEqn == -fvc::grad(p));
    }

    vpm.correctOptions(fvOptions);
    K = 0.5*magSqr(Ut);
}
