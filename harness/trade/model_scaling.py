#!/usr/bin/env python3
"""How `specaa trade --model` grows with triangles and pixels (docs/trade.md, "Your own asset").

Usage: model_scaling.py SPECAA_BINARY [--size N ...]   (default sizes 64 128 256)
Runs, for three of Debian assimp-testmodels' glTF samples (12, 37116 and 121496 triangles after
instancing), `specaa trade --model FILE --no-images --no-timing --variant isotropic-jcgt
--reference-samples 64 --frames 4` at each size, each in its own process, and prints the asset's
read time, the maps' prefilter, the accuracy passes' time (all from the run's JSON and output)
and the wall time, with the accuracy time per million triangle-passes and per million
pixel-passes (passes: the reference's samples, 2x2 and 4x4 supersampling's 4 and 16, and the two
one-pass variants, per frame).
"""
import json
import os
import re
import subprocess
import sys
import tempfile
import time

SAMPLES = "/usr/share/assimp/models/glTF2"
ASSETS = ["BoxTextured-glTF-Binary/BoxTextured.glb", "ClearCoat-glTF/ClearCoatTest.gltf", "2CylinderEngine-glTF-Binary/2CylinderEngine.glb"]
REFERENCE, FRAMES = 64, 4
PASSES_PER_FRAME = REFERENCE + 4 + 16 + 2


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    binary, sizes = sys.argv[1], [64, 128, 256]
    if "--size" in sys.argv:
        sizes = [int(a) for a in sys.argv[sys.argv.index("--size") + 1:]]
    print(f"{'asset':<18}{'triangles':>10}{'size':>6}{'read s':>8}{'maps s':>8}{'passes s':>10}{'wall s':>8}{'ns/tri-pass':>13}{'ns/px-pass':>12}")
    with tempfile.TemporaryDirectory() as folder:
        for asset in ASSETS:
            for size in sizes:
                report = os.path.join(folder, "trade.json")
                started = time.monotonic()
                run = subprocess.run([binary, "trade", "--model", os.path.join(SAMPLES, asset), "--no-images", "--no-timing", "--no-progress",
                                      "--variant", "isotropic-jcgt", "--variant", "ss2x2", "--variant", "ss4x4",
                                      "--reference-samples", str(REFERENCE), "--frames", str(FRAMES), "--size", str(size), "--json", report],
                                     capture_output=True, text=True)
                wall = time.monotonic() - started
                if run.returncode != 0:
                    sys.exit(f"{asset} at {size}: exit {run.returncode}: {run.stderr.strip()}")
                scene = json.load(open(report))["scenes"][0]
                read = float(re.search(r"read in ([0-9.e+-]+) s", run.stdout).group(1))
                triangles = int(re.search(r": (\d+) triangles", run.stdout).group(1))
                passes = PASSES_PER_FRAME * FRAMES
                accuracy = scene["seconds"]["accuracy"]
                print(f"{os.path.basename(asset):<18}{triangles:>10}{size:>6}{read:>8.3f}{scene['seconds']['maps']:>8.3f}{accuracy:>10.2f}{wall:>8.2f}"
                      f"{accuracy * 1e9 / (passes * triangles):>13.2f}{accuracy * 1e9 / (passes * size * size):>12.2f}")


if __name__ == "__main__":
    main()
