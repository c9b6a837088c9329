#!/usr/bin/python3
"""Converts labels_preview.txt (boxes drawn on 640-px-wide previews) into semloc's detections
format in the images' own pixels: iss_real_groundtruth.json. Run from this folder."""
import json

SCALE = 780.0 / 640.0  # preview -> image (the images are 780x620)
CLASSES = [("handrail", 0, True), ("vent", 1, True), ("light", 2, True), ("hatch", 3, True),
           ("dock", 4, True), ("sign", 5, True), ("cargo_bag", 6, False), ("laptop", 7, False)]

images = {}
for line in open("labels_preview.txt"):
    line = line.strip()
    if not line or line.startswith("#"):
        continue
    name, cls, *box = line.split()
    x0, y0, x1, y1 = (min(round(float(v) * SCALE, 1), lim) for v, lim in zip(box, (780, 620, 780, 620)))
    images.setdefault(name, []).append({"class": cls, "score": 1.0, "box": [x0, y0, x1, y1]})
out = {
    "classes": [{"name": n, "id": i, "static": s} for n, i, s in CLASSES],
    "meta": {"source": "labelled by eye (issue 16), see README.md beside this file"},
    "images": images,
}
with open("iss_real_groundtruth.json", "w") as f:
    json.dump(out, f, indent=1)
    f.write("\n")
