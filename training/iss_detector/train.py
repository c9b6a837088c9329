"""Trains semloc's ISS detector on `semloc synth` renders and exports it for `semloc detect`.

    /usr/bin/python3 training/iss_detector/train.py --semloc build/bin/semloc --work WORK \
        --out models/iss_detector_416x288.onnx

Renders the training datasets (seeds 1000 + k, apart from the evaluation seeds), trains with
checkpoints in WORK/checkpoint.pt (an interrupted run resumes from the last finished epoch),
exports ONNX (opset 11) and writes the model card beside it. Deterministic seeds; CPU only.
"""

import argparse
import json
import os
import time

import numpy as np
import torch

import data
import model as net

FIRST_TRAIN_SEED = 1000


def parse_args():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--semloc", required=True, help="the semloc executable")
    p.add_argument("--work", required=True, help="renders, checkpoints and logs")
    p.add_argument("--out", required=True, help="the ONNX model to write (card beside it)")
    p.add_argument("--seeds", type=int, default=12, help="training datasets (seeds 1000..)")
    p.add_argument("--frames", type=int, default=3, help="frames per query sequence")
    p.add_argument("--map-frames", type=int, default=40, help="frames of each map survey")
    p.add_argument("--walls", choices=("mixed", "procedural", "real"), default="mixed",
                   help="wall textures of the renders: real ISS crops with procedural panels on "
                        "every fourth seed, or one kind only")
    p.add_argument("--input", default="416x288",
                   help="network input WxH (multiples of 32; at most 416 wide)")
    p.add_argument("--epochs", type=int, default=30)
    p.add_argument("--batch", type=int, default=16)
    p.add_argument("--lr", type=float, default=3e-3)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--seed", type=int, default=7, help="weights and augmentation")
    p.add_argument("--zoom-in", type=float, default=0.25,
                   help="share of the samples zoomed 1.4-2.6x (objects seen from close up)")
    p.add_argument("--score", type=float, default=0.3,
                   help="the card's default minimum score (the held-out operating point)")
    a = p.parse_args()
    try:
        a.width, a.height = (int(v) for v in a.input.lower().split("x"))
    except ValueError:
        p.error(f"--input {a.input}: expected WxH, e.g. 320x224")
    if a.width % 32 or a.height % 32 or not 0 < a.width <= 416 or not 0 < a.height <= 416:
        p.error(f"--input {a.input}: width and height must be multiples of 32, at most 416")
    return a


def assign(centres, boxes, radius):
    """Positive cells of one image: cell centres inside a box and within `radius` pixels of its
    centre (per axis); a box with none gets the cell nearest its centre; a cell claimed by
    several boxes goes to the smallest. Returns (index of the box per cell or -1)."""
    n = boxes.shape[0]
    owner = torch.full((centres.shape[0],), -1, dtype=torch.long)
    if n == 0:
        return owner
    x, y = centres[:, 0:1], centres[:, 1:2]  # [N, 1]
    bc = (boxes[:, :2] + boxes[:, 2:]) / 2
    inside = (x > boxes[:, 0]) & (x < boxes[:, 2]) & (y > boxes[:, 1]) & (y < boxes[:, 3])
    near = ((x - bc[:, 0]).abs() < radius) & ((y - bc[:, 1]).abs() < radius)
    pos = inside & near  # [N, n]
    nearest = ((centres[:, None, :] - bc[None]) ** 2).sum(-1).argmin(0)  # [n]
    pos[nearest, torch.arange(n)] = True
    area = (boxes[:, 2] - boxes[:, 0]) * (boxes[:, 3] - boxes[:, 1])
    cost = torch.where(pos, area[None].expand_as(pos), torch.full_like(pos, 1e12, dtype=torch.float))
    best = cost.argmin(1)
    owner[pos.any(1)] = best[pos.any(1)]
    return owner


def giou(a, b):
    lt, rb = torch.max(a[:, :2], b[:, :2]), torch.min(a[:, 2:], b[:, 2:])
    inter = (rb - lt).clamp(min=0).prod(1)
    area_a, area_b = (a[:, 2:] - a[:, :2]).prod(1), (b[:, 2:] - b[:, :2]).prod(1)
    union = area_a + area_b - inter
    iou = inter / union.clamp(min=1e-6)
    hull = (torch.max(a[:, 2:], b[:, 2:]) - torch.min(a[:, :2], b[:, :2])).prod(1)
    return iou, iou - (hull - union) / hull.clamp(min=1e-6)


def loss_fn(det, outputs, targets):
    ltrb, obj, cls = outputs
    bsz = ltrb.shape[0]
    boxes = det.boxes_xyxy(ltrb).flatten(2).transpose(1, 2)  # [B, N, 4]
    obj = obj.flatten(2).squeeze(1)  # [B, N]
    cls = cls.flatten(2).transpose(1, 2)  # [B, N, C]
    centres = det.centres.flatten(2)[0].t()  # [N, 2]
    obj_t = torch.zeros_like(obj)
    l_box, l_cls, npos = 0.0, 0.0, 0
    for i in range(bsz):
        gb, gc = targets[i]
        owner = assign(centres, gb, 2.5 * net.STRIDE)
        p = owner >= 0
        if not p.any():
            continue
        tb, tc = gb[owner[p]], gc[owner[p]]
        iou, g = giou(boxes[i, p], tb)
        l_box = l_box + (1 - g).sum()
        onehot = torch.nn.functional.one_hot(tc, cls.shape[-1]).float()
        l_cls = l_cls + torch.nn.functional.binary_cross_entropy_with_logits(
            cls[i, p], onehot, reduction="sum")
        obj_t[i, p] = 0.25 + 0.75 * iou.detach().clamp(min=0)
        npos += int(p.sum())
    l_obj = torch.nn.functional.binary_cross_entropy_with_logits(obj, obj_t, reduction="sum")
    n = max(npos, 1)
    return (5.0 * l_box + l_cls + l_obj) / n, npos


