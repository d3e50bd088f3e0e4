// Solve the Momentum equation

// Split velocity: Ut is Utilde (convected by the total flux phi) or U itself

MRF.correctBoundaryVelocity(Ut);

fvVectorMatrix UEqn
(
    fvm::ddt(Ut) + fvm::div(phi, Ut)
  + MRF.DDt(Ut)
  + turbulence->divDevReff(Ut)
 ==
    vpm.momentumOptions(fvOptions)
);

UEqn.relax();

vpm.constrainOptions(fvOptions, UEqn);

if (piso.momentumPredictor())
{
    // Split velocity: -grad(p), with the particles' face force when coupled
    solve(UEqn == vpm.momentumForce(p));

    vpm.correctOptions(fvOptions);
}
