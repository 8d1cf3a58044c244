#!/usr/bin/env python3
"""Runs the shell blocks of the documentation that are marked to be run.

A fenced ```sh or ```bash block of README.md or docs/**/*.md runs when the
line just above its opening fence is

  <!-- doc-test -->                 run it (timeout 120 s)
  <!-- doc-test timeout=300 -->     run it with its own timeout, in seconds
  <!-- doc-test: long -->           a long one: listed, and run only with
                                    --long or DOCS_TEST_LONG=1
  <!-- doc-test: long timeout=900 -->

Each block runs as `bash -euo pipefail BLOCK` in a fresh temporary directory,
which is also HOME, holding symlinks so that the commands run as written in a
clone: deploy, idl, docs, tests, services, libs -> the source tree's, and
build/release and build/ci -> the build directory under test. CYCLONEDDS_URI
is the loopback configuration; PATH is unchanged. Whatever a block leaves
running in its process group is ended when it finishes.

  run_doc_commands.py --build-dir build/ci [--long] [--self-test] [FILE...]

Prints each block's FILE:LINE and its result, with the tail of its output
when it fails; exits 1 if any failed (or a marker is malformed).
--self-test first runs tests/docs/fixtures/commands/blocks.md and checks that
exactly its passing blocks pass, its failing ones fail and the long one is
skipped.
"""

import argparse
import collections
import io
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(DEFAULT_ROOT, "docs", "reference"))
from markdown_slugs import markdown_files  # noqa: E402  (the pages the link check reads too)
DEFAULT_TIMEOUT = 120
LINKED = ("deploy", "idl", "docs", "tests", "services", "libs")
MARKER = re.compile(r"^\s*<!--\s*doc-test\b(.*?)-->\s*$")
FENCE = re.compile(r"^ {0,3}(`{3,}|~{3,})\s*([\w+-]*)")
TAIL_LINES = 40

Block = collections.namedtuple("Block", "file line code long timeout error")
Result = collections.namedtuple("Result", "block status detail output seconds")


def parse_marker(options):
    """(long, timeout, error) of a marker's text after 'doc-test'."""
    options = options.strip()
    if options.startswith(":"):
        options = options[1:]
    long_block, timeout = False, DEFAULT_TIMEOUT
    for token in options.split():
        if token == "long":
            long_block = True
        elif re.fullmatch(r"timeout=\d+", token):
            timeout = int(token.split("=", 1)[1])
        else:
            return long_block, timeout, f"unknown doc-test option '{token}'"
    return long_block, timeout, None


def blocks_of(path, root):
    """The marked blocks of one Markdown file, in order."""
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    rel = os.path.relpath(path, root)
    found, i = [], 0
    while i < len(lines):
        m = MARKER.match(lines[i])
        if not m:
            i += 1
            continue
        long_block, timeout, error = parse_marker(m.group(1))
        fence = FENCE.match(lines[i + 1]) if i + 1 < len(lines) else None
        if not fence or fence.group(2) not in ("sh", "bash"):
            found.append(Block(rel, i + 1, "", long_block, timeout,
                               "the doc-test marker is not followed by a ```sh or ```bash block"))
            i += 1
            continue
        opening = fence.group(1)
        body, j = [], i + 2
        while j < len(lines):
            close = re.match(r"^ {0,3}(`{3,}|~{3,})\s*$", lines[j])
            if close and close.group(1)[0] == opening[0] and len(close.group(1)) >= len(opening):
                break
            body.append(lines[j])
            j += 1
        if j >= len(lines):
            error = error or "the block has no closing fence"
        found.append(Block(rel, i + 2, "\n".join(body) + "\n", long_block, timeout, error))
        i = j + 1
    return found


def end_group(process):
    """Ends what is left of the block's process group (its own children)."""
    for sig in (signal.SIGTERM, signal.SIGKILL):
        try:
            os.killpg(process.pid, sig)
        except ProcessLookupError:
            return
        time.sleep(0.5 if sig == signal.SIGTERM else 0)


def run_block(block, root, build_dir):
    with tempfile.TemporaryDirectory(prefix="doc-test-") as tmp:
        work = os.path.join(tmp, "work")
        os.makedirs(os.path.join(work, "build"))
        for name in LINKED:
            os.symlink(os.path.join(root, name), os.path.join(work, name))
        for name in ("release", "ci"):
            os.symlink(build_dir, os.path.join(work, "build", name))
        script = os.path.join(tmp, "block.sh")
        with open(script, "w", encoding="utf-8") as f:
            f.write(block.code)
        env = dict(os.environ)
        env["HOME"] = work
        env["CYCLONEDDS_URI"] = "file://" + os.path.join(root, "deploy/cyclonedds/loopback.xml")
        log_path = os.path.join(tmp, "output.log")
        start = time.monotonic()
        with open(log_path, "wb") as log:
            process = subprocess.Popen(["bash", "-euo", "pipefail", script], cwd=work, env=env,
                                       stdin=subprocess.DEVNULL, stdout=log,
                                       stderr=subprocess.STDOUT, start_new_session=True)
            try:
                code = process.wait(timeout=block.timeout)
                status = "pass" if code == 0 else "fail"
                detail = "" if code == 0 else f"exit {code}"
            except subprocess.TimeoutExpired:
                status, detail = "fail", f"timed out after {block.timeout} s"
            end_group(process)
            process.wait()
        seconds = time.monotonic() - start
        with open(log_path, encoding="utf-8", errors="replace") as f:
            output = f.read()
    return Result(block, status, detail, output, seconds)


