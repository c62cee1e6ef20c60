#!/usr/bin/env bash
# Fetch, unpack and build a Debian source package, for the build scripts that compile a library
# from Debian's own source (scripts/build_sundials.sh, scripts/build_yaml_cpp.sh). Sourced:
#
#   . scripts/debian_source.sh
#   debian_source SOURCE_PACKAGE BINARY_PACKAGE WORK_DIR TAG    # unpacks into WORK_DIR/src/SOURCE_PACKAGE
#
# The version is the one apt installs for BINARY_PACKAGE (so headers, behaviour and Debian's
# patches match the system library), fetched through a private apt state under WORK_DIR: one
# deb-src entry for the suite the machine runs, signed by Debian's key, no change to the
# machine's apt sources. TAG prefixes the messages. Nothing fetched is kept in the repository.

debian_source() {
  local src="$1" bin="$2" work="$3" tag="$4"
  local suite keyring version dsc
  for tool in apt-get dpkg-source; do
    command -v "$tool" > /dev/null || { echo "$tag: needs $tool" >&2; return 1; }
  done
  suite="$(. /etc/os-release && echo "${VERSION_CODENAME:-bookworm}")"
  keyring=/usr/share/keyrings/debian-archive-keyring.gpg
  rm -rf "$work"
  mkdir -p "$work/apt/lists/partial" "$work/apt/cache/archives/partial" "$work/apt/parts" "$work/src"
  cat > "$work/apt/parts/debian-src.sources" << SOURCES
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: $suite
Components: main
Signed-By: $keyring
SOURCES
  : > "$work/apt/none.list"
  local apt_opts=(-o "Dir::Etc::SourceList=$work/apt/none.list" -o "Dir::Etc::SourceParts=$work/apt/parts"
                  -o "Dir::State::Lists=$work/apt/lists" -o "Dir::Cache=$work/apt/cache"
                  -o "Debug::NoLocking=1" -o "APT::Sandbox::User=root")
  [ "$(id -u)" -eq 0 ] || apt_opts+=(-o "APT::Sandbox::User=$(id -un)")
  version="$(dpkg-query -W -f='${Version}' "$bin" 2> /dev/null || true)"
  echo "$tag: fetching the $src source ${version:+$version }for $suite"
  apt-get "${apt_opts[@]}" -q update > "$work/apt-update.log" 2>&1 ||
    { cat "$work/apt-update.log" >&2; echo "$tag: apt-get update of the source index failed" >&2; return 1; }
  # a binary rebuild (+bN) has no source of its own version: then the suite's current one
  (cd "$work/src" && { apt-get "${apt_opts[@]}" -q source --download-only "$src${version:+=${version%+b*}}" ||
                       apt-get "${apt_opts[@]}" -q source --download-only "$src"; }) \
    > "$work/apt-source.log" 2>&1 ||
    { cat "$work/apt-source.log" >&2; echo "$tag: apt-get source $src failed" >&2; return 1; }
  dsc="$(ls "$work"/src/"${src}"_*.dsc)"
  # apt checked every file's hash against the signed Sources index; dpkg-source's own look for
  # the uploader's key (not on the machine) only warns, so its words go to the log
  dpkg-source -q -x "$dsc" "$work/src/$src" > "$work/unpack.log" 2>&1 ||
    { cat "$work/unpack.log" >&2; echo "$tag: unpacking $dsc failed" >&2; return 1; }
  DEBIAN_SOURCE_DSC="$(basename "$dsc")"
  DEBIAN_SOURCE_VERSION="$version"
}

# whether PREFIX holds the build of RECIPE already (its stamp); says so
#   up_to_date TAG PREFIX RECIPE
up_to_date() {
  local tag="$1" prefix="$2" recipe="$3"
  if [ -f "$prefix/.gearsim-build-stamp" ] && [ "$(cat "$prefix/.gearsim-build-stamp")" = "$recipe" ]; then
    echo "$tag: $prefix is up to date"
    return 0
  fi
  for tool in cmake ninja; do
    command -v "$tool" > /dev/null || { echo "$tag: needs $tool" >&2; exit 1; }
  done
  return 1
}

# configure, build and install WORK/src/SOURCE_PACKAGE into PREFIX with the CMake arguments
# given, then stamp it with RECIPE and note its source (DEBIAN_SOURCE_*, from debian_source)
#   cmake_install TAG SOURCE_PACKAGE WORK PREFIX RECIPE CMAKE_ARG...
cmake_install() {
  local tag="$1" src="$2" work="$3" prefix="$4" recipe="$5"
  shift 5
  cmake -S "$work/src/$src" -B "$work/build" -G Ninja -DCMAKE_INSTALL_PREFIX="$prefix" -DCMAKE_INSTALL_LIBDIR=lib "$@" \
    > "$work/configure.log" 2>&1 ||
    { tail -30 "$work/configure.log" >&2; echo "$tag: configure failed" >&2; exit 1; }
  cmake --build "$work/build" --parallel "$(nproc)" > "$work/build.log" 2>&1 ||
    { tail -30 "$work/build.log" >&2; echo "$tag: build failed" >&2; exit 1; }
  rm -rf "$prefix"
  cmake --install "$work/build" > "$work/install.log" 2>&1 ||
    { tail -30 "$work/install.log" >&2; echo "$tag: install failed" >&2; exit 1; }
  echo "$recipe" > "$prefix/.gearsim-build-stamp"
  echo "$src ${DEBIAN_SOURCE_VERSION:-(version apt chose)} from Debian's source package $DEBIAN_SOURCE_DSC" > "$prefix/SOURCE"
  echo "$tag: done"
}
