#!/usr/bin/env bash
# cmake --install into a temporary prefix, then use it as a user would: the tool on PATH,
# the man page and completion, and a project that finds the library with find_package
# (and one that compiles with pkg-config) and runs a trial and the learner.
set -u
build="$1"; src="$2"
# the sanitizers of a sanitized build (the debug preset), for what links its static library
sanitizers="${3:-}"
prefix="$(mktemp -d)"; trap 'rm -rf "$prefix"' EXIT
fail=0; passed=0
check() {  # name, condition
  if eval "$2"; then passed=$((passed + 1)); else echo "FAIL: $1"; fail=$((fail + 1)); return 1; fi
}
cmake --install "$build" --prefix "$prefix/usr" > "$prefix/install.log" 2>&1
check "install exit 0" "[ $? -eq 0 ]" || cat "$prefix/install.log"
check "gearsim in bin" "[ -x '$prefix/usr/bin/gearsim' ]"
check "installed gearsim runs" "PATH='$prefix/usr/bin:$PATH' gearsim --version | grep -q '^gearsim '"
check "headers" "[ -f '$prefix/usr/include/gearilc/learner/supervisor.hpp' ] && [ -f '$prefix/usr/include/gearilc/version.hpp' ]"
check "package config" "ls '$prefix'/usr/lib*/cmake/gearilc/gearilcConfig.cmake > /dev/null 2>&1 || ls '$prefix'/usr/lib/*/cmake/gearilc/gearilcConfig.cmake > /dev/null 2>&1"
check "completion" "[ -f '$prefix/usr/share/bash-completion/completions/gearsim' ]"
check "docs and licence" "[ -f '$prefix/usr/share/doc/gearsim/LICENSE' ] && [ -f '$prefix/usr/share/doc/gearsim/model.md' ]"
check "configs" "[ -f '$prefix/usr/share/gearsim/configs/nominal.yaml' ]"
if command -v help2man > /dev/null; then
  check "man page" "[ -f '$prefix/usr/share/man/man1/gearsim.1' ] && grep -q 'perturb' '$prefix/usr/share/man/man1/gearsim.1'"
  # a section per subcommand, with its own flags (the top-level help alone had none of them)
  for sub in RUN ABLATE PERTURB COMPARE SWEEP CALIBRATE MERGE KEYS CONFIG; do
    check "man page: section $sub" "grep -q 'COMMAND $sub' '$prefix/usr/share/man/man1/gearsim.1'"
  done
  check "man page: a subcommand's flag" "grep -q 'unconverged' '$prefix/usr/share/man/man1/gearsim.1'"
fi
# a consumer project with find_package
cmake -S "$src/tests/install/consumer" -B "$prefix/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix/usr" -DCMAKE_CXX_FLAGS="$sanitizers" -DCMAKE_EXE_LINKER_FLAGS="$sanitizers" \
  > "$prefix/consumer.log" 2>&1 &&
  cmake --build "$prefix/consumer" >> "$prefix/consumer.log" 2>&1
check "consumer builds with find_package" "[ $? -eq 0 ]" || tail -30 "$prefix/consumer.log"
check "consumer runs a trial and the learner" "'$prefix/consumer/consumer'"
# the same program through pkg-config
pc="$(ls -d "$prefix"/usr/lib*/pkgconfig "$prefix"/usr/lib/*/pkgconfig 2> /dev/null | head -1)"
if command -v pkg-config > /dev/null && [ -n "$pc" ]; then
  flags="$(PKG_CONFIG_PATH="$pc" pkg-config --cflags --libs gearilc)"
  # shellcheck disable=SC2086
  g++ -std=c++20 -O1 $sanitizers "$src/tests/install/consumer/main.cpp" -o "$prefix/pc_consumer" $flags \
    > "$prefix/pc.log" 2>&1
  check "consumer builds with pkg-config" "[ $? -eq 0 ]" || tail -20 "$prefix/pc.log"
  check "pkg-config consumer runs" "'$prefix/pc_consumer'"
fi
echo "install: $passed passed, $fail failed"
[ "$fail" -eq 0 ]
