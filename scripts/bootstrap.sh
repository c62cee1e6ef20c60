#!/usr/bin/env bash
# Set up a fresh Debian 12 machine for gearsim, then configure and build the release preset.
# Idempotent: installs only what is missing (apt-get update at most once), then builds.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(cmake ninja-build g++ pkg-config libsundials-dev libeigen3-dev libyaml-cpp-dev libnlopt-cxx-dev catch2
          libcli11-dev libhdf5-dev libdeflate-dev nlohmann-json3-dev parallel dpkg-dev xz-utils help2man)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
if ((${#missing[@]})); then
  echo "bootstrap: installing ${missing[*]}"
  $sudo apt-get update
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
fi

# plotting (scripts/plot.py) and the trace.h5 and summary tests: numpy, matplotlib, h5py, xarray,
# h5netcdf, jsonschema; the Python package (import gearsim): pybind11 and scikit-build-core;
# the sensitivity test's reference: SALib (test-only); the FMU's FMI 2.0 headers and its test
# reference: fmpy; for the machine's python3, from PyPI
if command -v python3 > /dev/null; then
  if ! python3 -c "import numpy, matplotlib, h5py, xarray, h5netcdf, jsonschema, pybind11, scikit_build_core, SALib, fmpy" 2> /dev/null; then
    echo "bootstrap: installing numpy matplotlib h5py xarray h5netcdf jsonschema pybind11 scikit-build-core SALib fmpy with pip"
    # a Debian-managed python3 refuses pip (PEP 668): take Debian's packages there instead
    python3 -m pip install --quiet numpy matplotlib h5py xarray h5netcdf jsonschema pybind11 scikit-build-core SALib fmpy ||
      DEBIAN_FRONTEND=noninteractive ${sudo:-} apt-get install -y --no-install-recommends \
        python3-numpy python3-matplotlib python3-h5py python3-xarray python3-h5netcdf python3-jsonschema ||
      echo "bootstrap: warning: could not install numpy, matplotlib, h5py, xarray, h5netcdf; plotting will not work"
  fi
else
  echo "bootstrap: warning: no python3; plotting will not work (the simulator does)"
fi

# an optimised CVODE from Debian's sundials source package (Debian's binary is unoptimised)
scripts/build_sundials.sh
# a position-independent yaml-cpp from Debian's source package, so the FMU loads without it
scripts/build_yaml_cpp.sh

cmake --preset release
cmake --build --preset release

# the Python package (import gearsim): pip reuses the release build folder (pyproject.toml), so
# the library and the module compiled above are installed, not compiled again;
# a python3 that refuses pip (PEP 668) or lacks pybind11 keeps the CLI and skips it
if command -v python3 > /dev/null && python3 -c "import pybind11, scikit_build_core" 2> /dev/null; then
  echo "bootstrap: installing the gearsim Python package (python3 -m pip install . from build/release:" \
       "the module the build above made, nothing compiled again)"
  pip_start=$(date +%s)
  if python3 -m pip install --quiet --no-build-isolation .; then
    echo "bootstrap: the Python package installed in $(($(date +%s) - pip_start)) s"
  else
    echo "bootstrap: warning: the Python package did not install; the CLI is built (see docs/python.md)"
  fi
fi
