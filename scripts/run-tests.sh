#!/usr/bin/env bash
# Every test: install what is missing, then build and run the whole suite: the Rust tests
# (cargo test), then the OpenFOAM integration tests (tests/run.sh, which also installs
# OpenFOAM and builds the solvers). Both always run; the exit status is non-zero if either
# failed.
set -uo pipefail
cd "$(dirname "$0")/.."
# rust: the toolchain; post: the .venv (foamlib, matplotlib, pyvista, meshio) the cases'
# scripts, the report and the OpenFOAM tests run in
bash scripts/install-deps.sh rust post || exit 1
[ -d "$HOME/.cargo/bin" ] && export PATH="$HOME/.cargo/bin:$PATH"
rc=0
cargo test --workspace --no-fail-fast || { echo "run-tests: cargo test failed" >&2; rc=1; }
bash tests/run.sh || { echo "run-tests: OpenFOAM tests (tests/run.sh) failed" >&2; rc=1; }
exit $rc
