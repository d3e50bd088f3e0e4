CorrectPhi
(
    U,
    phi,
    p,
    rho,
    psi,
    dimensionedScalar("rAUf", dimTime, 1),
    divrhoU(),
    pimple
);
