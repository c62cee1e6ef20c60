#!/usr/bin/env bash
# The bash completion knows every subcommand and every flag their --help lists, and
# completes as a user types.
set -u
gearsim="$1"; src="$2"
script="$src/scripts/gearsim-completion.bash"
fail=0; passed=0
check() {  # name, condition
  if eval "$2"; then passed=$((passed + 1)); else echo "FAIL: $1"; fail=$((fail + 1)); fi
}
# shellcheck source=/dev/null
source "$script"
# what the completion offers for a command line typed so far (the last word is completed)
complete_line() {
  read -r -a COMP_WORDS <<< "$1"
  [[ "$1" == *" " ]] && COMP_WORDS+=("")
  COMP_CWORD=$((${#COMP_WORDS[@]} - 1))
  COMPREPLY=()
  _gearsim
  echo "${COMPREPLY[*]}"
}
subs="$("$gearsim" --help | awk '/^Subcommands:/ {on = 1; next} on && !NF {exit} on {print $1}')"
check "the help lists subcommands" "[ -n \"$subs\" ]"
for sub in $subs; do
  check "subcommand $sub completes" "[[ \" \$(complete_line 'gearsim ${sub:0:3}') \" == *' $sub '* ]]"
  # the option lines of the help: "  -j,--jobs INT ..." or "  --out TEXT ..."
  for flag in $("$gearsim" "$sub" --help | grep -oE -- '^ +(-[a-zA-Z],)?--[a-z][a-z-]*' | sed 's/.*--/--/' | sort -u); do
    check "$sub $flag completes" "[[ \" \$(complete_line 'gearsim $sub --') \" == *' $flag '* ]]"
  done
done
check "--format values" "[ \"\$(complete_line 'gearsim run configs/nominal.yaml --format ')\" = 'h5 csv' ]"
echo "completion: $passed passed, $fail failed"
[ "$fail" -eq 0 ]
