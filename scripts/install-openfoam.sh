#!/usr/bin/env bash
# Install Debian's OpenFOAM v1912 and what it takes to compile applications against it
# (Debian ships no headers and no wmake): the source package's src/ and wmake/ under
# $VPM_OPENFOAM_SRC (default /opt/vpm/openfoam-src), with lnInclude folders for the
# libraries the vpm solvers use. Idempotent: a second run only checks.
set -euo pipefail

SRC_ROOT=${VPM_OPENFOAM_SRC:-/opt/vpm/openfoam-src}
VERSION=1912.200626
OF="$SRC_ROOT/openfoam-OpenFOAM-v$VERSION"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"

need=()
for p in openfoam openfoam-examples openmpi-bin g++ make bzip2 xz-utils dpkg-dev python3; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if [ ${#need[@]} -gt 0 ]; then
  echo "install-openfoam: installing ${need[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${need[@]}" >/dev/null
fi

if [ ! -f "$OF/.lninclude-done" ]; then
  # Headers come from Debian's source package: enable deb-src for the configured mirror.
  if ! cat /etc/apt/sources.list /etc/apt/sources.list.d/*.sources /etc/apt/sources.list.d/*.list 2>/dev/null |
       grep -qE "^(deb-src|Types:.*deb-src)"; then
    # The main archive's mirror: the first URIs: entry (deb822) that is not the security one.
    mirror=$(cat /etc/apt/sources.list.d/*.sources 2>/dev/null | awk '/^URIs:/ {print $2}' | grep -v security | head -1 || true)
    mirror=${mirror:-http://deb.debian.org/debian}
    printf 'Types: deb-src\nURIs: %s\nSuites: bookworm\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' \
      "$mirror" | $SUDO tee /etc/apt/sources.list.d/vpm-deb-src.sources >/dev/null
    $SUDO apt-get update -qq
  fi
  $SUDO mkdir -p "$SRC_ROOT"
  cd "$SRC_ROOT"
  [ -f "openfoam_$VERSION.orig.tar.bz2" ] || $SUDO apt-get source --download-only "openfoam=$VERSION-1" >/dev/null
  # Anchored excludes: a bare */doc would also drop headers under src/**/doc.
  $SUDO tar --no-same-owner -xjf "openfoam_$VERSION.orig.tar.bz2" \
    --exclude="openfoam-OpenFOAM-v$VERSION/tutorials" --exclude="openfoam-OpenFOAM-v$VERSION/doc"
  for lib in OpenFOAM OSspecific/POSIX finiteVolume meshTools sampling fileFormats surfMesh \
             dynamicMesh dynamicFvMesh TurbulenceModels/turbulenceModels \
             TurbulenceModels/incompressible TurbulenceModels/compressible \
             transportModels/incompressible transportModels/compressible \
             thermophysicalModels/basic thermophysicalModels/specie; do
    WM_ARCH=linux64 $SUDO "$OF/wmake/wmakeLnInclude" "$OF/src/$lib" >/dev/null
  done
  $SUDO touch "$OF/.lninclude-done"
fi
echo "install-openfoam: OpenFOAM v1912 ready; headers in $OF/src"
