"""The ISS detector: a small single-stage, anchor-free network (one head at stride 8).

The exported graph ends in semloc's "single-stage-rows" layout, transposed: [1, 5 + C, N] with
rows cx, cy, w, h (input pixels), objectness and C class scores (sigmoids), N = (H/8) * (W/8).
Only operators Debian 12's OpenCV 4.6 dnn reads (Conv (also dilated), BatchNormalization, Relu,
Resize nearest, Concat, Sigmoid, Exp, Add/Mul with constants of the full shape, Reshape).
"""

import copy

import torch
from torch import nn

STRIDE = 8


def conv(cin, cout, stride=1, dilation=1):
    return nn.Sequential(
        nn.Conv2d(cin, cout, 3, stride, dilation, dilation=dilation, bias=False),
        nn.BatchNorm2d(cout), nn.ReLU()
    )


class IssDetector(nn.Module):
    def __init__(self, num_classes, width=320, height=224):
        super().__init__()
        assert width % 32 == 0 and height % 32 == 0
        self.num_classes, self.width, self.height = num_classes, width, height
        self.s4 = nn.Sequential(conv(3, 16, 2), conv(16, 24, 2))
        self.s8 = nn.Sequential(conv(24, 48, 2), conv(48, 48))
        self.s16 = nn.Sequential(conv(48, 64, 2), conv(64, 64))
        # Two dilated convolutions at stride 32 widen the receptive field from about 220 to about
        # 600 input pixels, so that an object as large as the frame (a hatch seen from a metre)
        # is seen whole from its centre cell.
        self.s32 = nn.Sequential(conv(64, 96, 2), conv(96, 96), conv(96, 96, 1, 2),
                                 conv(96, 96, 1, 4))
        self.up = nn.Upsample(scale_factor=2, mode="nearest")
        self.n16 = conv(96 + 64, 64)
        self.n8 = conv(64 + 48, 48)
        self.ltrb = nn.Conv2d(48, 4, 1)  # log distances to the box sides, in strides
        self.obj = nn.Conv2d(48, 1, 1)
        self.cls = nn.Conv2d(48, num_classes, 1)
        nn.init.constant_(self.obj.bias, -4.0)
        nn.init.constant_(self.cls.bias, -2.0)
        nn.init.constant_(self.ltrb.bias, 0.5)
        gh, gw = height // STRIDE, width // STRIDE
        ys, xs = torch.meshgrid(torch.arange(gh), torch.arange(gw), indexing="ij")
        centres = torch.stack([(xs + 0.5) * STRIDE, (ys + 0.5) * STRIDE]).float()  # [2, gh, gw]
        self.register_buffer("centres", centres.unsqueeze(0))
        # [l, t, r, b] -> [(r - l) / 2, (b - t) / 2, l + r, t + b]: a fixed 1x1 convolution.
        m = torch.tensor([[-0.5, 0, 0.5, 0], [0, -0.5, 0, 0.5], [1, 0, 1, 0], [0, 1, 0, 1.0]])
        self.register_buffer("to_cxcywh", m.view(4, 4, 1, 1))
        offset = torch.zeros(1, 4, gh, gw)
        offset[:, :2] = centres
        self.register_buffer("offset", offset)

    def features(self, x):
        f8 = self.s8(self.s4(x))
        f16 = self.s16(f8)
        f32 = self.s32(f16)
        n16 = self.n16(torch.cat([self.up(f32), f16], 1))
        return self.n8(torch.cat([self.up(n16), f8], 1))

    def forward(self, x):
        """Training output: raw ltrb logits, objectness and class logits, [B, *, gh, gw]."""
        f = self.features(x)
        return self.ltrb(f), self.obj(f), self.cls(f)

    @staticmethod
    def distances(ltrb_logits):
        return torch.exp(ltrb_logits.clamp(max=6.0)) * STRIDE

    def boxes_xyxy(self, ltrb_logits):
        d = self.distances(ltrb_logits)
        c = self.centres
        return torch.cat([c - d[:, :2], c + d[:, 2:]], 1)  # [B, 4, gh, gw]


class Exported(nn.Module):
    """The inference graph: [1, 3, H, W] in [0, 1] -> [1, 5 + C, N]."""

    def __init__(self, det):
        super().__init__()
        self.det = det

    def forward(self, x):
        t, o, c = self.det(x)
        d = torch.exp(t) * STRIDE
        box = nn.functional.conv2d(d, self.det.to_cxcywh) + self.det.offset
        out = torch.cat([box, torch.sigmoid(o), torch.sigmoid(c)], 1)
        return out.reshape(1, 5 + self.det.num_classes, -1)


def parameter_count(model):
    return sum(p.numel() for p in model.parameters())


def export_onnx(det, path, opset=11):
    # A copy in eval mode: tracing a module left in training mode would update the batch-norm
    # statistics of the model being trained.
    ex = Exported(copy.deepcopy(det)).eval()
    dummy = torch.zeros(1, 3, det.height, det.width)
    with torch.no_grad():
        torch.onnx.export(ex, dummy, path, opset_version=opset, input_names=["image"],
                          output_names=["rows"], do_constant_folding=True)
