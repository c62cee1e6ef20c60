#!/usr/bin/env bash
# Build an optimised CVODE from Debian's own sundials source package into build/sundials.
#
# why: Debian 12's libsundials-dev 6.4.1 is compiled without optimisation (its rules pass
# -DCMAKE_C_FLAGS=-fcommon, which replaces the usual -O2), and CVODE's internals are half of
# a gearsim trial. The same source at -O3 gives the same numbers 2-3x faster.
#
# what: the source of the sundials version that apt would install (so headers, behaviour and
# the Debian patches match the system library), fetched with `apt-get source` through a
# private apt state under build/ (no change to the machine's apt sources:
# scripts/debian_source.sh), built as static position-independent libraries, CVODE only, with -ffp-contract=off so no platform fuses
# multiply-adds that the unoptimised system library does not (the results stay identical).
# Nothing of it is kept in the repository: it is fetched at set-up time.
#
#   scripts/build_sundials.sh [PREFIX]      (default build/sundials; idempotent)
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"
prefix="${1:-$root/build/sundials}"
work="$root/build/sundials-work"
# the recipe's own version: bump it when the flags below change, so a rebuild happens
recipe="2 Release -O3 -ffp-contract=off cvode static pic"

. scripts/debian_source.sh
up_to_date build_sundials "$prefix" "$recipe" && exit 0
debian_source sundials libsundials-dev "$work" build_sundials

echo "build_sundials: building CVODE (-O3) into $prefix"
cmake_install build_sundials sundials "$work" "$prefix" "$recipe" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_FLAGS="-ffp-contract=off" \
  -DBUILD_CVODE=ON -DBUILD_ARKODE=OFF -DBUILD_CVODES=OFF -DBUILD_IDA=OFF -DBUILD_IDAS=OFF \
  -DBUILD_KINSOL=OFF -DBUILD_SHARED_LIBS=OFF -DBUILD_STATIC_LIBS=ON \
  -DCMAKE_POSITION_INDEPENDENT_CODE=ON -DBUILD_FORTRAN_MODULE_INTERFACE=OFF \
  -DEXAMPLES_ENABLE_C=OFF -DEXAMPLES_ENABLE_CXX=OFF -DEXAMPLES_INSTALL=OFF \
  -DENABLE_MPI=OFF -DENABLE_OPENMP=OFF -DENABLE_PTHREAD=OFF -DENABLE_LAPACK=OFF
