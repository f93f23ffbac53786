#!/usr/bin/env python3
"""An X3D-M-shaped stand-in backbone for bench_extract: the architecture of pytorchvideo's x3d_m
(create_x3d with depth factor 2.2, width factor 2.0, bottleneck factor 2.25, SE ratio 0.0625,
Swish, BatchNorm), stem and stages only (blocks[0..4], 192 channels at s5) + global average
pooling, written out in plain PyTorch with RANDOM weights, traced like tools/export_x3d.py does.

Its features are meaningless; it exists so the benchmark measures what the real backbone costs on
this CPU without pytorchvideo or the Kinetics weights. Not run by CI. Its depthwise 3-D
convolutions are traced as 2-D ones (tools/depthwise2d.py), as tools/export_x3d.py does;
--depthwise 3d keeps torch's conv3d, to compare.

    /usr/bin/python3 bench/x3d_standin.py /tmp/x3d_standin.pt [--crop 224] [--depthwise 2d|3d]
"""
import argparse
import json
import os
import sys

import torch
from torch import nn

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
from depthwise2d import replace_depthwise  # noqa: E402


def round_width(width, multiplier, min_width=8, divisor=8):
    # pytorchvideo.layers.utils.round_width
    width *= multiplier
    width_out = max(min_width, int(width + divisor / 2) // divisor * divisor)
    if width_out < 0.9 * width:
        width_out += divisor
    return int(width_out)


class Swish(nn.Module):
    def forward(self, x):
        return x * torch.sigmoid(x)


class SE(nn.Module):
    def __init__(self, dim, reduced):
        super().__init__()
        self.fc1 = nn.Conv3d(dim, reduced, 1)
        self.fc2 = nn.Conv3d(reduced, dim, 1)

    def forward(self, x):
        s = x.mean(dim=(2, 3, 4), keepdim=True)
        return x * torch.sigmoid(self.fc2(torch.relu(self.fc1(s))))


class Bottleneck(nn.Module):
    def __init__(self, dim_in, dim_inner, dim_out, stride, se_ratio):
        super().__init__()
        self.a = nn.Sequential(nn.Conv3d(dim_in, dim_inner, 1, bias=False), nn.BatchNorm3d(dim_inner), nn.ReLU())
        layers = [nn.Conv3d(dim_inner, dim_inner, 3, stride=stride, padding=1, groups=dim_inner, bias=False),
                  nn.BatchNorm3d(dim_inner)]
        if se_ratio > 0:
            layers.append(SE(dim_inner, round_width(dim_inner, se_ratio)))
        layers.append(Swish())
        self.b = nn.Sequential(*layers)
        self.c = nn.Sequential(nn.Conv3d(dim_inner, dim_out, 1, bias=False), nn.BatchNorm3d(dim_out))

    def forward(self, x):
        return self.c(self.b(self.a(x)))


class ResBlock(nn.Module):
    def __init__(self, dim_in, dim_inner, dim_out, stride, se_ratio):
        super().__init__()
        self.shortcut = None
        if dim_in != dim_out or stride != (1, 1, 1):
            self.shortcut = nn.Sequential(nn.Conv3d(dim_in, dim_out, 1, stride=stride, bias=False), nn.BatchNorm3d(dim_out))
        self.branch = Bottleneck(dim_in, dim_inner, dim_out, stride, se_ratio)

    def forward(self, x):
        s = x if self.shortcut is None else self.shortcut(x)
        return torch.relu(s + self.branch(x))


def x3d_m_blocks():
    stem_out = round_width(12, 2.0)  # 24
    blocks = [nn.Sequential(
        nn.Conv3d(3, stem_out, (1, 3, 3), stride=(1, 2, 2), padding=(0, 1, 1), bias=False),
        nn.Conv3d(stem_out, stem_out, (5, 1, 1), padding=(2, 0, 0), groups=stem_out, bias=False),
        nn.BatchNorm3d(stem_out), nn.ReLU())]
    dims = [12, 24, 48, 96]
    depths = [int(-(-2.2 * d // 1)) for d in (1, 2, 5, 3)]  # ceil: 3, 5, 11, 7
    dim_in = stem_out
    for depth, d in zip(depths, dims):
        dim_out = round_width(d, 2.0)
        dim_inner = int(2.25 * dim_out)
        stage = [ResBlock(dim_in if i == 0 else dim_out, dim_inner, dim_out, (1, 2, 2) if i == 0 else (1, 1, 1),
                          0.0625 if (i + 1) % 2 else 0.0) for i in range(depth)]
        blocks.append(nn.Sequential(*stage))
        dim_in = dim_out
    return nn.ModuleList(blocks)


class Features(nn.Module):
    def __init__(self):
        super().__init__()
        self.blocks = x3d_m_blocks()

    def forward(self, x):
        for b in self.blocks:
            x = b(x)
        return x.mean(dim=(2, 3, 4))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out")
    ap.add_argument("--crop", type=int, default=224)
    ap.add_argument("--depthwise", choices=("2d", "3d"), default="2d")
    args = ap.parse_args()
    torch.manual_seed(0)
    net = Features().eval()
    params = sum(p.numel() for p in net.parameters())
    probe = torch.randn(2, 3, 16, args.crop, args.crop)
    with torch.no_grad():
        reference = net(probe)
        if args.depthwise == "2d":
            swapped = replace_depthwise(net)
            print(f"{swapped} depthwise convolutions as 2-D ones; features differ from conv3d's by "
                  f"{((net(probe) - reference).abs().max() / reference.abs().max()).item():.1e} relative")
        example = torch.zeros(1, 3, 16, args.crop, args.crop)
        traced = torch.jit.trace(net, example)
        y = traced(probe)
    assert tuple(y.shape) == (2, 192), y.shape
    assert ((y - reference).abs().max() / reference.abs().max()).item() < 1e-4
    tmp = args.out + ".partial"
    traced.save(tmp)
    os.replace(tmp, args.out)
    meta = {"schema": "xtas-backbone", "schema_version": 1, "model": "x3d_m-architecture-random-weights",
            "weights": "RANDOM (benchmark stand-in: features are meaningless)", "parameters": params,
            "depthwise": args.depthwise,
            "clip_length": 16, "output_dim": 192, "input": [1, 3, 16, args.crop, args.crop],
            "preprocessing": {"color": "rgb", "scale": 255, "mean": [0.45] * 3, "std": [0.225] * 3,
                              "short_side": 256 if args.crop <= 256 else args.crop, "crop": args.crop}}
    json_path = os.path.splitext(args.out)[0] + ".json"
    with open(json_path + ".partial", "w") as f:
        json.dump(meta, f, indent=2)
    os.replace(json_path + ".partial", json_path)
    print(f"{args.out}: X3D-M blocks[0..4] + mean, {params} parameters (random), output {tuple(y.shape)}")


if __name__ == "__main__":
    main()
