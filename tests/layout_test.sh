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
# the config stage is the key vocabulary and the reader, before every stage: it includes
# nothing of gearilc but itself and the model's Invalid (the config file's Config, which
# composes every stage's options, is io's)
for f in $(find include/gearilc/config src/config -name '*.hpp' -o -name '*.cpp' | sort); do
  later=$(grep '#include "gearilc/' "$f" | grep -vE '"gearilc/(config/[a-z_]+|model/invalid)\.hpp"' | tr '\n' ' ')
  if [ -n "$later" ]; then
    echo "FAIL: $f includes a later stage: $later"
    fail=$((fail + 1))
  else passed=$((passed + 1)); fi
done
# an experiment takes its problem and options: nothing of experiments/ includes the config file's Config
for f in $(find include/gearilc/experiments src/experiments -name '*.hpp' -o -name '*.cpp' | sort); do
  if grep -qE '#include "gearilc/io/' "$f"; then
    echo "FAIL: $f includes io/ (an experiment takes its problem, not the config file)"
    fail=$((fail + 1))
  else passed=$((passed + 1)); fi
done
echo "layout: $passed passed, $fail failed"
[ "$fail" -eq 0 ]
