"""Measures a detector with semloc's own commands: mAP@0.5 on a held-out synthetic seed
(`semloc synth`, generator defaults: real-image textures, heavy changes) and AP on the seven real
ISS images against data/iss-real-labels, plus how many real images get at least one correct box
(IoU >= 0.5, same class) at the operating score.

    /usr/bin/python3 training/iss_detector/evaluate.py --semloc build/bin/semloc \
        --model models/iss_detector_416x288.onnx --work WORK
"""

import argparse
import json
import os
import subprocess

HELD_OUT_SEED = 900  # apart from the demo's seeds 1-3 and the training seeds 1000+
REPO = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))


def parse_args():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--semloc", required=True)
    p.add_argument("--model", required=True)
    p.add_argument("--work", required=True)
    p.add_argument("--seed", type=int, default=HELD_OUT_SEED)
    p.add_argument("--frames", type=int, default=5, help="frames per query sequence")
    p.add_argument("--score", type=float, default=0.5, help="operating score")
    p.add_argument("--threads", type=int, default=2)
    return p.parse_args()


def run(cmd):
    return subprocess.run(cmd, check=True, stdout=subprocess.PIPE, text=True).stdout


def iou(a, b):
    w = min(a[2], b[2]) - max(a[0], b[0])
    h = min(a[3], b[3]) - max(a[1], b[1])
    if w <= 0 or h <= 0:
        return 0.0
    i = w * h
    return i / ((a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - i)


def images_with_correct_box(det, gt, score):
    found = []
    for key, boxes in gt["images"].items():
        dets = [d for d in det["images"].get(key, []) if d["score"] >= score]
        if any(d["class"] == g["class"] and iou(d["box"], g["box"]) >= 0.5
               for d in dets for g in boxes):
            found.append(key)
    return found


def held_out_set(a, work):
    ds = os.path.join(work, f"heldout_{a.seed}")
    if not os.path.exists(os.path.join(ds, "complete.json")):
        run([a.semloc, "synth", "--out", ds, "--seed", str(a.seed), "--frames", str(a.frames),
             "--map-frames", "10", "--stats-frames", "0", "--threads", str(a.threads)])
    # Query sequences only (gray/ and gray_raw/), keyed <sequence>/<image key>.
    listing, gt = [], {"images": {}}
    for seq in sorted(os.listdir(ds)):
        f = os.path.join(ds, seq, "detections_gt.json")
        if seq == "map_survey" or not os.path.exists(f):
            continue
        d = json.load(open(f))
        gt["classes"], gt["meta"] = d["classes"], {"source": f"semloc synth --seed {a.seed}"}
        for key, boxes in sorted(d["images"].items()):
            listing.append(f"{seq}/{key}")
            gt["images"][f"{seq}/{key}"] = boxes
    with open(os.path.join(ds, "images.txt"), "w") as f:
        f.write("\n".join(listing) + "\n")
    with open(os.path.join(ds, "groundtruth.json"), "w") as f:
        json.dump(gt, f)
    return os.path.join(ds, "images.txt"), os.path.join(ds, "groundtruth.json")


def evaluate(a, name, images, gt_file, out):
    det_file = os.path.join(out, "detections.json")
    os.makedirs(out, exist_ok=True)
    # A low threshold for the whole precision-recall curve; P/R at the operating score.
    run([a.semloc, "detect", "--model", a.model, "--images", images, "--out", det_file,
         "--score", "0.05", "--threads", str(a.threads)])
    text = run([a.semloc, "eval", "--detections", det_file, "--groundtruth-detections", gt_file,
                "--score", str(a.score), "--out", out])
    ev = json.load(open(os.path.join(out, "detection_eval.json")))
    print(f"== {name}\n{text}")
    return ev, json.load(open(det_file)), json.load(open(gt_file))


def main():
    a = parse_args()
    os.makedirs(a.work, exist_ok=True)
    images, gt = held_out_set(a, a.work)
    syn, _, _ = evaluate(a, f"held-out synthetic seed {a.seed}", images, gt,
                         os.path.join(a.work, "eval_synthetic"))
    real_gt = os.path.join(REPO, "data", "iss-real-labels", "iss_real_groundtruth.json")
    real, det, gtj = evaluate(a, "seven real ISS images", os.path.join(REPO, "data", "iss-real"),
                              real_gt, os.path.join(a.work, "eval_real"))
    found = images_with_correct_box(det, gtj, a.score)
    summary = {"model": os.path.basename(a.model), "heldout_seed": a.seed,
               "synthetic_map50": syn["map"], "real_map50": real["map"],
               "real_images_with_correct_box": len(found), "real_images": len(gtj["images"]),
               "operating_score": a.score, "real_found": sorted(found)}
    with open(os.path.join(a.work, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    print(json.dumps(summary, indent=1))


if __name__ == "__main__":
    main()
