#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The include rule of CONTRIBUTING.md, checked on the tree (#28).

Reads the layer rule (core at the bottom; synth and tracker on core and never each other; app on
tracker and core; the Python module on core, synth and tracker) and the table "tracker/ by capability" from CONTRIBUTING.md, checks that every
tracker folder's README.md restates its row ("May include: ..."), and then reads every
`#include "..."` of core/, synth/, tracker/, app/ and python/: one that crosses a forbidden line fails,
naming the file, the line and the rule. A study header may be included only by a study or by the
study commands listed in the app row. Exit 0 when the tree keeps the rule, 1 otherwise.

usage: include_rules.py REPO_ROOT
"""
import os
import re
import sys

LAYERS = {  # layer -> layers it may include (besides itself)
    "core": set(),
    "synth": {"core"},
    "tracker": {"core"},
    "app": {"core", "tracker"},
    "python": {"core", "synth", "tracker"},
}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def folder_names(text, every):
    """Folder names in a rule cell or line: `face`, `tracker/face/`; 'every' means all."""
    if "every" in text:
        return set(every)
    names = set()
    for token in re.findall(r"`([^`]+)`", text):
        token = token.strip("/")
        if token.startswith("tracker/"):
            token = token[len("tracker/"):]
        if token and token != "core" and "/" not in token:
            names.add(token)
    return names


def read_rules(root):
    text = open(os.path.join(root, "CONTRIBUTING.md"), encoding="utf-8").read()
    m = re.search(r"^### tracker/ by capability\n(.*?)(?=\n#|\Z)", text, re.S | re.M)
    if not m:
        sys.exit("include_rules: CONTRIBUTING.md has no section '### tracker/ by capability'")
    rows = re.findall(r"^\| `tracker/([a-z_]+)/` \|[^|]*\|([^|]*)\|$", m.group(1), re.M)
    if not rows:
        sys.exit("include_rules: the tracker folder table of CONTRIBUTING.md has no rows")
    folders = [name for name, _ in rows]
    allowed = {name: folder_names(cell, folders) - {name} for name, cell in rows}
    study_commands = set(re.findall(r"`(app/[a-z_]+\.cpp)`", text))
    return folders, allowed, study_commands


def main(root):
    folders, allowed, study_commands = read_rules(root)
    errors = []
    on_disk = sorted(d for d in os.listdir(os.path.join(root, "tracker"))
                     if os.path.isdir(os.path.join(root, "tracker", d)))
    for d in on_disk:
        if d not in allowed:
            errors.append(f"tracker/{d}/: a folder missing from CONTRIBUTING.md's table")
    for d in folders:
        readme = os.path.join(root, "tracker", d, "README.md")
        if not os.path.isfile(readme):
            errors.append(f"tracker/{d}/README.md: missing (each folder opens with one)")
            continue
        m = re.search(r"^May include:(.*?)(?:\n\n|\Z)", open(readme, encoding="utf-8").read(),
                      re.S | re.M)
        line = m.group(1) if m else None
        said = folder_names(line or "", folders) - {d}
        if line is None or said != allowed[d]:
            errors.append(f"tracker/{d}/README.md: 'May include' says {sorted(said)}, "
                          f"CONTRIBUTING.md says {sorted(allowed[d])}")
    for layer in LAYERS:
        for dirpath, _, files in os.walk(os.path.join(root, layer)):
            for f in sorted(files):
                if not f.endswith((".h", ".cpp")):
                    continue
                path = os.path.join(dirpath, f)
                rel = os.path.relpath(path, root)
                for n, text in enumerate(open(path, encoding="utf-8"), 1):
                    m = INCLUDE.match(text)
                    if not m:
                        continue
                    inc = m.group(1)
                    top = inc.split("/")[0]
                    if top not in LAYERS:
                        continue  # a system or third-party header in quotes
                    where = f"{rel}:{n}: #include \"{inc}\""
                    if not os.path.isfile(os.path.join(root, inc)):
                        errors.append(f"{where}: no such file in the tree")
                    if top != layer and top not in LAYERS[layer]:
                        errors.append(f"{where}: {layer}/ may not include {top}/")
                        continue
                    if top != "tracker":
                        continue
                    parts = inc.split("/")
                    target = parts[1] if len(parts) > 2 else None
                    if target is None:
                        errors.append(f"{where}: tracker headers live in a folder by capability")
                        continue
                    if layer == "python":
                        if target == "studies":
                            errors.append(f"{where}: the Python module is the product; it never "
                                          f"includes a study")
                        continue
                    if layer == "app":
                        if target == "studies" and rel not in study_commands:
                            errors.append(f"{where}: only the study commands "
                                          f"({', '.join(sorted(study_commands))}) include a study")
                        continue
                    source = rel.split("/")[1]
                    if target != source and target not in allowed.get(source, set()):
                        errors.append(f"{where}: tracker/{source}/ may not include "
                                      f"tracker/{target}/ (CONTRIBUTING.md)")
    for e in errors:
        print(e)
    print(f"include_rules: {len(errors)} violation(s) in {len(folders)} tracker folders")
    return 1 if errors else 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1]))
