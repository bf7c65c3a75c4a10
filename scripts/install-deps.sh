#!/bin/sh
# Installs the Debian packages squeal needs, calling apt-get only for what is missing.
# Idempotent: a second run with everything present does nothing and prints nothing.
set -eu

PKGS="build-essential pkg-config time libyaml-dev liblapack-dev liblapacke-dev libopenblas-dev \
libsuitesparse-dev libarpack2-dev libsundials-dev libfftw3-dev libode-dev \
libcriterion-dev gnuplot-nox gmsh calculix-ccx clang libclang-rt-14-dev python3 \
libopenmpi-dev openmpi-bin libjs-three chromium"

missing=""
for p in $PKGS; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing="$missing $p"
    fi
done
[ -z "$missing" ] && exit 0

if [ "$(id -u)" -eq 0 ]; then
    SUDO=""
elif command -v sudo >/dev/null 2>&1; then
    SUDO="sudo"
else
    echo "install-deps: missing packages:$missing; run as root or install sudo" >&2
    exit 1
fi

echo "install-deps: installing$missing" >&2
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
# shellcheck disable=SC2086
$SUDO apt-get install -y -qq --no-install-recommends $missing >&2
