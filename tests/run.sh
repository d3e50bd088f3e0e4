#!/usr/bin/env bash
# OpenFOAM integration tests: build the solvers (scripts/build-openfoam.sh, incremental) and
# the library's command-line tool (target/release/vpm: the pictures' and the seeding scene's
# particle vorticity), then run every tests/test_*.py with Python's unittest in the
# project's <repo>/.venv (foamlib, numpy, meshio: post/; made by scripts/install-deps.sh
# post if missing). Exits non-zero if any test fails.
#
# Usage: tests/run.sh [--no-build] [pattern ...]
#   pattern      run only test files whose name contains it (e.g. identity)
#   --no-build   do not build (use the solvers and target/release/vpm already built)
# Environment: VPM_KEEP_TMP=1 keeps every test folder (failed tests always keep theirs and
# print the path); VPM_TEST_TMP=DIR puts them under DIR; CARGO_TARGET_DIR as for cargo.
set -uo pipefail
REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$REPO"

build=1; patterns=()
for a in "$@"; do
  case "$a" in
    --no-build) build=0 ;;
    -h|--help) sed -n '2,13p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) patterns+=("$a") ;;
  esac
done

if [ $build -eq 1 ]; then
  bash scripts/build-openfoam.sh || { echo "tests/run.sh: the solver build failed" >&2; exit 1; }
  [ -d "$HOME/.cargo/bin" ] && export PATH="$HOME/.cargo/bin:$PATH"
  cargo build --release --quiet -p rust-vpm --bin vpm \
    || { echo "tests/run.sh: cargo build -p rust-vpm (vpm) failed" >&2; exit 1; }
fi
PY="$REPO/.venv/bin/python"
if ! [ -x "$PY" ] || ! "$PY" -c "import foamlib, numpy, meshio" 2>/dev/null; then
  bash scripts/install-deps.sh post || { echo "tests/run.sh: scripts/install-deps.sh post failed" >&2; exit 1; }
fi

files=()
for f in tests/test_*.py tests/stability/test_*.py; do
  [ -e "$f" ] || continue
  if [ ${#patterns[@]} -gt 0 ]; then
    keep=0; for p in "${patterns[@]}"; do case "$f" in *"$p"*) keep=1 ;; esac; done
    [ $keep -eq 1 ] || continue
  fi
  files+=("$f")
done
[ ${#files[@]} -gt 0 ] || { echo "tests/run.sh: no test file matched" >&2; exit 1; }

failed=()
declare -A took
for f in "${files[@]}"; do
  echo "=== $f"
  t0=$SECONDS
  # One process per file: a crash or hang in one file does not hide the others' results.
  if (cd "$(dirname "$f")" && PYTHONDONTWRITEBYTECODE=1 "$PY" -m unittest -v "$(basename "${f%.py}")" 2>&1); then :; else failed+=("$f"); fi
  took[$f]=$((SECONDS - t0))
done

echo
echo "=== OpenFOAM tests summary"
for f in "${files[@]}"; do
  status=ok
  for x in "${failed[@]+"${failed[@]}"}"; do [ "$x" = "$f" ] && status=FAILED; done
  printf '  %-6s %-50s %4d s\n' "$status" "$f" "${took[$f]}"
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "tests/run.sh: ${#failed[@]} of ${#files[@]} test files failed" >&2
  exit 1
fi
echo "tests/run.sh: all ${#files[@]} test files passed"
