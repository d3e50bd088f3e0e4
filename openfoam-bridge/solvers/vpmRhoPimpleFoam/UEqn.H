// Solve the Momentum equation

// Split velocity: Ut is Utilde (convected by the total mass flux phi) or U itself

MRF.correctBoundaryVelocity(Ut);

tmp<fvVectorMatrix> tUEqn
(
    fvm::ddt(rho, Ut) + fvm::div(phi, Ut)
  + MRF.DDt(rho, Ut)
  + turbulence->divDevRhoReff(Ut)
 ==
    fvOptions(rho, Ut)
);
fvVectorMatrix& UEqn = tUEqn.ref();

UEqn.relax();

fvOptions.constrain(UEqn);

// Split velocity: the particle source rho a + mu_eff Lap(Uhat) as a face force
// beside snGrad(p), as buoyancy
tmp<surfaceScalarField> vpmForce;
if (vpm.active())
{
    vpmForce = vpm.momentumFaceForce(fvc::interpolate(rho), turbulence->muEff());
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
              ? fvc::reconstruct(vpmForce()) - fvc::grad(p)
              : fvc::reconstruct(vpmForce() - fvc::snGrad(p)*mesh.magSf())
            )
        );
    }
    else
    {
        solve(UEqn == -fvc::grad(p));
    }

    fvOptions.correct(Ut);
    K = 0.5*magSqr(Ut);
}
