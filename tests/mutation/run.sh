#!/usr/bin/env bash
# Mutation testing of the suite (outside the default ctest): see run.py beside this file.
exec python3 "$(dirname "$0")/run.py" "$@"
