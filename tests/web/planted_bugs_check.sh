#!/usr/bin/env bash
# The browser check must fail on a broken paste or WGSL (issue 28): each bug that
# run_browser_check.py --plant serves in place of a shipped file must end the check non-zero, with
# a FAIL line that names what broke. Chromium runs every plant (its Tint is the one WGSL compiler
# here that rejects the non-uniform derivative, and its coarse derivatives the looser bound);
# Firefox runs the NaN too.
set -u
here="$(cd "$(dirname "$0")" && pwd)"
scratch="$(mktemp -d)" # each run's results and captures, not kept
trap 'rm -rf "$scratch"' EXIT
passed=0
failed=0

# expect_failure BUG 'BROWSER ...' ERE...: every ERE must match a FAIL line of the check's output.
expect_failure() {
  local bug=$1 browsers=$2 output status pattern missing=""
  shift 2
  local args=()
  for browser in $browsers; do args+=(--browser "$browser"); done
  output=$(python3 "$here/run_browser_check.py" --plant "$bug" --output "$scratch/$bug" "${args[@]}" 2>&1)
  status=$?
  for pattern in "$@"; do
    grep '^FAIL ' <<<"$output" | grep -Eq -- "$pattern" || missing+=" '$pattern'"
  done
  if [ "$status" -ne 0 ] && [ -z "$missing" ]; then
    passed=$((passed + 1))
    echo "PASS planted $bug ($browsers): exit $status, $(grep -c '^FAIL ' <<<"$output") FAIL lines, first: $(grep -m1 '^FAIL ' <<<"$output" | cut -c1-150)"
  else
    failed=$((failed + 1))
    echo "FAIL planted $bug ($browsers): exit $status; no FAIL line matches:${missing:- (none missing, but the exit status is 0)}"
    tail -n 8 <<<"$output" | sed 's/^/    /'
  fi
}

expect_failure paste-nan "chromium firefox" \
  '^FAIL chromium webgl2 render \(paste, highp\) against the fine model: .*not finite' \
  '^FAIL firefox webgl2 render \(paste, highp\) against the fine model: .*not finite' \
  '^FAIL chromium three\.js ShaderMaterial with the paste: .*non-finite'
# A port's most common slip, the kernel doubled (the sum-of-eigenvalues kernel under the shipped
# name): the model comparison must see it even within the coarse-derivative bound.
expect_failure paste-kernel-twice chromium \
  '^FAIL chromium webgl2 render \(paste, highp\) against the fine model: .*> bound' \
  '^FAIL chromium webgl2 render \(paste, highp\) against the coarse model .*> bound'
expect_failure paste-missing-function chromium \
  "^FAIL chromium webgl2 compile paste highp: .*'specaaFilterIsotropicFragment' : no matching overloaded function found" \
  "^FAIL chromium webgl2 compile docs/web\.md forward: .*no matching overloaded function found"
expect_failure wgsl-nonuniform-derivative chromium \
  "^FAIL chromium webgpu render \(wgsl fragment forms, f32\): .*must only be called from uniform control flow"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
