#!/usr/bin/env bash
# Build the OpenFOAM solvers of openfoam-bridge (every folder openfoam-bridge/solvers/*/
# that has a Make/files) against Debian's OpenFOAM v1912, linked with the Rust static
# library of vpm-bridge. Works from a fresh Debian 12 machine: installs what is missing.
#
# Usage: scripts/build-openfoam.sh [--clean] [solver ...]
#   solver    build only these (folder names under openfoam-bridge/solvers/); default: all
#   --clean   remove the solvers' objects and executables first
# Environment:
#   CARGO_TARGET_DIR   where cargo builds (default: <repo>/target); the Rust library used is
#                      $CARGO_TARGET_DIR/release/libvpm_bridge.a
#   VPM_OPENFOAM_SRC   where install-openfoam.sh put the OpenFOAM sources (/opt/vpm/openfoam-src)
#   VPM_JOBS           parallel compile jobs (default: number of cores)
#   VPM_SKIP_INSTALL=1 skip the install checks (install-openfoam.sh, install-deps.sh)
#
# Executables go to openfoam-bridge/bin/, objects and depfiles to
# openfoam-bridge/solvers/<solver>/Make/linux64GccDPInt32Opt/. Incremental: a run with nothing
# changed takes seconds; a changed .C/.H recompiles what includes it, a changed Make/files or
# Make/options recompiles the solver, a new Rust library relinks. The rules are in
# openfoam-bridge/solvers/build.mk. To use the solvers: source scripts/openfoam-env.sh.
set -euo pipefail

REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
SOLVERS_DIR="$REPO/openfoam-bridge/solvers"
BIN_DIR="$REPO/openfoam-bridge/bin"
SRC_ROOT=${VPM_OPENFOAM_SRC:-/opt/vpm/openfoam-src}
OF="$SRC_ROOT/openfoam-OpenFOAM-v1912.200626"
JOBS=${VPM_JOBS:-$(nproc 2>/dev/null || echo 2)}

die() { echo "build-openfoam: error: $*" >&2; exit 1; }
t0=$SECONDS

clean=0; only=()
for a in "$@"; do
  case "$a" in
    --clean) clean=1 ;;
    -h|--help) sed -n '2,22p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) die "unknown option '$a' (see --help)" ;;
    *) only+=("$a") ;;
  esac
done

# 1. OpenFOAM (binaries, headers, lnInclude) and the Rust toolchain.
if [ "${VPM_SKIP_INSTALL:-0}" != 1 ]; then
  bash "$REPO/scripts/install-openfoam.sh" || die "scripts/install-openfoam.sh failed"
  bash "$REPO/scripts/install-deps.sh" rust || die "scripts/install-deps.sh rust failed"
fi
[ -d "$HOME/.cargo/bin" ] && PATH="$HOME/.cargo/bin:$PATH"
command -v cargo >/dev/null || die "cargo not found (run scripts/install-deps.sh rust)"
command -v g++ >/dev/null || die "g++ not found (run scripts/install-openfoam.sh)"
[ -f "$OF/.lninclude-done" ] && [ -e "$OF/src/finiteVolume/lnInclude/fvCFD.H" ] ||
  die "OpenFOAM headers not found under $OF/src (run scripts/install-openfoam.sh)"
[ -f /usr/lib/libOpenFOAM.so ] || die "/usr/lib/libOpenFOAM.so not found (Debian package 'openfoam')"

# 2. The Rust static library.
target_dir=${CARGO_TARGET_DIR:-$REPO/target}
case "$target_dir" in /*) ;; *) target_dir="$REPO/$target_dir" ;; esac
rust_lib="$target_dir/release/libvpm_bridge.a"
echo "build-openfoam: cargo build --release -p vpm-bridge"
(cd "$REPO" && CARGO_TARGET_DIR="$target_dir" cargo build --release -p vpm-bridge --quiet) ||
  die "cargo build --release -p vpm-bridge failed"
[ -f "$rust_lib" ] || die "cargo did not produce $rust_lib"

# 3. The solvers.
solvers=()
if [ ${#only[@]} -gt 0 ]; then
  for s in "${only[@]}"; do
    [ -f "$SOLVERS_DIR/$s/Make/files" ] || die "no solver '$s' ($SOLVERS_DIR/$s/Make/files missing)"
    solvers+=("$s")
  done
else
  for d in "$SOLVERS_DIR"/*/; do
    [ -f "$d/Make/files" ] && solvers+=("$(basename "$d")")
  done
fi
[ ${#solvers[@]} -gt 0 ] || die "no solver found under $SOLVERS_DIR/*/Make/files"

mkdir -p "$BIN_DIR"
built=()
for s in "${solvers[@]}"; do
  dir="$SOLVERS_DIR/$s"
  # A .C file in the folder that Make/files does not list is most likely forgotten.
  for c in "$dir"/*.C; do
    [ -e "$c" ] || continue
    grep -qE "^[[:space:]]*$(basename "$c")[[:space:]]*$" "$dir/Make/files" ||
      echo "build-openfoam: warning: $s/$(basename "$c") is not listed in $s/Make/files (not compiled)" >&2
  done
  mk=(make -s --no-print-directory -f "$SOLVERS_DIR/build.mk" -C "$dir" -j "$JOBS"
      LIB_SRC="$OF/src" RUST_LIB="$rust_lib" BIN_DIR="$BIN_DIR")
  if [ $clean -eq 1 ]; then "${mk[@]}" clean >/dev/null; fi
  echo "build-openfoam: $s"
  "${mk[@]}" all || die "building $s failed (see the compiler output above)"
  exe=$("${mk[@]}" -s print-exe) || die "could not get the executable name of $s"
  [ -x "$exe" ] || die "$s: $exe was not produced"
  built+=("$exe")
done

echo "build-openfoam: done in $((SECONDS - t0)) s; solvers:"
for e in "${built[@]}"; do echo "  $e"; done
