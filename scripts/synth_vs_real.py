#!/usr/bin/python3
"""Side-by-side figure for docs/DATASET.md: the real ISS navigation-camera images (top row) above
`semloc synth` frames of comparable views (bottom row), each tile captioned, at one scale, with
no boxes drawn, so that the two can be compared by eye.

usage: synth_vs_real.py REAL_DIR DATASET_DIR OUT.png [TILE_WIDTH]

The synthetic frames: the map survey's frame with the largest hatch box (the real hatch scene),
and the middle frame of td_yaw, iva_kibo_rot and ff_return_journey_left (rack fronts at about a
metre, the real rack scene)."""
import json
import os
import sys

import cv2
import numpy as np


def tile(img, width, caption):
    h = int(round(img.shape[0] * width / img.shape[1]))
    t = cv2.resize(img, (width, h), interpolation=cv2.INTER_AREA)
    t = cv2.cvtColor(t, cv2.COLOR_GRAY2BGR) if t.ndim == 2 else t
    bar = np.zeros((18, width, 3), np.uint8)
    cv2.putText(bar, caption, (4, 13), cv2.FONT_HERSHEY_SIMPLEX, 0.42, (255, 255, 255), 1,
                cv2.LINE_AA)
    return np.vstack([bar, t])


def row(tiles, width):
    h = max(t.shape[0] for t in tiles)
    padded = [np.vstack([t, np.zeros((h - t.shape[0], width, 3), np.uint8)]) for t in tiles]
    return np.hstack(padded)


def largest_hatch_frame(dataset):
    images = json.load(open(os.path.join(dataset, "map_survey", "detections_gt.json")))["images"]
    best, key = -1.0, None
    for k, boxes in images.items():
        if not k.startswith("gray/"):
            continue
        for b in boxes:
            if b["class"] == "hatch":
                x0, y0, x1, y1 = b["box"]
                if (x1 - x0) * (y1 - y0) > best:
                    best, key = (x1 - x0) * (y1 - y0), k
    if key is None:
        sys.exit(f"synth_vs_real.py: {dataset}/map_survey: no frame sees a hatch")
    return os.path.join(dataset, "map_survey", key)


def middle_frame(dataset, seq):
    d = os.path.join(dataset, seq, "gray")
    names = sorted(os.listdir(d))
    return os.path.join(d, names[len(names) // 2])


def main():
    if len(sys.argv) not in (4, 5):
        sys.exit(__doc__)
    real_dir, dataset, out = sys.argv[1:4]
    width = int(sys.argv[4]) if len(sys.argv) == 5 else 240
    real = ["m0004025.jpg", "m0000182.jpg", "m0000210.jpg", "m0004050.jpg"]
    synth = [("synth: map_survey (hatch)", largest_hatch_frame(dataset))]
    for seq in ("td_yaw", "iva_kibo_rot", "ff_return_journey_left"):
        synth.append(("synth: " + seq, middle_frame(dataset, seq)))
    top = [tile(cv2.imread(os.path.join(real_dir, n), cv2.IMREAD_GRAYSCALE), width, "real: " + n)
           for n in real]
    bottom = [tile(cv2.imread(p, cv2.IMREAD_GRAYSCALE), width, c) for c, p in synth]
    sheet = np.vstack([row(top, width), row(bottom, width)])
    tmp = out + ".tmp.png"
    if not cv2.imwrite(tmp, sheet):
        sys.exit("synth_vs_real.py: cannot write " + out)
    os.replace(tmp, out)


if __name__ == "__main__":
    main()
