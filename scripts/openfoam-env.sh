# Environment for running Debian's OpenFOAM v1912 and the openfoam-bridge solvers.
# Source it (cases' Allrun scripts do):  . scripts/openfoam-env.sh
#   WM_PROJECT_DIR  every OpenFOAM binary needs it (else "Could not find mandatory etc entry")
#   PATH            openfoam-bridge/bin first (vpmPisoFoam, ...; build: scripts/build-openfoam.sh)
#   OMPI_ALLOW_RUN_AS_ROOT[_CONFIRM]  when root, so that mpirun runs without --allow-run-as-root
_vpm_repo=$(cd "$(dirname "${BASH_SOURCE[0]:-$0}")/.." && pwd)
export WM_PROJECT_DIR=/usr/share/openfoam
case ":$PATH:" in
  *":$_vpm_repo/openfoam-bridge/bin:"*) ;;
  *) export PATH="$_vpm_repo/openfoam-bridge/bin:$PATH" ;;
esac
if [ "$(id -u)" -eq 0 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
unset _vpm_repo
