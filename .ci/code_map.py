#!/usr/bin/env python3
"""Fails when docs/ARCHITECTURE.md's code map and the folder tree disagree: every crate
folder has a row, every row's folder exists, and every module a row names (`name.rs`) is a
file of that crate's src/ — and every module file of a crate is named in its row."""
import glob
import os
import re
import sys

text = open("docs/ARCHITECTURE.md").read()

bad = []
mapped = {}
for line in text.splitlines():
    m = re.match(r"^\| `(crates/[a-z_]+)` \(`[^`]+`[^)]*\) \| (.*)$", line)
    if m:
        mapped[m.group(1)] = m.group(2)
for folder in sorted(glob.glob("crates/*")):
    if folder not in mapped:
        bad.append(f"{folder} has no row in the code map")
for folder, row in mapped.items():
    src = os.path.join(folder, "src")
    if not os.path.isdir(src):
        bad.append(f"{folder} is in the code map but not in the tree")
        continue
    named = set(re.findall(r"`([a-z_]+)\.rs`", row))
    files = {
        os.path.splitext(os.path.basename(p))[0]
        for p in glob.glob(os.path.join(src, "*.rs"))
        if os.path.basename(p) != "lib.rs"
    }
    for n in sorted(named - files):
        bad.append(f"{folder}: the code map names {n}.rs, which is not there")
    for n in sorted(files - named):
        bad.append(f"{folder}: src/{n}.rs is not in the code map")
for b in bad:
    print(b)
if bad:
    sys.exit(1)
print(f"the code map and the tree agree ({len(mapped)} crates)")
