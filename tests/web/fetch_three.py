#!/usr/bin/env python3
"""Installs three.js for the browser check as `npm ci --prefix tests/web` would, without needing npm:
the version and sha512 integrity pinned in tests/web/package-lock.json, the tarball from the npm
registry, verified before it is unpacked into tests/web/node_modules/three. Does nothing when that
version is already there. One line and exit 1 on any failure.

  tests/web/fetch_three.py
"""
import base64
import hashlib
import io
import json
import shutil
import sys
import tarfile
import urllib.request
from pathlib import Path

HERE = Path(__file__).resolve().parent
REGISTRY = "https://registry.npmjs.org"


def main():
    locked = json.loads((HERE / "package-lock.json").read_text())["packages"]["node_modules/three"]
    version, integrity = locked["version"], locked["integrity"]
    target = HERE / "node_modules" / "three"
    installed = target / "package.json"
    if installed.is_file() and json.loads(installed.read_text()).get("version") == version:
        return 0
    algorithm, _, expected = integrity.partition("-")
    if algorithm != "sha512":
        raise SystemExit(f"fetch_three: package-lock.json pins {algorithm}, not sha512")
    url = locked.get("resolved", f"{REGISTRY}/three/-/three-{version}.tgz")
    with urllib.request.urlopen(url, timeout=60) as response:
        tarball = response.read(64 << 20)
    if base64.b64encode(hashlib.sha512(tarball).digest()).decode() != expected:
        raise SystemExit(f"fetch_three: {url} does not match package-lock.json's integrity")
    staging = HERE / "node_modules" / ".three-staging"
    shutil.rmtree(staging, ignore_errors=True)
    with tarfile.open(fileobj=io.BytesIO(tarball), mode="r:gz") as archive:
        # Regular files and folders under package/ only (Debian 12's Python 3.11.2 has no
        # extraction filters): no links, no absolute or parent paths.
        members = archive.getmembers()
        for member in members:
            parts = Path(member.name).parts
            if not (member.isfile() or member.isdir()) or not parts or parts[0] != "package" or ".." in parts or Path(member.name).is_absolute():
                raise SystemExit(f"fetch_three: {url} holds {member.name!r}, not a plain file of the package")
        archive.extractall(staging, members=members)
    shutil.rmtree(target, ignore_errors=True)
    (staging / "package").rename(target)
    staging.rmdir()
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except (OSError, KeyError, ValueError, tarfile.TarError) as error:
        raise SystemExit(f"fetch_three: {error}")
