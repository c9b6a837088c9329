"""Training data: `semloc synth` renders (ground-truth boxes) and their augmentation."""

import json
import os
import subprocess

import cv2
import numpy as np

# Stored size of every training image (stretched, as the detector stretches its input); the
# augmentation zooms and shifts inside it.
STORE_W, STORE_H = 416, 304


def synth_variant(seed, walls="mixed"):
    """The domain randomisation semloc synth offers, chosen by seed: change level (lighting gain,
    gradient, lights off), wall textures and motion blur. walls: "mixed" (crops of the real ISS
    images, procedural panels on every fourth seed), "procedural" (always) or "real" (never)."""
    changes = ("none", "light", "heavy")[seed % 3]
    procedural = walls == "procedural" or (walls == "mixed" and seed % 4 == 3)
    textures = "procedural" if procedural else None
    blur = 3 if seed % 5 == 1 else 1
    return changes, textures, blur


def render(semloc, out_dir, seed, frames, map_frames, threads, walls="mixed"):
    """One `semloc synth` dataset; skipped when a complete one is there (resume)."""
    if os.path.exists(os.path.join(out_dir, "complete.json")):
        return
    changes, textures, blur = synth_variant(seed, walls)
    cmd = [semloc, "synth", "--out", out_dir, "--seed", str(seed), "--frames", str(frames),
           "--map-frames", str(map_frames), "--changes", changes, "--motion-blur", str(blur),
           "--stats-frames", "0", "--threads", str(threads)]
    if textures:
        cmd += ["--textures", textures]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)


def class_names(dataset_dir):
    d = json.load(open(os.path.join(dataset_dir, "map_survey", "detections_gt.json")))
    classes = sorted(d["classes"], key=lambda c: c["id"])
    return [c["name"] for c in classes], [c["name"] for c in classes if c["static"]]


def load_dataset(dataset_dir, names):
    """Every image of every sequence (gray/ and gray_raw/) with its ground-truth boxes, stored
    at STORE_W x STORE_H: list of (uint8 image, float32 [n, 4] x0 y0 x1 y1, int64 [n] class)."""
    ids = {n: i for i, n in enumerate(names)}
    out = []
    for seq in sorted(os.listdir(dataset_dir)):
        gt = os.path.join(dataset_dir, seq, "detections_gt.json")
        if not os.path.exists(gt):
            continue
        images = json.load(open(gt))["images"]
        for key in sorted(images):
            img = cv2.imread(os.path.join(dataset_dir, seq, key), cv2.IMREAD_GRAYSCALE)
            h, w = img.shape
            sx, sy = STORE_W / w, STORE_H / h
            img = cv2.resize(img, (STORE_W, STORE_H), interpolation=cv2.INTER_AREA)
            boxes = [b["box"] for b in images[key] if b["class"] in ids]
            cls = [ids[b["class"]] for b in images[key] if b["class"] in ids]
            b = np.array(boxes, np.float32).reshape(-1, 4)
            b[:, [0, 2]] = (b[:, [0, 2]] + 0.5) * sx
            b[:, [1, 3]] = (b[:, [1, 3]] + 0.5) * sy
            out.append((img, b, np.array(cls, np.int64)))
    return out


def augment(rng, img, boxes, cls, out_w, out_h, zoom_in=0.0):
    """Geometric (zoom, shift, flips) and photometric (exposure, gamma, contrast, blur, sensor
    noise, JPEG) randomisation. A share `zoom_in` of the samples is zoomed 1.4-2.6x instead of
    0.75-1.4x: the real navigation camera sees objects from closer than any synthetic trajectory
    (the hatch fills most of the real frame). Returns a float32 [3, out_h, out_w] image in
    [0, 1], boxes in output pixels and their classes."""
    h, w = img.shape
    zoom = rng.uniform(1.4, 2.6) if rng.random() < zoom_in else rng.uniform(0.75, 1.4)
    sx, sy = out_w / w * zoom, out_h / h * zoom
    cx = w / 2 + rng.uniform(-0.2, 0.2) * w
    cy = h / 2 + rng.uniform(-0.2, 0.2) * h
    fx = -1 if rng.random() < 0.5 else 1
    fy = -1 if rng.random() < 0.2 else 1
    m = np.array([[fx * sx, 0, out_w / 2 - fx * sx * cx], [0, fy * sy, out_h / 2 - fy * sy * cy]])
    border = float(rng.uniform(0, 255))
    a = cv2.warpAffine(img, m, (out_w, out_h), flags=cv2.INTER_LINEAR,
                       borderMode=cv2.BORDER_CONSTANT, borderValue=border)
    # Boxes: transform, order, clip; keep those with >= 35 % of their area left and >= 3 px.
    xs = boxes[:, [0, 2]] * m[0, 0] + m[0, 2]
    ys = boxes[:, [1, 3]] * m[1, 1] + m[1, 2]
    b = np.stack([xs.min(1), ys.min(1), xs.max(1), ys.max(1)], 1)
    area = (b[:, 2] - b[:, 0]) * (b[:, 3] - b[:, 1])
    c = b.copy()
    c[:, [0, 2]] = c[:, [0, 2]].clip(0, out_w)
    c[:, [1, 3]] = c[:, [1, 3]].clip(0, out_h)
    cw, ch = c[:, 2] - c[:, 0], c[:, 3] - c[:, 1]
    keep = (cw >= 3) & (ch >= 3) & (cw * ch >= 0.35 * np.maximum(area, 1e-6))
    c, k = c[keep], cls[keep]
    # Photometric.
    f = a.astype(np.float32) / 255.0
    f = np.power(f, rng.uniform(0.6, 1.6))
    f = (f - 0.5) * rng.uniform(0.7, 1.3) + 0.5
    f = f * rng.uniform(0.6, 1.5) + rng.uniform(-0.08, 0.08)
    if rng.random() < 0.3:
        f = cv2.GaussianBlur(f, (0, 0), rng.uniform(0.5, 1.5))
    if rng.random() < 0.5:
        f = f + rng.normal(0, rng.uniform(0.005, 0.03), f.shape).astype(np.float32)
    f = np.clip(f, 0, 1)
    if rng.random() < 0.3:
        q = int(rng.integers(30, 90))
        ok, enc = cv2.imencode(".jpg", (f * 255).astype(np.uint8), [cv2.IMWRITE_JPEG_QUALITY, q])
        f = cv2.imdecode(enc, cv2.IMREAD_GRAYSCALE).astype(np.float32) / 255.0
    return np.repeat(f[None], 3, 0), c.astype(np.float32), k
