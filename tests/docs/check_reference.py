#!/usr/bin/python3
"""Fails when the committed docs/reference/ pages differ from what
docs/reference/generate.py makes of the current sources and executables.

  check_reference.py --bin-dir build/ci/bin [--protoc protoc] [--root DIR]

Generates into a temporary directory, compares each page with the committed
one and prints a unified diff of every difference. Needs what generate.py
needs (Debian's python3 with python3-protobuf, protoc).
"""

import argparse
import difflib
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_ROOT = os.path.dirname(os.path.dirname(HERE))
STALE = "docs/reference is stale: run cmake --build build/ci --target docs_reference"


def main(argv=None):
    parser = argparse.ArgumentParser(description="Checks that docs/reference/ is up to date.")
    parser.add_argument("--bin-dir", required=True, help="directory of the wellclear-* executables")
    parser.add_argument("--protoc", default="protoc", help="protoc executable")
    parser.add_argument("--root", default=DEFAULT_ROOT, help="source tree (default: this one)")
    args = parser.parse_args(argv)
    committed = os.path.join(args.root, "docs", "reference")
    with tempfile.TemporaryDirectory(prefix="docs-reference-") as tmp:
        run = subprocess.run([sys.executable, os.path.join(committed, "generate.py"),
                              "--bin-dir", args.bin_dir, "--out", tmp, "--protoc", args.protoc,
                              "--source-dir", args.root], capture_output=True, text=True, check=False)
        if run.returncode != 0:
            print(run.stdout + run.stderr, file=sys.stderr)
            print("check_reference: generate.py failed", file=sys.stderr)
            return 1
        stale = []
        for name in sorted(os.listdir(tmp)):
            with open(os.path.join(tmp, name), encoding="utf-8") as f:
                fresh = f.read().splitlines(keepends=True)
            path = os.path.join(committed, name)
            old = []
            if os.path.exists(path):
                with open(path, encoding="utf-8") as f:
                    old = f.read().splitlines(keepends=True)
            if old != fresh:
                stale.append(name)
                sys.stdout.writelines(difflib.unified_diff(
                    old, fresh, f"docs/reference/{name} (committed)",
                    f"docs/reference/{name} (generated)"))
                print()
    if stale:
        print(f"check_reference: {len(stale)} stale page(s): {', '.join(stale)}")
        print(STALE)
        return 1
    print("check_reference: docs/reference is up to date")
    return 0


if __name__ == "__main__":
    sys.exit(main())
