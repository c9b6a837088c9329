#!/usr/bin/env python3
"""Peak resident memory of `semloc localize`, against the map's size.

Usage: bench/localize_memory.py SEMLOC DEMO_DIR [SEQUENCE] [--modes m1,m2] [--threads N]

Runs `semloc localize` on DEMO_DIR/dataset/SEQUENCE (default td_roll) for each mode (semantic on
maps/semantic.map, the others on maps/full.map) and prints one row per run: the map file's size,
the peak resident set (VmHWM, what /usr/bin/time calls maximum resident), and the peaks of its two
parts sampled every 5 ms from /proc: RssAnon (semloc's own heap, stacks) and RssFile (pages of
the executable and of the shared libraries, which other processes share and the kernel can
drop). Results are written to a temporary folder that is removed afterwards.
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time


def status_kb(pid):
    """VmHWM, RssAnon and RssFile of a running process in kB (None once it has gone)."""
    out = {}
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                key, _, rest = line.partition(":")
                if key in ("VmHWM", "RssAnon", "RssFile"):
                    out[key] = int(rest.split()[0])
    except OSError:
        return None
    return out


def run(semloc, map_path, sequence, mode, threads, out_dir):
    cmd = [semloc, "localize", "--map", map_path, "--sequence", sequence, "--mode", mode,
           "--out", out_dir, "--seed", "1", "--threads", str(threads)]
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    peak = {"VmHWM": 0, "RssAnon": 0, "RssFile": 0}
    while p.poll() is None:
        s = status_kb(p.pid)
        if s:
            for k, v in s.items():
                peak[k] = max(peak[k], v)
        time.sleep(0.005)
    err = p.stderr.read().decode(errors="replace")
    if p.returncode != 0:
        sys.exit(f"localize_memory: {' '.join(cmd)} failed ({p.returncode}): {err.strip()}")
    return peak


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("semloc")
    ap.add_argument("demo")
    ap.add_argument("sequence", nargs="?", default="td_roll")
    ap.add_argument("--modes", default="baseline,semantic,semantic-fallback,semantic-weighted")
    ap.add_argument("--threads", type=int, default=1)
    a = ap.parse_args()
    sequence = os.path.join(a.demo, "dataset", a.sequence)
    print("| mode | map | map file MB | peak RSS MB | peak anonymous MB | peak file-backed MB |")
    print("|---|---|---:|---:|---:|---:|")
    with tempfile.TemporaryDirectory() as tmp:
        for i, mode in enumerate(a.modes.split(",")):
            name = "semantic" if mode == "semantic" else "full"
            map_path = os.path.join(a.demo, "maps", name + ".map")
            peak = run(a.semloc, map_path, sequence, mode, a.threads, os.path.join(tmp, str(i)))
            mb = os.path.getsize(map_path) / 1e6
            print(f"| {mode} | {name}.map | {mb:.1f} | {peak['VmHWM'] / 1000:.1f} | "
                  f"{peak['RssAnon'] / 1000:.1f} | {peak['RssFile'] / 1000:.1f} |")


if __name__ == "__main__":
    main()
