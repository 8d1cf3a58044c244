#!/usr/bin/env python3
"""Checks the relative links of the project's Markdown: README.md,
BENCHMARKS.md and docs/**/*.md.

Every `[text](path)`, `[text](path#anchor)`, `[text](#anchor)`, image and
reference definition (`[id]: path`), and every relative href/src of an HTML
tag, must name a file or directory of the repository, and every anchor must be
a heading of the target Markdown file (GitHub's slugs: lower case, punctuation
but '-' and '_' dropped, each space a '-', repeats -1, -2, ...) or an explicit
<a id="..."> / <a name="...">. http(s), mailto and other URLs with a scheme
are not checked, nor anything inside fenced code blocks or code spans.

  check_links.py [--root DIR] [--self-test] [FILE...]

Prints FILE:LINE: LINK: WHY for each broken link and exits 1 if there is any.
--self-test first checks the fixtures of tests/docs/fixtures/links (every link
whose text starts with BAD must be reported, and nothing else).
"""

import argparse
import io
import os
import re
import sys
import urllib.parse

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(DEFAULT_ROOT, "docs", "reference"))
from markdown_slugs import Slugger, markdown_files  # noqa: E402  (the generator's, shared)

FENCE = re.compile(r"^ {0,3}(`{3,}|~{3,})")
ATX = re.compile(r"^ {0,3}(#{1,6})(?:[ \t]+(.*?))?(?:[ \t]+#+)?[ \t]*$")
SETEXT = re.compile(r"^ {0,3}(=+|-+)[ \t]*$")
INLINE_LINK = re.compile(r"\]\(\s*(<[^>]*>|[^)\s]*)(?:\s+(?:\"[^\"]*\"|'[^']*'|\([^)]*\)))?\s*\)")
REF_DEF = re.compile(r"^ {0,3}\[([^\]]+)\]:\s*(<[^>]*>|\S+)")
HTML_ATTR = re.compile(r"<(?:a|img|source)\b[^>]*?\b(?:href|src)\s*=\s*[\"']([^\"']*)[\"']", re.I)
EXPLICIT_ANCHOR = re.compile(r"<a\b[^>]*?\b(?:id|name)\s*=\s*[\"']([^\"']+)[\"']", re.I)
CODE_SPAN = re.compile(r"(`+)(.+?)\1")
SCHEME = re.compile(r"^[a-zA-Z][a-zA-Z0-9+.-]*:")
LINE_ANCHOR = re.compile(r"^L\d+(?:C\d+)?(?:-L\d+(?:C\d+)?)?$")


def heading_text(markdown):
    """The rendered text of a heading's Markdown (approximately GitHub's)."""
    text = re.sub(r"!\[([^\]]*)\]\([^)]*\)", r"\1", markdown)  # images: alt text
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)  # links: their text
    text = re.sub(r"\[([^\]]*)\]\[[^\]]*\]", r"\1", text)  # reference links
    text = re.sub(r"<[^>]+>", "", text)  # HTML tags
    text = CODE_SPAN.sub(lambda m: m.group(2).strip(), text)
    text = re.sub(r"(\*{1,3})(\S.*?\S|\S)\1", r"\2", text)
    text = re.sub(r"(?<![\w])(_{1,3})(\S.*?\S|\S)\1(?![\w])", r"\2", text)
    return text.replace("\\", "")


def code_lines(lines):
    """The set of 0-based line numbers inside fenced code blocks (fences too)."""
    inside, fence, result = False, "", set()
    for i, line in enumerate(lines):
        m = FENCE.match(line)
        if not inside and m:
            inside, fence = True, m.group(1)
            result.add(i)
        elif inside:
            result.add(i)
            close = FENCE.match(line)
            if close and close.group(1)[0] == fence[0] and len(close.group(1)) >= len(fence) \
                    and not line.strip()[len(close.group(1)):].strip():
                inside = False
    return result


_anchor_cache = {}


def anchors_of(path):
    """Every anchor a Markdown file defines: heading slugs and explicit ids."""
    if path in _anchor_cache:
        return _anchor_cache[path]
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    skip = code_lines(lines)
    slugger, anchors = Slugger(), set()

    def add(heading):
        anchors.add(slugger.add(heading_text(heading)))

    for i, line in enumerate(lines):
        if i in skip:
            continue
        for m in EXPLICIT_ANCHOR.finditer(line):
            anchors.add(m.group(1))
        m = ATX.match(line)
        if m:
            add(m.group(2) or "")
            continue
        if (i + 1 < len(lines) and i + 1 not in skip and line.strip()
                and not line.startswith("    ") and SETEXT.match(lines[i + 1])
                and not FENCE.match(line) and not line.lstrip().startswith(("|", "-", "*", ">"))):
            add(line.strip())
    _anchor_cache[path] = anchors
    return anchors


