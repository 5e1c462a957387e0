#!/usr/bin/env python3
"""dhx on a large traces CSV against numpy reading the same file, in one run.

    cargo build --release --example make_traces -p dhx-measure
    target/release/examples/make_traces 1666667 /tmp/traces-10m.csv     # 10,000,013 rows
    python3 -m venv target/bench-venv && target/bench-venv/bin/pip install numpy
    target/bench-venv/bin/python tests/bench/numpy_traces.py target/release/dhx /tmp/traces-10m.csv [RUNS]

RUNS times (default 3) in turn:

- numpy: `np.loadtxt(FILE, delimiter=",", comments="#", skiprows=HEAD)` in a Python process
  already running (timed inside it): only reading the numbers, no fit;
- dhx: the whole `dhx extract FILE -f json` process (reading, the robust fit of every
  joint over every row, the DH extraction and its verification, the JSON), with its peak
  memory (`/usr/bin/time`).

Prints each side's median and the ratio of the medians (dhx's whole job over numpy's reading
alone). The machine is shared: only the ratio, within one run, means anything.
"""

import os
import statistics
import subprocess
import sys
import time

import numpy as np


def main() -> None:
    dhx, path = sys.argv[1], sys.argv[2]
    runs = int(sys.argv[3]) if len(sys.argv) > 3 else 3
    size = os.path.getsize(path)
    # the comment lines and the header: numpy's skiprows counts lines, comments included
    with open(path) as f:
        head = 0
        for line in f:
            head += 1
            if not line.startswith("#"):
                break
    peer, ours, peaks = [], [], []
    for _ in range(runs):
        t = time.perf_counter()
        rows = np.loadtxt(path, delimiter=",", comments="#", skiprows=head)
        peer.append(time.perf_counter() - t)
        n = len(rows)
        del rows
        out = subprocess.run(
            ["/usr/bin/time", "-f", "%e %M", dhx, "extract", path, "-f", "json"],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            text=True,
            check=True,
        )
        secs, kb = out.stderr.strip().splitlines()[-1].split()
        ours.append(float(secs))
        peaks.append(int(kb) * 1024)
    p, o = statistics.median(peer), statistics.median(ours)
    print(f"{n} rows, {size / 1e6:.1f} MB, {runs} runs")
    print(f"numpy.loadtxt (reading only): median {p:.2f} s")
    print(f"dhx extract (whole process):  median {o:.2f} s, peak memory {max(peaks) / size:.2f} x the file")
    print(f"dhx / numpy: {o / p:.2f}")


if __name__ == "__main__":
    main()
