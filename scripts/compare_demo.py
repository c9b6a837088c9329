#!/usr/bin/python3
"""Compares two semloc demo output folders ignoring timings: results tables (md, csv,
relpose_pairs), localization.json / relpose.json without timing keys, each run's trajectory,
frames.csv without the ms_* columns, and summary.json without timing keys."""
import csv, io, json, os, sys

a, b = sys.argv[1], sys.argv[2]
TIMING = ("ms", "seconds", "timing", "wall", "time", "threads", "command", "out", "dir", "path")

def strip(j):
    if isinstance(j, dict):
        return {k: strip(v) for k, v in j.items() if not any(t in k.lower() for t in TIMING)}
    if isinstance(j, list):
        return [strip(v) for v in j]
    if isinstance(j, str) and ("/tmp/" in j):
        return "<path>"
    return j

def frames(p):
    rows = list(csv.reader(open(p)))
    keep = [i for i, h in enumerate(rows[0]) if not h.startswith("ms_")]
    return [[r[i] for i in keep] for r in rows]

bad = 0
checked = 0
for root, _, files in os.walk(a):
    rel = os.path.relpath(root, a)
    if rel.startswith("dataset") or rel.startswith("report") or rel.startswith("maps"):
        continue
    for f in files:
        pa, pb = os.path.join(root, f), os.path.join(b, rel, f)
        if not os.path.exists(pb):
            print("missing", pb); bad += 1; continue
        if f.endswith(".json"):
            same = strip(json.load(open(pa))) == strip(json.load(open(pb)))
        elif f == "frames.csv":
            same = frames(pa) == frames(pb)
        else:
            same = open(pa, "rb").read() == open(pb, "rb").read()
        checked += 1
        if not same:
            print("DIFFERS", os.path.join(rel, f)); bad += 1
print(f"{checked} files compared, {bad} differ")
sys.exit(1 if bad else 0)
