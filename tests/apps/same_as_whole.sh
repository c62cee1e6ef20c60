# sourced by the cluster tests: check_same_as_whole MERGED WHOLE checks that a merged batch
# folder is a whole run's (cases.csv byte for byte, summary.json in everything but the
# invocation); needs the caller's check function
check_same_as_whole() {
  check "cases.csv equals a whole run byte for byte" "cmp -s '$1/cases.csv' '$2/cases.csv'"
  check "summary equals a whole run but for the invocation" "python3 - '$1/summary.json' '$2/summary.json' << 'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for s in (a, b):
    s.pop('invocation')
sys.exit(0 if a == b else 1)
PY"
}
