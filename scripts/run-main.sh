#!/usr/bin/env bash
# The main job: install what is missing, build, and run the default scenes, printing
# their accuracy against the analytic solutions. (Until the OpenFOAM coupling lands, the
# default scenes are the pure-Lagrangian ones of rust-vpm.)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh rust
[ -d "$HOME/.cargo/bin" ] && export PATH="$HOME/.cargo/bin:$PATH"
cargo build --release -p rust-vpm --bin vpm
out=${VPM_OUT:-results/main}
mkdir -p "$out"
for scene in lamb-oseen corotating-pair; do
  echo "== vpm run rust-vpm/scenes/$scene.toml"
  target/release/vpm run "rust-vpm/scenes/$scene.toml" --out-dir "$out/$scene" --no-progress
done
