#!/usr/bin/env python3
"""Generates wgsl/specaa_f16.wgsl from wgsl/specaa.wgsl: every function of the f32 file for f16 types,
named with the suffix F16, with the same arguments, contracts and formulas. WGSL has no
preprocessor and no overloads, so the f16 forms are written out; this makes them from the f32 ones
instead of keeping a second copy by hand (tests/CMakeLists.txt: Wgsl.F16FileMatchesTheBuild).

In the code (never in comments): f32 -> f16, vecNf -> vecNh, mat2x2f -> mat2x2h, each specaa
function name -> its F16 name, and each f32 constant of specaa.wgsl -> f16(NAME) (the constants
stay f32 there, shared by both files). Explicit overrides, below: the file's opening comment, and
specaaDifferenceOfProducts, whose f16 form runs the f32 one (error-free products in f32, as GLSL
and HLSL do).

  cmake/wgsl_f16.py SOURCE_ROOT OUTPUT_DIR      writes OUTPUT_DIR/specaa_f16.wgsl
"""
import re
import sys
from pathlib import Path

BANNER = "// " + "-" * 93

HEADER = """// specaa: the f16 forms of specaa.wgsl (GLSL's SPECAA_ENABLE_FLOAT16 overloads, HLSL's half set).
// Generated from specaa.wgsl by cmake/wgsl_f16.py: edit specaa.wgsl, or the f16-only text there.
// SPDX-License-Identifier: MIT
//
// Every function of specaa.wgsl for f16 / vec2h / vec3h / vec4h / mat2x2h, named with the suffix
// F16 (specaaFilterIsotropicF16, specaaFilterIsotropicDefaultF16), with the same arguments,
// contracts and formulas; the contract limits are those the contracts state for fp16. The
// error-free products (specaaDifferenceOfProductsF16) run in f32, as in GLSL and HLSL.
//
// USE
//   Needs the device feature "shader-f16" (WebGPU's GPUFeatureName; wgpu's Features::SHADER_F16)
//   and the directive `enable f16;` at the very top of your module: directives must come before
//   every declaration, so this file does not carry it. Paste specaa.wgsl (the constants and
//   specaaDifferenceOfProducts), then this file. Where the adapter lacks shader-f16, use the f32
//   forms: WGSL has no relaxed precision.

"""

# The f32 function replaced whole (its comment and body), and the f16 text that takes its place.
OVERRIDDEN = "specaaDifferenceOfProducts"
OVERRIDE = """// specaaDifferenceOfProducts for f16 operands: the error-free products run in f32 (specaa.wgsl),
// then round once to f16.
fn specaaDifferenceOfProductsF16(x1Value: f16, y1Value: f16, x2Value: f16, y2Value: f16) -> f16 {
    return f16(specaaDifferenceOfProducts(f32(x1Value), f32(y1Value), f32(x2Value), f32(y2Value)));
}
"""


def convert(source):
    body = source[source.index(BANNER):]
    names = set(re.findall(r"\bfn (specaa\w+)", body))
    constants = set(re.findall(r"^const (\w+): f32\b", source, re.M))
    # The overridden function: from the comment block above its fn line to its closing brace.
    lines = body.split("\n")
    start = next(i for i, line in enumerate(lines) if line.startswith(f"fn {OVERRIDDEN}("))
    first = start
    while first > 0 and lines[first - 1].startswith("//"):
        first -= 1
    end = next(i for i in range(start, len(lines)) if lines[i] == "}")

    def code_line(line):
        code, marker, comment = line.partition("//")
        code = re.sub(r"\b(specaa\w+)\b", lambda m: m.group(1) + "F16" if m.group(1) in names else m.group(1), code)
        code = re.sub(r"\bf32\b", "f16", code)
        code = re.sub(r"\bvec([234])f\b", r"vec\1h", code)
        code = re.sub(r"\bmat2x2f\b", "mat2x2h", code)
        code = re.sub(r"\b(" + "|".join(sorted(constants)) + r")\b", r"f16(\1)", code)
        return code + marker + comment

    converted = [code_line(line) for line in lines[:first]] + OVERRIDE.rstrip("\n").split("\n") + [code_line(line) for line in lines[end + 1:]]
    return HEADER + "\n".join(converted)


def main():
    root, output = Path(sys.argv[1]), Path(sys.argv[2])
    source = (root / "wgsl" / "specaa.wgsl").read_text()
    output.mkdir(parents=True, exist_ok=True)
    (output / "specaa_f16.wgsl").write_text(convert(source))


main()
