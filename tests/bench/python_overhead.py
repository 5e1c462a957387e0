#!/usr/bin/env python3
"""The Python package's overhead over its Rust call, per extraction.

    pip install dist/dhx-*.whl
    python tests/bench/python_overhead.py [ROBOT.urdf] [N]

Times, in turn and N times each (default 2,000), `dhx._dhx.extract_json(path)` (the Rust
pipeline: reading, extraction, verification, the JSON document, and the call from Python)
and `dhx.extract(path)` (that, plus turning the document into the result object), and
prints the medians and their difference: what the Python layer adds.
"""

import statistics
import sys
import time

import dhx
from dhx import _dhx


def timed(f, n):
    out = []
    for _ in range(n):
        t = time.perf_counter()
        f()
        out.append(time.perf_counter() - t)
    return out


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else "assets/robots/iiwa14.urdf"
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 2000
    for _ in range(50):  # warm caches
        dhx.extract(path)
    rust, py = [], []
    for _ in range(5):  # interleaved, so that the machine's load falls on both
        rust += timed(lambda: _dhx.extract_json(path), n // 5)
        py += timed(lambda: dhx.extract(path), n // 5)
    r, p = statistics.median(rust), statistics.median(py)
    print(f"{path}, {n} calls each")
    print(f"Rust call (dhx._dhx.extract_json): median {r * 1e6:.1f} us")
    print(f"dhx.extract:                       median {p * 1e6:.1f} us")
    print(f"overhead of the Python layer:      {(p - r) * 1e6:.1f} us")


if __name__ == "__main__":
    main()
