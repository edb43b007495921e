#!/usr/bin/env bash
# Installs what a fresh Debian 12 machine lacks to build and test primservo:
# the Debian packages of the C++ build, and a Python virtual environment in
# .venv with the package primservo (its C++ extension primservo._core, built
# by scikit-build-core) and the harness installed into it, editable.
# Idempotent: when everything is present it checks, prints one line, and
# downloads nothing; the extension is rebuilt (incrementally, in
# build-python/) only when its C++ sources, CMake files or pyproject.toml changed.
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
  python3-dev          # Python.h for the extension module (Debian's python3)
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

# The package is (re)installed when what the extension is built from changed:
# a stamp holds a hash of the checkout's path, pyproject.toml, the CMake files,
# the C++ sources and the list of Python files (an editable install maps the
# files it knew of, by absolute path).
VENV=.venv
STAMP=$VENV/.primservo-installed
here=$(pwd -P)
if [ -f pyproject.toml ]; then
  # A copied or moved checkout: a venv holds its own absolute path (the
  # scripts' #! lines, bin/activate) and the editable install maps the old
  # checkout's files, so the harness would import the old code and run the
  # old executable. Such a venv is made again here; build-python/ (a CMake
  # folder) is configured afresh.
  if [ -x $VENV/bin/python ]; then
    made_for=""
    if [ -f $VENV/bin/activate ]; then
      made_for=$(sed -n "s/^VIRTUAL_ENV=[\"']\{0,1\}\([^\"']*\)[\"']\{0,1\}$/\1/p" $VENV/bin/activate | head -1)
    fi
    if [ -z "$made_for" ] && [ -f $VENV/bin/pip ]; then
      made_for=$(head -1 $VENV/bin/pip | sed -n 's|^#!\(.*\)/bin/python[0-9.]*$|\1|p')
    fi
    if [ -n "$made_for" ] && [ "$(realpath -m "$made_for")" != "$(realpath -m $VENV)" ]; then
      echo "setup: $VENV was made for $made_for, not $here/$VENV (a copied or moved checkout): making it again"
      rm -rf $VENV
    fi
  fi
  for dir in build-python/*/; do
    if [ -f "$dir/CMakeCache.txt" ]; then bash scripts/fresh_build_dir.sh . "${dir%/}"; fi
  done
  if [ ! -x $VENV/bin/python ]; then
    echo "setup: creating the Python virtual environment in $VENV"
    python3 -m venv $VENV
  fi
  fingerprint=$( {
    echo "$here"  # the checkout's path: the editable install maps files by absolute path
    sha1sum pyproject.toml
    find . -path ./build -prune -o -path ./build-python -prune -o -path ./.venv -prune -o -path ./out -prune -o \
      \( -name CMakeLists.txt -o -name '*.cpp' -o -name '*.h' \) -type f -print | LC_ALL=C sort | xargs sha1sum
    find python/primservo python/primservo_harness -name '*.py' -type f | LC_ALL=C sort
  } | sha1sum | cut -d' ' -f1)
  # The editable install must map this checkout (pip may have installed another one into this venv).
  if [ -f $STAMP ]; then
    harness_origin=$($VENV/bin/python -c 'import importlib.util as u; s = u.find_spec("primservo_harness"); print(s.origin if s else "")' 2>/dev/null || true)
    case "$(realpath -m "${harness_origin:-/nowhere}")" in
      "$here"/python/*) ;;
      *) echo "setup: $VENV imports the harness from ${harness_origin:-nowhere}, not from $here: installing it again"
         rm -f $STAMP ;;
    esac
  fi
  if [ ! -f $STAMP ] || [ "$(cat $STAMP)" != "$fingerprint" ]; then
    echo "setup: building primservo._core and installing primservo + the harness into $VENV (editable)"
    $VENV/bin/python -m pip install -q --upgrade pip
    # the old harness-only distribution, if this venv has it, would shadow the new one
    if $VENV/bin/python -m pip show -q primservo-harness >/dev/null 2>&1; then
      $VENV/bin/python -m pip uninstall -q -y primservo-harness
    fi
    # build requirements in the venv: the editable install builds without isolation,
    # so that build-python/ is reused and a rebuild compiles only what changed
    $VENV/bin/python -m pip install -q 'scikit-build-core>=0.10' 'pybind11>=2.12'
    CMAKE_BUILD_PARALLEL_LEVEL=${JOBS:-2} $VENV/bin/python -m pip install -q --no-build-isolation -e '.[test]'
    echo "$fingerprint" > $STAMP
  fi
fi
echo "setup: ready (Debian packages present, $VENV up to date for $here)"
