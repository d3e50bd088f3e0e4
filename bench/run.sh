#!/usr/bin/env bash
# Benchmark rust-vpm against the Flatiron FMM2D (PyPI fmm2dpy) on the same inputs.
#
#   bench/run.sh [--no-peer] [vpm bench options...]     e.g.  bench/run.sh --quick
#
# 1. Makes (once) a virtual environment with numpy<2 and fmm2dpy at $VPM_BENCH_VENV
#    (default: <repo>/.venv-bench, gitignored); reused when it already imports both.
# 2. Builds the release binary (cargo build --release -p rust-vpm; honours CARGO_TARGET_DIR).
# 3. Runs `vpm bench --peer-python <venv>/bin/python <your options>` from the repository
#    root, so results land in <repo>/bench-results/ unless you pass --out.
# --no-peer skips steps 1 and the peer (rust-vpm only). See bench/README.md.
set -euo pipefail

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$REPO"
VENV="${VPM_BENCH_VENV:-$REPO/.venv-bench}"
PYTHON="${PYTHON:-python3}"

peer=1
args=()
for a in "$@"; do
    if [[ "$a" == "--no-peer" ]]; then peer=0; else args+=("$a"); fi
done

peer_args=()
if [[ $peer == 1 ]]; then
    if ! "$VENV/bin/python" -c "import numpy, fmm2dpy" >/dev/null 2>&1; then
        echo "bench/run.sh: setting up $VENV (numpy<2, fmm2dpy)" >&2
        "$PYTHON" -m venv "$VENV"
        "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check "numpy<2" fmm2dpy || {
            echo "bench/run.sh: pip install failed; rerun with --no-peer to benchmark rust-vpm alone" >&2
            exit 1
        }
        "$VENV/bin/python" -c "import numpy, fmm2dpy" || {
            echo "bench/run.sh: fmm2dpy does not import in $VENV" >&2
            exit 1
        }
    fi
    peer_args=(--peer-python "$VENV/bin/python" --peer-script "$REPO/bench/fmm2d_peer.py")
fi

cargo build --release -p rust-vpm >&2
TARGET_DIR="${CARGO_TARGET_DIR:-$REPO/target}"

# The machine's own ceiling for the direct path: the same sum as a plain C loop.
if command -v gcc >/dev/null 2>&1; then
    mkdir -p "$TARGET_DIR"
    gcc -O3 -march=native -ffast-math -o "$TARGET_DIR/direct_reference" bench/direct_reference.c -lm &&
        "$TARGET_DIR/direct_reference" >&2
fi
exec "$TARGET_DIR/release/vpm" bench "${peer_args[@]}" "${args[@]}"
