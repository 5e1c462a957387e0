#!/usr/bin/env python3
"""Checks that the workspace's rust-version is at least that of every locked dependency
(an MSRV that the lockfile contradicts is a promise the build cannot keep)."""
import json
import subprocess
import sys

meta = json.loads(
    subprocess.run(
        ["cargo", "metadata", "--format-version", "1", "--locked"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
)
ids = {n["id"] for n in meta["resolve"]["nodes"]}
members = set(meta["workspace_members"])


def key(v):
    parts = [int(x) for x in v.split(".")]
    return tuple(parts + [0] * (3 - len(parts)))


ours = {p["name"]: p.get("rust_version") for p in meta["packages"] if p["id"] in members}
deps = [
    (key(p["rust_version"]), p["name"], p["version"], p["rust_version"])
    for p in meta["packages"]
    if p["id"] in ids and p["id"] not in members and p.get("rust_version")
]
need = max(deps)
claimed = ours.get("dhx")
if claimed is None or key(claimed) < need[0]:
    print(f"rust-version {claimed} is below {need[3]}, which {need[1]} {need[2]} needs")
    sys.exit(1)
print(f"rust-version {claimed}: the locked dependencies need at most {need[3]} ({need[1]} {need[2]})")
