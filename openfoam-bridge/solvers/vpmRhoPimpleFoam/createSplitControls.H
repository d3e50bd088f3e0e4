// Split velocity: the two PIMPLE switches of the coupling, read once (apart from
// createFields.H, which postProcess.H also includes, where they are not used)

// A PIMPLE word switch: one of `choices`, the first being the default; any other word
// stops the run naming the switch and what it may be
auto splitSwitch = [&pimple](const word& key, const wordList& choices) -> word
{
    const word choice(pimple.dict().lookupOrDefault<word>(key, choices[0]));
    if (!choices.found(choice))
    {
        FatalIOErrorInFunction(pimple.dict())
            << key << " " << choice << ": expected " << choices[0] << " or "
            << choices[1] << exit(FatalIOError);
    }
    return choice;
};

// Split velocity: how the pressure force enters the cell-centred Utilde (PIMPLE
// splitPressureGradient). "reconstruct" (default): reconstructed from snGrad(p)|S_f|
// together with the particles' face force, which keeps the two in discrete balance.
// "gauss": the particles' face force fitted to the cells (faceFits::cellForce),
// the pressure by fvc::grad(p) as in stock rhoPimpleFoam. Reconstruction sees zero
// normal gradient at a zeroGradient wall and misses the wall-normal pressure gradient
// of a curved wall (rho u_t^2/R at a leading edge); the BVI airfoil then diverges in
// a few steps (cases/bvi-naca0012/README.md), so that case sets "gauss".
const bool vpmGaussGradp =
    (splitSwitch("splitPressureGradient", {"reconstruct", "gauss"}) == "gauss");

// Split velocity: the u^.grad(p) of the energy source (e form only; PIMPLE
// splitPressureWork). "cell" (default): the cell-centred product. "flux":
// div(phiHat, p), which cancels the u^ part of the e equation's div(phiv,p) face by
// face (grad p ~ 1e7 Pa/m at the BVI leading edge; there it delayed, but did not
// prevent, the coupled run's divergence: cases/bvi-naca0012/README.md).
const bool vpmFluxPressureWork =
    (splitSwitch("splitPressureWork", {"cell", "flux"}) == "flux");
