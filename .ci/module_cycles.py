#!/usr/bin/env python3
"""Fails when modules of one crate import each other, directly or round a loop: each crate's
modules must form layers. `crate::name` is traced to the module that defines `name`, through
the `pub use module::{...}` lines of lib.rs; test modules (after `#[cfg(test)]`) are skipped."""
import glob
import os
import re
import sys


def uses(text):
    text = text.split("#[cfg(test)]")[0]
    text = re.sub(r"//.*", "", text)
    out = set()
    for m in re.finditer(r"crate::\{([^}]*)\}", text):
        out.update(x.strip().split("::")[0] for x in m.group(1).split(","))
    out.update(re.findall(r"crate::([A-Za-z_][A-Za-z0-9_]*)", text))
    return {x for x in out if x and x != "{"}


bad = []
for src in sorted(glob.glob("crates/*/src")) + ["src"]:
    lib = os.path.join(src, "lib.rs")
    if not os.path.exists(lib):
        lib = os.path.join(src, "main.rs")
    modules = {
        os.path.splitext(os.path.basename(p))[0]: p
        for p in glob.glob(os.path.join(src, "*.rs"))
        if os.path.basename(p) not in ("lib.rs", "main.rs")
    }
    owner = {m: m for m in modules}
    for m in re.finditer(r"pub use (\w+)::\{([^}]*)\}", open(lib).read()):
        for name in m.group(2).split(","):
            owner[name.strip()] = m.group(1)
    for m in re.finditer(r"pub use (\w+)::(\w+);", open(lib).read()):
        owner[m.group(2)] = m.group(1)
    graph = {
        mod: {owner[u] for u in uses(open(p).read()) if u in owner and owner[u] != mod}
        for mod, p in modules.items()
    }

    # strongly connected components (Tarjan)
    index, low, stack, on, comps = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                comps.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    for c in comps:
        bad.append(f"{src}: modules {', '.join(c)} import each other")
for b in bad:
    print(b)
if bad:
    sys.exit(1)
print("no module imports one that imports it back")
