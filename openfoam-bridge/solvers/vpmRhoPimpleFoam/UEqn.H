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

// Split velocity: the particle source rho a + mu_eff Lap(Uhat) of this corrector as a
// face force beside snGrad(p), as buoyancy (and its cell fit with
// splitPressureGradient gauss)
vpm.updateMomentumForce(turbulence->muEff(), vpmGaussGradp);

if (pimple.momentumPredictor())
{
    // Split velocity: -grad(p), with the particles' force when coupled
    solve(UEqn == vpm.momentumForce(p));

    vpm.correctOptions(fvOptions);
    K = 0.5*magSqr(Ut);
}
