#!/bin/sh
# docs/porting.md's table of deviation classes is `specaa diagnose --classes`, row for row, and each
# class's fixture is a file of tests/diagnose/fixtures/ that the tests diagnose.
set -eu
specaa="$1"
cd "$2"
"$specaa" diagnose --classes | grep '^| `' | while IFS= read -r line; do
  grep -qxF -- "$line" docs/porting.md || { echo "docs/porting.md lacks the class row: $line"; exit 1; }
  fixture=$(printf '%s\n' "$line" | awk -F'|' '{print $(NF-1)}' | sed 's/^ *`//; s/` *$//')
  case "$fixture" in
    "(none"*) ;;
    *) [ -f "tests/diagnose/fixtures/$fixture" ] || { echo "no fixture $fixture"; exit 1; }
       grep -q "\"$fixture\"" tests/diagnose/diagnose_test.cpp || { echo "fixture $fixture is not diagnosed by the tests"; exit 1; } ;;
  esac
done
