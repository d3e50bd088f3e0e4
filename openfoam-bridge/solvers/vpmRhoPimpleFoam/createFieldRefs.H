const volScalarField& psi = thermo.psi();
