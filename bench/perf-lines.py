#!/usr/bin/env python3
"""Thread-time per source line of slitflow, from `perf record -e cpu-clock` samples.

perf's own `--sort srcline` names no lines of this binary here, so the samples' addresses
are put through addr2line: each sample counts for the innermost inlined frame that is
slitflow's own code (dependencies have no line tables, see Cargo.toml). Seconds are samples
over the sampling rate.

    perf record -e cpu-clock -F 999 -o one.data slitflow bench --threads 1
    perf record -e cpu-clock -F 999 -o two.data slitflow bench --threads 2
    python3 bench/perf-lines.py one.data                # the 40 costliest lines
    python3 bench/perf-lines.py one.data two.data 60    # both, side by side, and their ratio

A binary rebuilt since the recording is named after the data files (the one that ran,
kept elsewhere): `python3 bench/perf-lines.py one.data two.data old/slitflow`.

Samples outside the binary (the kernel, libc) are one row, `(outside the binary)`.
"""

import collections
import re
import subprocess
import sys

RATE = 999  # samples per second per thread, as recorded above


def lines(data, binary):
    """Samples per source line of `data`, and the sample total. `binary` is the slitflow
    that ran (`None`: the file at the path perf saw it run from)."""
    mmaps = subprocess.run(
        ["perf", "script", "-i", data, "--show-mmap-events"], capture_output=True, text=True
    ).stdout
    m = re.search(
        r"MMAP2? \d+/\d+: \[(0x[0-9a-f]+)\((0x[0-9a-f]+)\) @ (0x[0-9a-f]+) [^\]]*\]: "
        r"r-xp (\S*/slitflow[^/\s]*)\n",
        mmaps,
    )
    if m is None:
        sys.exit(f"{data}: no executable mapping of a slitflow binary")
    start, size, offset = (int(x, 16) for x in m.groups()[:3])
    binary = binary or m.group(4)
    # The file offset of the text segment lies one page below its virtual address.
    headers = subprocess.run(["readelf", "-lW", binary], capture_output=True, text=True).stdout
    text = next(l.split() for l in headers.splitlines() if "LOAD" in l and "R E" in l)
    bias = int(text[2], 16) - int(text[1], 16)
    ips = collections.Counter(
        int(ip, 16)
        for ip in subprocess.run(
            ["perf", "script", "-i", data, "-F", "ip"], capture_output=True, text=True
        ).stdout.split()
    )
    total = sum(ips.values())
    inside = {ip: n for ip, n in ips.items() if start <= ip < start + size}
    addresses = {ip: ip - start + offset + bias for ip in inside}
    out = subprocess.run(
        ["addr2line", "-e", binary, "-i", "-a"] + [hex(a) for a in addresses.values()],
        capture_output=True,
        text=True,
    ).stdout.splitlines()
    frames, current = {}, None
    for l in out:
        if l.startswith("0x"):
            current = int(l, 16)
            frames[current] = []
        elif l.strip() and current is not None:
            frames[current].append(l.split(" ")[0])
    count = collections.Counter()
    for ip, n in inside.items():
        own = [f for f in frames.get(addresses[ip], []) if "/src/" in f and "registry" not in f
               and "rustc" not in f and "library/" not in f]
        count[re.sub(r".*/src/", "src/", own[0]) if own else "(no line of slitflow)"] += n
    count["(outside the binary)"] = total - sum(inside.values())
    return count, total


def main():
    args = sys.argv[1:]
    rows = int(args.pop()) if args and args[-1].isdigit() else 40
    binary = None
    if len(args) > 1 and not args[-1].endswith(".data"):
        binary = args.pop()
    runs = [lines(d, binary) for d in args]
    print("total thread-time:", ", ".join(f"{t / RATE:.1f} s" for _, t in runs))
    keys = sorted(set().union(*(c for c, _ in runs)), key=lambda k: -runs[-1][0][k])
    for k in keys[:rows]:
        cells = " ".join(f"{c[k] / RATE:8.2f}" for c, _ in runs)
        ratio = ""
        if len(runs) == 2 and runs[0][0][k]:
            ratio = f" {runs[1][0][k] / runs[0][0][k]:6.2f}"
        print(f"{k:<45} {cells}{ratio}")


main()
