{
    volScalarField& he = thermo.he();

    fvScalarMatrix EEqn
    (
        fvm::ddt(rho, he) + fvm::div(phi, he)
      + fvc::ddt(rho, K) + fvc::div(phi, K)
      + (
            he.name() == "e"
          ? fvc::div
            (
                fvc::absolute(phi/fvc::interpolate(rho), U),
                p,
                "div(phiv,p)"
            )
          : -dpdt
        )
      - fvm::laplacian(turbulence->alphaEff(), he)
     ==
        fvOptions(rho, he)
    );

    // Split velocity: the energy source of the split form, with the kinetic energy
    // K of Utilde (docs/coupling.md)
    if (vpm.energySourceOn())
    {
        EEqn -= vpm.energySource(p, -fvc::div(turbulence->devRhoReff()));
        if (vpmFluxPressureWork)
        {
            // u^.grad(p) of the source in the flux form div(phiHat, p) (phiHat is
            // divergence-free face by face), with the scheme of div(phiv,p): it then
            // cancels the u^ part of div(phiv,p) exactly, and the pressure work left
            // is that of Utilde (PIMPLE splitPressureWork)
            const volScalarField::Internal work
            (
                (vpm.Uhat().internalField() & fvc::grad(p)().internalField())
              - fvc::div(vpm.phiHat(), p, "div(phiv,p)")().internalField()
            );
            EEqn += work;
        }
    }

    EEqn.relax();

    fvOptions.constrain(EEqn);

    EEqn.solve();

    fvOptions.correct(he);

    // Split velocity: a cell whose energy would give a negative temperature stops the
    // run here, named (the thermo would only say "negative temperature")
    if (vpm.active())
    {
        vpm.checkEnergy
        (
            he,
            thermo.he(p, 0*thermo.T() + dimensionedScalar("T1", dimTemperature, 1.0))()
        );
    }

    thermo.correct();
}
