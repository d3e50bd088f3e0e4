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
        vpm.addEnergySource
        (
            EEqn, p, -fvc::div(turbulence->devRhoReff()), vpmFluxPressureWork
        );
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
