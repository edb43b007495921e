#!/usr/bin/env bash
# Installs what a fresh Debian 12 machine lacks to build and test primservo:
# the Debian packages of the C++ build, and a Python virtual environment in
# .venv with the harness installed into it. Idempotent: when everything is
# present it checks, prints one line, and downloads nothing.
set -euo pipefail
cd "$(dirname "$0")/.."

APT_PACKAGES=(
  build-essential cmake pkg-config
  libvisp-dev          # ViSP 3.5.0: features, trackers, servo, camera XML, image I/O
  libyaml-cpp-dev      # task files
  libcli11-dev         # command line
  nlohmann-json3-dev   # summary.json, linkage --json
  libgtest-dev         # C++ tests
  libgsl-dev           # gsl_set_error_handler_off: no GSL abort() on a degenerate SVD
  visp-images-data     # real sequences (ViSP-images/line, ellipse-1) of the footage tests
  python3-venv python3-pip
)

missing=()
for pkg in "${APT_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The venv is rebuilt only when pyproject.toml changed since it was made.
VENV=.venv
STAMP=$VENV/.primservo-installed
if [ -f pyproject.toml ]; then
  if [ ! -x $VENV/bin/python ]; then
    echo "setup: creating the Python virtual environment in $VENV"
    python3 -m venv $VENV
  fi
  if [ ! -f $STAMP ] || [ pyproject.toml -nt $STAMP ]; then
    echo "setup: installing the Python harness into $VENV"
    $VENV/bin/python -m pip install -q --upgrade pip
    $VENV/bin/python -m pip install -q -e '.[test]'
    touch $STAMP
  fi
fi
echo "setup: ready (Debian packages present, $VENV up to date)"
