#!/bin/sh
# docs/results.md's tables from committed runs: the per-asset ones ("Your own asset") are generated
# by results_tables.py --asset from the committed reports, the bench tables of "Where the GPU
# computes" are bench's own rows, and the formulations' table is its script's output; every such
# row must be in its source as it is.
set -eu
cd "$1"
runs=docs/measurements/2026-12-24-lavapipe-models
device=docs/measurements/2026-12-24-h200-models

# Every line read on stdin is a line of file $1, else exit 1 naming it ($2 says what it is).
lines_in() {
  while IFS= read -r line; do
    grep -qxF -- "$line" "$1" || { echo "$2 lacks the line: $line"; exit 1; }
  done
}

{
  python3 harness/trade/results_tables.py --asset --device-times "$device/trade-models.json" "$runs/trade-authored.json" | sed '/^#### ClearCoatTest/,$d'
  python3 harness/trade/results_tables.py --asset --device-times "$device/trade-clearcoat-head-on.json" "$runs/trade-clearcoat-head-on.json"
  python3 harness/trade/results_tables.py --asset "$runs/trade-roughness-0.2.json"
} | grep -e '^|' -e '^The asset:' -e '^Per material' | lines_in docs/results.md "docs/results.md (generated from the reports)"

# The H200's and the H100's bench rows, each from its own committed output.
sed -n '/^\*\*NVIDIA H200, 2026-12-24\*\*/,/^\*\*NVIDIA H100 80GB HBM3/p' docs/results.md | grep -e '^| `' -e '^| [0-9]' |
  lines_in "$device/bench.txt" "$device/bench.txt (quoted by docs/results.md)"
sed -n '/^\*\*NVIDIA H100 80GB HBM3 (SXM5), 2026-12-24\*\*/,/^\*\*NVIDIA H100 80GB HBM3 (SXM5), 2026-12-25\*\*/p' docs/results.md |
  grep -e '^| `' -e '^| [0-9]' | lines_in docs/measurements/2026-12-24-h100/bench.txt "docs/measurements/2026-12-24-h100/bench.txt (quoted by docs/results.md)"
h100=docs/measurements/2026-12-25-h100
sed -n '/^\*\*NVIDIA H100 80GB HBM3 (SXM5), 2026-12-25\*\*/,/^What it says:/p' docs/results.md | grep -e '^| `' -e '^| [0-9]' |
  lines_in "$h100/bench.txt" "$h100/bench.txt (quoted by docs/results.md)"
# The two formulations' table is formulations_table.py's output from the committed runs.
python3 "$h100/formulations_table.py" | lines_in docs/results.md "docs/results.md (the formulations' table)"