def run(files, root, build_dir, run_long, out=sys.stdout):
    results = []
    blocks = [b for path in files for b in blocks_of(path, root)]
    for block in blocks:
        where = f"{block.file}:{block.line}"
        if block.error:
            print(f"{where}: FAIL: {block.error}", file=out)
            results.append(Result(block, "fail", block.error, "", 0.0))
            continue
        if block.long and not run_long:
            print(f"{where}: skipped (long; run with --long or DOCS_TEST_LONG=1)", file=out)
            results.append(Result(block, "skip", "long", "", 0.0))
            continue
        out.flush()
        result = run_block(block, root, build_dir)
        results.append(result)
        if result.status == "pass":
            print(f"{where}: ok ({result.seconds:.1f} s)", file=out)
        else:
            print(f"{where}: FAIL: {result.detail} ({result.seconds:.1f} s); last lines of its output:",
                  file=out)
            tail = result.output.rstrip("\n").split("\n")[-TAIL_LINES:]
            if tail == [""]:
                tail = ["(no output)"]
            for line in tail:
                print(f"    {line}", file=out)
    return results


def summary(results):
    counts = collections.Counter(r.status for r in results)
    if not results:
        return "0 blocks (no <!-- doc-test --> marker yet)"
    return (f"{len(results)} blocks: {counts['pass']} passed, {counts['fail']} failed, "
            f"{counts['skip']} skipped")


def self_test(root, build_dir):
    """Runs the fixture, whose blocks each start with '# expect: pass', 'fail'
    or 'skip', in the layout of the tree `root`; True when every block got
    what it expects and the fixture has each of the three."""
    fixture = os.path.join(HERE, "fixtures", "commands", "blocks.md")
    expected = []
    for block in blocks_of(fixture, root):
        m = re.match(r"# expect: (pass|fail|skip)", block.code)
        expected.append((block.line, m.group(1) if m else "?"))

    quiet = io.StringIO()
    results = run([fixture], root, build_dir, run_long=False, out=quiet)
    got = [(r.block.line, r.status) for r in results]
    statuses = {s for _, s in expected}
    if got != expected or not {"pass", "fail", "skip"} <= statuses:
        print("run_doc_commands self-test FAILED", file=sys.stderr)
        print(f"  expected {expected}\n  got      {got}", file=sys.stderr)
        print(quiet.getvalue(), file=sys.stderr)
        return False
    print(f"run_doc_commands self-test: {summary(results)}, as the fixture expects")
    return True


def main(argv=None):
    parser = argparse.ArgumentParser(
        description="Runs the <!-- doc-test --> shell blocks of README.md and docs/**/*.md.")
    parser.add_argument("--build-dir", required=True,
                        help="build directory under test; build/release and build/ci link to it")
    parser.add_argument("--root", default=DEFAULT_ROOT, help="source tree (default: this one)")
    parser.add_argument("--long", action="store_true",
                        help="also run the blocks marked long (or set DOCS_TEST_LONG=1)")
    parser.add_argument("--self-test", action="store_true",
                        help="first check the runner on tests/docs/fixtures/commands/blocks.md")
    parser.add_argument("files", nargs="*", help="Markdown files (default: README.md, docs/**/*.md)")
    args = parser.parse_args(argv)
    build_dir = os.path.abspath(args.build_dir)
    if not os.path.isdir(build_dir):
        print(f"run_doc_commands: no build directory {build_dir}", file=sys.stderr)
        return 2
    if shutil.which("bash") is None:
        print("run_doc_commands: no bash", file=sys.stderr)
        return 2
    root = os.path.abspath(args.root)
    if args.self_test and not self_test(root, build_dir):
        return 1
    run_long = args.long or os.environ.get("DOCS_TEST_LONG") == "1"
    files = [os.path.abspath(f) for f in args.files] or markdown_files(root)
    results = run(files, root, build_dir, run_long)
    print(f"run_doc_commands: {summary(results)}")
    return 1 if any(r.status == "fail" for r in results) else 0


if __name__ == "__main__":
    sys.exit(main())
