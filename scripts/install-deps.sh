#!/usr/bin/env bash
# Install what this project needs and is missing on a Debian 12 machine. Idempotent: a
# second run only checks. Usage: scripts/install-deps.sh [rust] [python] [post]
#   rust    the Rust toolchain (cargo, rustc >= 1.88) and a C compiler
#   python  python3 with venv and pip (for the benchmark's peer and post-processing)
#   post    the project's Python environment <repo>/.venv (foamlib, matplotlib, pyvista,
#           meshio and gmsh's Python module, for the unstructured test meshes, from PyPI) and Debian's Mesa EGL for pyvista's off-screen rendering
#           without an X display; the cases' scripts (setupFields, analyse, mesh/makeMesh:
#           cases/RunFunctions), the report (scripts/report.py) and the tests (tests/run.sh)
#           run in it
set -euo pipefail

want_rust=0; want_python=0; want_post=0
[ $# -eq 0 ] && want_rust=1
for a in "$@"; do
  case "$a" in
    rust) want_rust=1 ;;
    python) want_python=1 ;;
    post) want_python=1; want_post=1 ;;
    *) echo "install-deps: unknown component '$a' (expected: rust, python, post)" >&2; exit 2 ;;
  esac
done

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
apt_updated=0
apt_install() {
  if [ $apt_updated -eq 0 ]; then $SUDO apt-get update -qq; apt_updated=1; fi
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "$@" >/dev/null
}
have_pkg() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }

if [ $want_rust -eq 1 ]; then
  missing=()
  for p in gcc make pkg-config; do command -v "$p" >/dev/null 2>&1 || missing+=("$p"); done
  [ ${#missing[@]} -gt 0 ] && { echo "install-deps: installing ${missing[*]}"; apt_install build-essential pkg-config; }
  # Our machines carry a rustup toolchain; Debian's own cargo (1.63 in bookworm) is too old
  # for the dependencies, and no other toolchain source is reachable from here.
  [ -d "$HOME/.cargo/bin" ] && export PATH="$HOME/.cargo/bin:$PATH"
  if ! command -v cargo >/dev/null 2>&1; then
    echo "install-deps: cargo not found; trying Debian's rustc/cargo" >&2
    apt_install cargo rustc
  fi
  ver=$(rustc --version | awk '{print $2}')
  major=${ver%%.*}; rest=${ver#*.}; minor=${rest%%.*}
  if [ "$major" -lt 1 ] || { [ "$major" -eq 1 ] && [ "$minor" -lt 88 ]; }; then
    echo "install-deps: rustc $ver is too old (need >= 1.88 (the cxx crate of the bridge); install a toolchain with rustup)" >&2
    exit 1
  fi
fi

if [ $want_python -eq 1 ]; then
  command -v python3 >/dev/null 2>&1 || apt_install python3
  python3 -c "import venv, ensurepip" 2>/dev/null || apt_install python3-venv python3-pip
fi
if [ $want_post -eq 1 ]; then
  # Off-screen rendering with no X display: VTK's wheel loads libEGL at run time and Mesa's
  # surfaceless EGL platform renders on the CPU (llvmpipe, from libgl1-mesa-dri). No Xvfb.
  gl_missing=()
  for p in libegl1 libegl-mesa0 libgl1-mesa-dri libgl1; do have_pkg "$p" || gl_missing+=("$p"); done
  if [ ${#gl_missing[@]} -gt 0 ]; then
    echo "install-deps: installing ${gl_missing[*]} (off-screen rendering)"
    apt_install "${gl_missing[@]}"
  fi
  venv="$(cd "$(dirname "$0")/.." && pwd)/.venv"
  [ -x "$venv/bin/python" ] || { echo "install-deps: creating $venv"; python3 -m venv "$venv"; }
  # foamlib reads and writes the OpenFOAM files (post/foam.py); 1.8 and later need
  # Python >= 3.12, Debian 12 has 3.11
  if ! "$venv/bin/python" -c "import foamlib, matplotlib, pyvista, meshio, gmsh" 2>/dev/null; then
    echo "install-deps: installing foamlib, matplotlib, pyvista, meshio, gmsh into $venv"
    "$venv/bin/pip" install --quiet --disable-pip-version-check \
      "foamlib>=1.7.10,<1.8" "matplotlib>=3.7,<4" "pyvista>=0.49,<0.50" "meshio>=5.3,<6" \
      "gmsh>=4.11,<5"
    gl_missing+=(check)
  fi
  if [ ${#gl_missing[@]} -gt 0 ]; then
    # something was installed: check that a picture renders off-screen
    png=$(mktemp --suffix=.png)
    if ! env -u DISPLAY VTK_DEFAULT_OPENGL_WINDOW=vtkEGLRenderWindow "$venv/bin/python" -c '
import sys, pyvista as pv
p = pv.Plotter(off_screen=True, window_size=(64, 64)); p.add_mesh(pv.Sphere())
img = p.screenshot(sys.argv[1], return_img=True); assert img.std() > 0, "blank picture"' "$png"; then
      rm -f "$png"; echo "install-deps: pyvista cannot render off-screen (EGL)" >&2; exit 1
    fi
    rm -f "$png"
    echo "install-deps: off-screen rendering works"
  fi
fi
exit 0
