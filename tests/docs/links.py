#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Every relative link of README.md, CONTRIBUTING.md, docs/ and the tracker folders' READMEs
resolves (#28): the file or folder exists in the tree and, for `file.md#anchor`, the page has a
heading with that anchor (GitHub's rule: lower case, punctuation other than '-' and '_' dropped,
spaces to '-'). Links inside code blocks are not links. Exit 0 when all resolve, 1 otherwise.

usage: links.py REPO_ROOT
"""
import glob
import os
import re
import sys

LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")


def anchors(path):
    out, seen = set(), {}
    fence = False
    for line in open(path, encoding="utf-8"):
        if line.startswith("```"):
            fence = not fence
        m = None if fence else re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if not m:
            continue
        slug = re.sub(r"[^\w\- ]", "", m.group(1).strip().lower().replace("`", "")).replace(" ", "-")
        n = seen.get(slug, 0)
        seen[slug] = n + 1
        out.add(slug if n == 0 else f"{slug}-{n}")
    return out


def main(root):
    pages = ["README.md", "CONTRIBUTING.md"]
    pages += sorted(os.path.relpath(p, root) for p in glob.glob(os.path.join(root, "docs", "**", "*.md"), recursive=True))
    pages += sorted(os.path.relpath(p, root) for p in glob.glob(os.path.join(root, "tracker", "*", "README.md")))
    bad, count = [], 0
    for page in pages:
        fence = False
        for n, line in enumerate(open(os.path.join(root, page), encoding="utf-8"), 1):
            if line.startswith("```"):
                fence = not fence
            if fence:
                continue
            for target in LINK.findall(line):
                if re.match(r"^[a-z]+:", target):
                    continue  # http:, https:, mailto:
                count += 1
                path, _, anchor = target.partition("#")
                full = os.path.normpath(os.path.join(root, os.path.dirname(page), path)) if path \
                    else os.path.join(root, page)
                if not full.startswith(os.path.abspath(root)) and not full.startswith(root):
                    bad.append(f"{page}:{n}: {target}: leaves the repository")
                elif not os.path.exists(full):
                    bad.append(f"{page}:{n}: {target}: no such file")
                elif anchor and full.endswith(".md") and anchor not in anchors(full):
                    bad.append(f"{page}:{n}: {target}: no heading with that anchor")
    for b in bad:
        print(b)
    print(f"links: {count} relative links in {len(pages)} pages, {len(bad)} broken")
    return 1 if bad else 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    sys.exit(main(os.path.abspath(sys.argv[1])))
