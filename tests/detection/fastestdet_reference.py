#!/usr/bin/python3
"""Independent reference of FastestDet's decoding (from the model's README), for the test
DetectCli.FastestDetMatchesPythonReference: python3-opencv runs the network, numpy decodes.

usage: fastestdet_reference.py MODEL.onnx IMAGE SCORE NMS_IOU
prints one JSON list of {"class": id, "score": s, "box": [x0, y0, x1, y1]} (image pixels),
after class-agnostic NMS."""
import json
import sys

import cv2
import numpy as np


def iou(a, b):
    iw = min(a[2], b[2]) - max(a[0], b[0])
    ih = min(a[3], b[3]) - max(a[1], b[1])
    if iw <= 0 or ih <= 0:
        return 0.0
    inter = iw * ih
    return inter / ((a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter)


def main():
    model, image, score_min, nms_iou = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
    img = cv2.imread(image, cv2.IMREAD_COLOR)
    h_img, w_img = img.shape[:2]
    x = cv2.resize(img, (352, 352), interpolation=cv2.INTER_AREA)  # BGR, stretched
    x = x.transpose(2, 0, 1)[np.newaxis].astype(np.float32) / 255.0
    net = cv2.dnn.readNetFromONNX(model)
    net.setInput(x)
    out = net.forward()[0]  # 85 x 22 x 22
    fm = out.transpose(1, 2, 0)  # H x W x 85
    gh, gw = fm.shape[:2]
    found = []
    for gy in range(gh):
        for gx in range(gw):
            d = fm[gy, gx]
            cls = int(np.argmax(d[5:]))
            score = float(d[0]) ** 0.6 * float(d[5 + cls]) ** 0.4
            if score < score_min:
                continue
            cx = (gx + np.tanh(d[1])) / gw
            cy = (gy + np.tanh(d[2])) / gh
            bw = 1 / (1 + np.exp(-d[3]))
            bh = 1 / (1 + np.exp(-d[4]))
            box = [(cx - bw / 2) * w_img, (cy - bh / 2) * h_img,
                   (cx + bw / 2) * w_img, (cy + bh / 2) * h_img]
            box = [float(np.clip(box[0], 0, w_img)), float(np.clip(box[1], 0, h_img)),
                   float(np.clip(box[2], 0, w_img)), float(np.clip(box[3], 0, h_img))]
            found.append({"class": cls, "score": score, "box": box})
    found.sort(key=lambda f: -f["score"])
    kept = []
    for f in found:
        if all(iou(f["box"], k["box"]) <= nms_iou for k in kept):
            kept.append(f)
    print(json.dumps(kept))


if __name__ == "__main__":
    main()
