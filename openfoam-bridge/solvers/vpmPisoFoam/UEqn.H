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
    if (vpm.active())
    {
        // The particle source as a face force (reconstructed), the pressure by its
        // cell gradient as in stock pisoFoam (see pEqn.H)
        solve
        (
            UEqn
         == vpm.reconstructFlux(vpm.faceForce()) - fvc::grad(p)
        );
    }
    else
    {
        solve(UEqn == -fvc::grad(p));
    }

    vpm.correctOptions(fvOptions);
}
