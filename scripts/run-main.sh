#!/usr/bin/env bash
# The main job: install what is missing (Debian's OpenFOAM v1912, its headers, the Rust
# toolchain check), build the coupled solvers, and run the default scene: the convected
# Lamb-Oseen vortex (cases/convected-vortex), stock pisoFoam on meshes h = 0.1, 0.05, 0.025
# and vpmPisoFoam on h = 0.1 and 0.05, ending with the error-against-run-time table
# (cases/convected-vortex/results.md). Extra arguments go to the case's Allrun, e.g.
# --finest (adds stock h = 0.0125, ~14 min) or --end-time 1.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build-openfoam.sh
bash scripts/install-deps.sh post
cases/convected-vortex/Allrun "$@"
