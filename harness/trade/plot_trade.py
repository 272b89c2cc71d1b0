#!/usr/bin/env python3
"""Error against cost, one panel per scene, from the JSON report of `specaa trade`.

Usage: plot_trade.py TRADE_JSON OUTPUT_DIR  -> OUTPUT_DIR/trade-plot.png
Cost is the median GPU time per frame relative to unfiltered shading at the largest timed size
(log scale); without timings, the filter's SPIR-V arithmetic instructions. Error is the RMSE
against the reference after the fixed tone map x/(1+x).
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402

MARKERS = {"none": "s", "supersampling": "D", "shipped": "o", "comparison": "x", "peer": "^"}
COLOURS = {"none": "black", "supersampling": "tab:purple", "shipped": "tab:blue", "comparison": "tab:gray", "peer": "tab:orange"}


def cost_of(variant):
    if variant["timing"]:
        return variant["timing"][-1]["ratio"], True
    return variant["spirv"]["filterArithmetic"], False


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: plot_trade.py TRADE_JSON OUTPUT_DIR")
    with open(sys.argv[1]) as f:
        report = json.load(f)
    scenes = report["scenes"]
    columns = min(3, len(scenes))
    rows = math.ceil(len(scenes) / columns)
    figure, axes = plt.subplots(rows, columns, figsize=(5.2 * columns, 4.2 * rows), squeeze=False)
    for index, scene in enumerate(scenes):
        axis = axes[index // columns][index % columns]
        timed = False
        for family in MARKERS:
            points = [v for v in scene["variants"] if v["family"] == family and math.isfinite(v["rmseToneMapped"])]
            if not points:
                continue
            costs = [cost_of(v)[0] for v in points]
            timed = cost_of(points[0])[1]
            axis.scatter(costs, [v["rmseToneMapped"] for v in points], marker=MARKERS[family], color=COLOURS[family], label=family)
            for v, c in zip(points, costs):
                axis.annotate(v["id"], (c, v["rmseToneMapped"]), fontsize=6, xytext=(3, 2), textcoords="offset points")
        noise = scene["reference"]["noiseToneMapped"]
        axis.axhline(noise, color="tab:red", linestyle=":", linewidth=1, label="reference noise")
        if timed:
            axis.set_xscale("log")
            size = scene["variants"][0]["timing"][-1]
            axis.set_xlabel("time / unfiltered, %dx%d" % (size["width"], size["height"]))
        else:
            axis.set_xlabel("filter SPIR-V arithmetic instructions (spirv-opt -O)")
        axis.set_ylabel("RMSE, tone-mapped")
        axis.set_title("%s (choose: %s)" % (scene["name"], scene["advice"]["variant"]), fontsize=9)
        axis.grid(True, alpha=0.3)
        if index == 0:
            axis.legend(fontsize=7)
    for index in range(len(scenes), rows * columns):
        axes[index // columns][index % columns].axis("off")
    figure.suptitle("specaa trade on %s: error against cost" % report["device"], fontsize=10)
    figure.tight_layout()
    out = os.path.join(sys.argv[2], "trade-plot.png")
    figure.savefig(out, dpi=90)
    print(out)


if __name__ == "__main__":
    main()
