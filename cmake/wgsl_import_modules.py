#!/usr/bin/env python3
"""Writes the naga_oil forms of the WGSL files (Bevy's shader imports) from wgsl/*.wgsl.

    wgsl_import_modules.py SOURCE_DIR OUTPUT_DIR

OUTPUT_DIR/wgsl/naga_oil/specaa.wgsl, specaa_fragment.wgsl and specaa_f16.wgsl are the files of
SOURCE_DIR/wgsl with a `#define_import_path specaa::core` (::fragment, ::f16) line in front and, for
the two that call the core forms, an `#import specaa::core::{...}` line naming every core item they
use. Nothing else changes: the WGSL is the same text, so the parity test and the conformance run
of wgsl/ hold for these too.
"""
import re
import sys
from pathlib import Path

MODULES = [
    ("specaa.wgsl", "specaa::core"),
    ("specaa_fragment.wgsl", "specaa::fragment"),
    ("specaa_f16.wgsl", "specaa::f16"),
]
DECLARATION = re.compile(r"^(?:fn|const) ((?:specaa|SPECAA_)\w+)", re.M)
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
        header += (f"// naga_oil form of wgsl/{file} (Bevy: #import {path}::{{...}}), written by "
                   "cmake/wgsl_import_modules.py; edit wgsl/, not this file.\n")
        (output / file).write_text(header + text)


if __name__ == "__main__":
    main()