def links_of(lines):
    """(line number, destination) of every link outside code."""
    skip = code_lines(lines)
    for i, line in enumerate(lines):
        if i in skip:
            continue
        m = REF_DEF.match(line)
        if m:
            yield i + 1, m.group(2)
            continue
        text = CODE_SPAN.sub(lambda m: " " * len(m.group(0)), line)
        if "[" in text:
            for m in INLINE_LINK.finditer(text):
                yield i + 1, m.group(1)
        for m in HTML_ATTR.finditer(text):
            yield i + 1, m.group(1)


def check_file(path, root):
    """The broken links of one Markdown file: [(line, link, why)]."""
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    problems = []
    root = os.path.realpath(root)
    for number, dest in links_of(lines):
        link = dest[1:-1] if dest.startswith("<") and dest.endswith(">") else dest
        if not link:
            problems.append((number, dest, "empty link"))
            continue
        if SCHEME.match(link) or link.startswith("//"):
            continue
        target_part, _, anchor = link.partition("#")
        target_part = urllib.parse.unquote(target_part.split("?", 1)[0])
        anchor = urllib.parse.unquote(anchor)
        if not target_part:
            target = path
        elif target_part.startswith("/"):
            target = os.path.join(root, target_part.lstrip("/"))
        else:
            target = os.path.join(os.path.dirname(path), target_part)
        target = os.path.realpath(target)
        if target != root and not target.startswith(root + os.sep):
            problems.append((number, dest, "points outside the repository"))
            continue
        if not os.path.exists(target):
            problems.append((number, dest, f"no such file or directory: {os.path.relpath(target, root)}"))
            continue
        if "#" not in link:
            continue
        if not anchor:
            continue  # "#" alone: the top of the page
        if os.path.isdir(target):
            problems.append((number, dest, "an anchor on a directory"))
            continue
        if not target.endswith((".md", ".markdown")):
            if not LINE_ANCHOR.match(anchor):
                problems.append((number, dest, f"anchor #{anchor} in a file that is not Markdown"))
            continue
        found = anchors_of(target)
        if anchor not in found:
            why = f"no anchor #{anchor} in {os.path.relpath(target, root)}"
            near = [a for a in sorted(found) if a.lower() == anchor.lower()]
            if near:
                why += f" (did you mean #{near[0]}?)"
            problems.append((number, dest, why))
    return problems


def check(files, root, out=sys.stdout):
    """Prints each broken link; returns [(relative file, line)] of them."""
    broken = []
    for path in files:
        rel = os.path.relpath(path, root)
        for number, dest, why in check_file(path, root):
            print(f"{rel}:{number}: ({dest}): {why}", file=out)
            broken.append((rel, number))
    return broken


def self_test():
    """The fixtures: exactly the links whose text starts with BAD are broken."""
    fixtures = os.path.join(HERE, "fixtures", "links")
    files = []
    for folder, dirs, names in os.walk(fixtures):
        dirs.sort()
        files += [os.path.join(folder, n) for n in sorted(names) if n.endswith(".md")]
    expected = set()
    for path in files:
        with open(path, encoding="utf-8") as f:
            for number, line in enumerate(f, start=1):
                if "[BAD" in line:
                    expected.add((os.path.relpath(path, fixtures), number))
    _anchor_cache.clear()

    quiet = io.StringIO()
    got = set(check(files, fixtures, out=quiet))
    if got != expected or not expected:
        print("check_links self-test FAILED", file=sys.stderr)
        for rel, number in sorted(expected - got):
            print(f"  not reported: {rel}:{number}", file=sys.stderr)
        for rel, number in sorted(got - expected):
            print(f"  reported but good: {rel}:{number}", file=sys.stderr)
        print(quiet.getvalue(), file=sys.stderr)
        return False
    print(f"check_links self-test: {len(expected)} bad links of the fixtures reported, no others")
    return True


def main(argv=None):
    parser = argparse.ArgumentParser(
        description="Checks the relative links and anchors of README.md, BENCHMARKS.md and "
                    "docs/**/*.md (or of the files given).")
    parser.add_argument("--root", default=DEFAULT_ROOT, help="repository root (default: this one)")
    parser.add_argument("--self-test", action="store_true",
                        help="first check that the fixtures' bad links (and only they) are reported")
    parser.add_argument("files", nargs="*", help="Markdown files (default: README.md, "
                        "BENCHMARKS.md, docs/**/*.md)")
    args = parser.parse_args(argv)
    if args.self_test and not self_test():
        return 1
    root = os.path.abspath(args.root)
    files = [os.path.abspath(f) for f in args.files] or markdown_files(root, ("README.md", "BENCHMARKS.md"))
    broken = check(files, root)
    print(f"check_links: {len(files)} files, {len(broken)} broken links")
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main())
