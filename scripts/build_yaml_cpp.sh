#!/usr/bin/env bash
# Build a position-independent static yaml-cpp from Debian's own yaml-cpp source package into
# build/yaml-cpp, so the FMU's library carries its YAML reader inside.
#
# why: an FMU is copied to other machines (a Modelica tool's, a rig's), and an FMU whose
# library needs libyaml-cpp.so.0.7 fails to load where that package is not installed. Debian
# ships libyaml-cpp.a, but not position-independent, so it cannot go into a shared library.
#
# what: the source of the yaml-cpp version apt installs (the same headers and Debian patches
# as the system library; scripts/debian_source.sh), built as one static -fPIC library,
# without its tests, tools and contrib (CMake 4 needs the policy floor its 3.4 minimum lacks). gearsim links it everywhere when it is there
# (GEARSIM_YAML_CPP in CMakeLists.txt), the system library otherwise. Nothing of it is kept
# in the repository: it is fetched at set-up time.
#
#   scripts/build_yaml_cpp.sh [PREFIX]      (default build/yaml-cpp; idempotent)
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"
prefix="${1:-$root/build/yaml-cpp}"
work="$root/build/yaml-cpp-work"
# the recipe's own version: bump it when the flags below change, so a rebuild happens
recipe="1 Release static pic"

. scripts/debian_source.sh
up_to_date build_yaml_cpp "$prefix" "$recipe" && exit 0
debian_source yaml-cpp libyaml-cpp-dev "$work" build_yaml_cpp

echo "build_yaml_cpp: building a static position-independent yaml-cpp into $prefix"
cmake_install build_yaml_cpp yaml-cpp "$work" "$prefix" "$recipe" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_POLICY_VERSION_MINIMUM=3.5 \
  -DYAML_BUILD_SHARED_LIBS=OFF -DCMAKE_POSITION_INDEPENDENT_CODE=ON \
  -DYAML_CPP_BUILD_TESTS=OFF -DYAML_CPP_BUILD_TOOLS=OFF -DYAML_CPP_BUILD_CONTRIB=OFF
