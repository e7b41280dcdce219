#!/bin/sh
# Install legacy FEniCS (DOLFIN 2019.2, Debian's python3-dolfin) for bench/fenics/compare.sh.
# Not needed by the build or by CI: only for the side-by-side benchmark against magfold's FE.
set -e
if /usr/bin/python3 -c "import dolfin" 2>/dev/null; then
  echo "python3-dolfin already installed: $(/usr/bin/python3 -c 'import dolfin; print(dolfin.__version__)')"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
$SUDO apt-get update
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends python3-dolfin
/usr/bin/python3 -c "import dolfin; print('dolfin', dolfin.__version__)"