def batches(rng, samples, batch, w, h, zoom_in):
    order = rng.permutation(len(samples))
    for s in range(0, len(order) - batch + 1, batch):
        imgs, targets = [], []
        for j in order[s:s + batch]:
            img, b, c = data.augment(rng, *samples[j], w, h, zoom_in)
            imgs.append(img)
            targets.append((torch.from_numpy(b), torch.from_numpy(c)))
        yield torch.from_numpy(np.stack(imgs)), targets


def write_card(path, onnx_name, det, names, static, meta, score=0.3):
    card = {
        "name": f"semloc ISS detector {det.width}x{det.height}",
        "model": onnx_name,
        "source": "trained by semloc (training/iss_detector, `scripts/dev train-detector`) on "
                  "semloc synth renders; the weights are semloc's own",
        "decoder": "single-stage-rows",
        "input": {"width": det.width, "height": det.height, "resize": "stretch",
                  "interpolation": "area", "color": "bgr", "scale": 1.0 / 255.0, "mean": 0},
        "output": {"shape": [1, 5 + len(names), (det.width // net.STRIDE) *
                             (det.height // net.STRIDE)],
                   "objectness": True, "transposed": True},
        "score": score,
        "classes": names,
        "static": static,
        "training": meta,
    }
    with open(path + ".tmp", "w") as f:
        json.dump(card, f, indent=1)
        f.write("\n")
    os.replace(path + ".tmp", path)


def main():
    a = parse_args()
    torch.set_num_threads(a.threads)
    torch.manual_seed(a.seed)
    os.makedirs(a.work, exist_ok=True)
    log = open(os.path.join(a.work, "train.log"), "a")

    def say(msg):
        line = time.strftime("%H:%M:%S ") + msg
        print(line, flush=True)
        log.write(line + "\n")
        log.flush()

    seeds = [FIRST_TRAIN_SEED + k for k in range(a.seeds)]
    t0 = time.time()
    for s in seeds:
        data.render(a.semloc, os.path.join(a.work, f"synth_{s}"), s, a.frames, a.map_frames,
                    a.threads, a.walls)
    say(f"rendered seeds {seeds[0]}..{seeds[-1]} in {time.time() - t0:.0f} s")
    names, static = data.class_names(os.path.join(a.work, f"synth_{seeds[0]}"))
    samples = []
    for s in seeds:
        samples += data.load_dataset(os.path.join(a.work, f"synth_{s}"), names)
    say(f"{len(samples)} images, {sum(len(x[2]) for x in samples)} boxes, classes {names}")

    det = net.IssDetector(len(names), a.width, a.height)
    say(f"{net.parameter_count(det)} parameters, input {det.width}x{det.height}")
    opt = torch.optim.AdamW(det.parameters(), lr=a.lr, weight_decay=5e-4)
    steps_per_epoch = len(samples) // a.batch
    total = steps_per_epoch * a.epochs
    warm = max(1, min(200, total // 10))
    sched = torch.optim.lr_scheduler.LambdaLR(
        opt, lambda k: min(1.0, (k + 1) / warm) * 0.5 * (1 + np.cos(np.pi * min(k, total) / total)))
    ckpt = os.path.join(a.work, "checkpoint.pt")
    start = 0
    if os.path.exists(ckpt):
        st = torch.load(ckpt)
        det.load_state_dict(st["model"])
        opt.load_state_dict(st["opt"])
        sched.load_state_dict(st["sched"])
        start = st["epoch"]
        say(f"resumed after epoch {start}")
    for epoch in range(start, a.epochs):
        det.train()
        rng = np.random.default_rng([a.seed, epoch])
        torch.manual_seed(a.seed * 1000 + epoch)
        t, tot, k = time.time(), 0.0, 0
        for x, targets in batches(rng, samples, a.batch, det.width, det.height, a.zoom_in):
            loss, npos = loss_fn(det, det(x), targets)
            opt.zero_grad()
            loss.backward()
            torch.nn.utils.clip_grad_norm_(det.parameters(), 10.0)
            opt.step()
            sched.step()
            tot, k = tot + float(loss), k + 1
            if k % 20 == 0:
                say(f"epoch {epoch + 1} step {k}/{steps_per_epoch} loss {tot / k:.3f} "
                    f"({(time.time() - t) / k:.2f} s/step)")
        say(f"epoch {epoch + 1}/{a.epochs} loss {tot / max(k, 1):.3f} in {time.time() - t:.0f} s")
        torch.save({"model": det.state_dict(), "opt": opt.state_dict(),
                    "sched": sched.state_dict(), "epoch": epoch + 1}, ckpt + ".tmp")
        os.replace(ckpt + ".tmp", ckpt)

    tmp = a.out + ".tmp"
    net.export_onnx(det, tmp)
    os.replace(tmp, a.out)
    meta = {"train_seeds": [seeds[0], seeds[-1]], "frames": a.frames, "map_frames": a.map_frames,
            "images": len(samples), "walls": a.walls, "epochs": a.epochs, "batch": a.batch, "lr": a.lr,
            "seed": a.seed, "zoom_in": a.zoom_in, "parameters": net.parameter_count(det),
            "opset": 11}
    write_card(os.path.splitext(a.out)[0] + ".json", os.path.basename(a.out), det, names, static,
               meta, a.score)
    say(f"wrote {a.out} and its card in {time.time() - t0:.0f} s in all")


if __name__ == "__main__":
    main()
