#!/usr/bin/env bash
# The tree mirrors the flow: every src/<stage>/<name>.cpp has its header
# include/gearilc/<stage>/<name>.hpp and its test tests/<stage>/<name>_test.cpp, and every
# header of the header-only learner has a test too.
set -u
src="$1"; cd "$src" || exit 1
fail=0; passed=0
for f in $(find src -name '*.cpp' | sort); do
  rel="${f#src/}"; stem="${rel%.cpp}"
  if [ -f "include/gearilc/$stem.hpp" ]; then passed=$((passed + 1)); else echo "FAIL: no include/gearilc/$stem.hpp for $f"; fail=$((fail + 1)); fi
  if [ -f "tests/${stem}_test.cpp" ]; then passed=$((passed + 1)); else echo "FAIL: no tests/${stem}_test.cpp for $f"; fail=$((fail + 1)); fi
done
for h in $(find include/gearilc/learner -name '*.hpp' | sort); do
  stem="${h#include/gearilc/}"; stem="${stem%.hpp}"
  if [ -f "tests/${stem}_test.cpp" ]; then passed=$((passed + 1)); else echo "FAIL: no tests/${stem}_test.cpp for $h"; fail=$((fail + 1)); fi
  # the learner is a library of its own: it includes nothing else of gearilc
  if grep -q '#include "gearilc/' "$h" && grep '#include "gearilc/' "$h" | grep -vq '"gearilc/learner/'; then
    echo "FAIL: $h includes gearilc outside learner/"; fail=$((fail + 1))
  else passed=$((passed + 1)); fi
done
# the config comes before the stages that run: of experiments/ and io/ it includes only
# option structs (an *options.hpp, the problems made of them), never an experiment, the
# integrator or a writer
for f in $(find include/gearilc/config src/config -name '*.hpp' -o -name '*.cpp' | sort); do
  if grep '#include "gearilc/' "$f" | grep -E '"gearilc/(experiments|io|integrate|metrics)/' | grep -vEq '(options|problem)\.hpp"'; then
    echo "FAIL: $f includes a later stage: $(grep '#include "gearilc/' "$f" | grep -E '"gearilc/(experiments|io|integrate|metrics)/' | grep -vE '(options|problem)\.hpp"' | tr '\n' ' ')"
    fail=$((fail + 1))
  else passed=$((passed + 1)); fi
done
echo "layout: $passed passed, $fail failed"
[ "$fail" -eq 0 ]
