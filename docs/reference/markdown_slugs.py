"""What the docs' generator and their checks share about Markdown: GitHub's
heading anchors and the set of pages.

GitHub's anchor of a heading (github-slugger): its rendered text in lower
case, punctuation but '-' and '_' dropped, each space a '-'; a repeated one
gets -1, -2, ... The generator writes links with it (generate.py) and the link
check accepts anchors with it (tests/docs/check_links.py), so they cannot
disagree.
"""

import os
import re


def slug(text):
    """GitHub's anchor of a heading whose rendered text is `text`, before
    de-duplication (Slugger does that)."""
    text = text.strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


class Slugger:
    """Anchors of a page's headings in order, de-duplicated as GitHub does."""

    def __init__(self):
        self.seen = {}

    def add(self, heading):
        base = slug(heading)
        result = base
        while result in self.seen:
            self.seen[base] += 1
            result = f"{base}-{self.seen[base]}"
        self.seen[result] = 0
        return result


def markdown_files(root, top=("README.md",)):
    """The project's pages: the `top` files that exist, then docs/**/*.md in
    sorted order."""
    files = [os.path.join(root, name) for name in top if os.path.isfile(os.path.join(root, name))]
    for folder, dirs, names in os.walk(os.path.join(root, "docs")):
        dirs.sort()
        files += [os.path.join(folder, n) for n in sorted(names) if n.endswith(".md")]
    return files
