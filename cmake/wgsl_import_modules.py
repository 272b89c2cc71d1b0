#!/usr/bin/env python3
"""Writes the naga_oil forms of the WGSL files (Bevy's shader imports) from wgsl/*.wgsl.

    wgsl_import_modules.py SOURCE_DIR OUTPUT_DIR

OUTPUT_DIR/wgsl/naga_oil/specaa.wgsl and specaa_fragment.wgsl are the files of SOURCE_DIR/wgsl with
a `#define_import_path specaa::core` (::fragment) line in front and, for the fragment forms, an `#import specaa::core::{...}` line naming every core function they
use and a copy of the core's `const` lines (naga_oil exports no constant: naga folds a constant
into the expressions that use it, and the composed module has none left to import). Nothing else
changes: the WGSL is the same text, so the parity test and the conformance run of wgsl/ hold for
these too. No f16 module: naga_oil 0.23 parses an imported module without the importer's
`enable f16;`, and a module's own directive lands after declarations once composed; paste
specaa_f16.wgsl into the shader instead.
"""
import re
import sys
from pathlib import Path

MODULES = [
    ("specaa.wgsl", "specaa::core"),
    ("specaa_fragment.wgsl", "specaa::fragment"),
]
DECLARATION = re.compile(r"^fn (specaa\w+)", re.M)
CONSTANT = re.compile(r"^const SPECAA_\w+: f32 = .*$", re.M)
IDENTIFIER = re.compile(r"\b(?:specaa|SPECAA_)\w+\b")


def code_only(text):
    return "\n".join(line.split("//", 1)[0] for line in text.splitlines())


def main():
    source, output = Path(sys.argv[1]) / "wgsl", Path(sys.argv[2]) / "wgsl" / "naga_oil"
    output.mkdir(parents=True, exist_ok=True)
    core = (source / "specaa.wgsl").read_text()
    core_names = set(DECLARATION.findall(core))
    for file, path in MODULES:
        text = (source / file).read_text()
        header = f"#define_import_path {path}\n"
        if file != "specaa.wgsl":
            own = set(DECLARATION.findall(text))
            used = sorted(set(IDENTIFIER.findall(code_only(text))) & core_names - own)
            header += "#import specaa::core::{" + ", ".join(used) + "}\n"
            header += "// The constants of specaa.wgsl, copied (naga_oil exports none):\n"
            header += "\n".join(CONSTANT.findall(core)) + "\n"
        header += (f"// naga_oil form of wgsl/{file} (Bevy: #import {path}::{{...}}), written by "
                   "cmake/wgsl_import_modules.py; edit wgsl/, not this file.\n")

        (output / file).write_text(header + text)


if __name__ == "__main__":
    main()
