#!/usr/bin/env python3
"""The table of docs/results.md's "Two cheaper-looking formulations": each experiment's compute-pass
added time against the baseline run beside it on the same machine, from the committed bench JSONs."""
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROWS = ["isotropic-jcgt", "max-eigenvalue", "kaplanyan2016-deferred", "kaplanyan2016-forward", "axis-aligned", "axis-aligned-stable",
        "anisotropic", "anisotropic-stable", "anisotropic-stable-split", "lean-anisotropic"]


def variants(name):
    with open(os.path.join(HERE, name)) as f:
        return {v["id"]: v for v in json.load(f)["scenes"][0]["variants"]}


def added_us(table, variant, size):
    return (table[variant]["timing"][size]["computeNs"] - table["none"]["timing"][size]["computeNs"]) / 1e3


def main():
    shared, shared_base = variants("quad-swaps-shared.json"), variants("quad-swaps-baseline.json")
    combined, combined_base = variants("quad-deltas-combined.json"), variants("quad-deltas-baseline.json")
    size = int(sys.argv[1]) if len(sys.argv) > 1 else 0
    print("| variant | quad-exchange lane operations (SPIR-V), shipped / shared / combined | shipped +µs | shared swaps +µs | shared / shipped "
          "| shipped +µs | combined +µs | combined / shipped |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for v in ROWS:
        swaps = [int(t[v]["spirvCompute"]["classes"]["shuffles"] - t["none"]["spirvCompute"]["classes"]["shuffles"])
                 for t in (shared_base, shared, combined)]
        a, b = added_us(shared_base, v, size), added_us(shared, v, size)
        c, d = added_us(combined_base, v, size), added_us(combined, v, size)
        print(f"| `{v}` | {swaps[0]} / {swaps[1]} / {swaps[2]} | {a:.1f} | {b:.1f} | {b / a:.2f}× | {c:.1f} | {d:.1f} | {d / c:.2f}× |")


main()
