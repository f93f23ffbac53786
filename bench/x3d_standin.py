#!/usr/bin/env python3
"""An X3D-M-shaped stand-in backbone for bench_extract: the architecture of pytorchvideo's x3d_m
(create_x3d with depth factor 2.2, width factor 2.0, bottleneck factor 2.25, SE ratio 0.0625,
Swish, BatchNorm), stem and stages only (blocks[0..4], 192 channels at s5) + global average
pooling, written out in plain PyTorch with pytorchvideo's module tree and RANDOM weights, and
exported the way tools/export_x3d.py exports the real one (tools/backbone_export.py).

Its features are meaningless; it exists so the benchmark measures what the real backbone costs on
this CPU without pytorchvideo or the Kinetics weights, and so test_featureextraction can check the
export's layouts against each other (at crop 32). --layout picks one: frames (the default, the
whole network with the frames in the batch), depthwise2d or conv3d, to compare.

    /usr/bin/python3 bench/x3d_standin.py /tmp/x3d_standin.pt [--crop 224] [--layout frames|depthwise2d|conv3d]
"""
import argparse
import json
import os
import sys

import torch
from torch import nn

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
from backbone_export import LAYOUTS, script_backbone  # noqa: E402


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


# The module tree below is pytorchvideo's (names, nesting, forward), so tools/framesinbatch.py
# converts this stand-in exactly as it converts the real x3d_m.
class SqueezeExcitation(nn.Module):  # fvcore.nn.squeeze_excitation, 3-D
    def __init__(self, dim, reduced):
        super().__init__()
        self.block = nn.Sequential(nn.Conv3d(dim, reduced, 1), nn.ReLU(), nn.Conv3d(reduced, dim, 1), nn.Sigmoid())

    def forward(self, x):
        return x * self.block(x.mean(dim=(2, 3, 4), keepdim=True))


class BottleneckBlock(nn.Module):  # pytorchvideo.models.resnet, as create_x3d_bottleneck_block fills it
    def __init__(self, dim_in, dim_inner, dim_out, stride, se_ratio):
        super().__init__()
        self.conv_a = nn.Conv3d(dim_in, dim_inner, 1, bias=False)
        self.norm_a = nn.BatchNorm3d(dim_inner)
        self.act_a = nn.ReLU()
        self.conv_b = nn.Conv3d(dim_inner, dim_inner, 3, stride=stride, padding=1, groups=dim_inner, bias=False)
        self.norm_b = nn.Sequential(nn.BatchNorm3d(dim_inner),
                                    SqueezeExcitation(dim_inner, round_width(dim_inner, se_ratio)) if se_ratio > 0 else nn.Identity())
        self.act_b = Swish()
        self.conv_c = nn.Conv3d(dim_inner, dim_out, 1, bias=False)
        self.norm_c = nn.BatchNorm3d(dim_out)

    def forward(self, x):
        for name in ("conv_a", "norm_a", "act_a", "conv_b", "norm_b", "act_b", "conv_c", "norm_c"):
            layer = getattr(self, name)
            if layer is not None:  # as pytorchvideo: a layer set to None is skipped
                x = layer(x)
        return x


class ResBlock(nn.Module):  # pytorchvideo.models.resnet, as create_x3d_res_block fills it
    def __init__(self, dim_in, dim_inner, dim_out, stride, se_ratio):
        super().__init__()
        self.branch1_conv = (nn.Conv3d(dim_in, dim_out, 1, stride=stride, bias=False)
                             if dim_in != dim_out or stride != (1, 1, 1) else None)
        self.branch1_norm = nn.BatchNorm3d(dim_out) if dim_in != dim_out else None  # none for a stride-only shortcut
        self.branch2 = BottleneckBlock(dim_in, dim_inner, dim_out, stride, se_ratio)
        self.activation = nn.ReLU()
        self.branch_fusion = lambda x, y: x + y

    def forward(self, x):
        if self.branch1_conv is None:
            x = self.branch_fusion(x, self.branch2(x))
        else:
            shortcut = self.branch1_conv(x)
            if self.branch1_norm is not None:
                shortcut = self.branch1_norm(shortcut)
            x = self.branch_fusion(shortcut, self.branch2(x))
        return self.activation(x)


class ResStage(nn.Module):
    def __init__(self, res_blocks):
        super().__init__()
        self.res_blocks = nn.ModuleList(res_blocks)

    def forward(self, x):
        for block in self.res_blocks:
            x = block(x)
        return x


class Conv2plus1d(nn.Module):  # pytorchvideo.layers.convolutions; X3D puts the spatial conv in conv_t
    def __init__(self, conv_t, conv_xy):
        super().__init__()
        self.conv_t, self.norm, self.activation, self.conv_xy = conv_t, None, None, conv_xy
        self.conv_xy_first = False

    def forward(self, x):
        return self.conv_t(self.conv_xy(x)) if self.conv_xy_first else self.conv_xy(self.conv_t(x))


class ResNetBasicStem(nn.Module):  # pytorchvideo.models.stem, as create_x3d_stem fills it
    def __init__(self, dim_out):
        super().__init__()
        self.conv = Conv2plus1d(nn.Conv3d(3, dim_out, (1, 3, 3), stride=(1, 2, 2), padding=(0, 1, 1), bias=False),
                                nn.Conv3d(dim_out, dim_out, (5, 1, 1), padding=(2, 0, 0), groups=dim_out, bias=False))
        self.norm = nn.BatchNorm3d(dim_out)
        self.activation = nn.ReLU()
        self.pool = None

    def forward(self, x):
        return self.activation(self.norm(self.conv(x)))


def x3d_m_blocks():
    stem_out = round_width(12, 2.0)  # 24
    blocks = [ResNetBasicStem(stem_out)]
    dims = [12, 24, 48, 96]
    depths = [int(-(-2.2 * d // 1)) for d in (1, 2, 5, 3)]  # ceil: 3, 5, 11, 7
    dim_in = stem_out
    for depth, d in zip(depths, dims):
        dim_out = round_width(d, 2.0)
        dim_inner = int(2.25 * dim_out)
        blocks.append(ResStage([ResBlock(dim_in if i == 0 else dim_out, dim_inner, dim_out, (1, 2, 2) if i == 0 else (1, 1, 1),
                                         0.0625 if (i + 1) % 2 else 0.0) for i in range(depth)]))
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


def randomize_norms(net):
    # Trained statistics rather than BatchNorm's identity defaults, so folding them is exercised.
    g = torch.Generator().manual_seed(1)
    for m in net.modules():
        if isinstance(m, nn.BatchNorm3d):
            n = m.num_features
            m.running_mean.copy_(torch.rand(n, generator=g) * 0.2 - 0.1)
            m.running_var.copy_(torch.rand(n, generator=g) + 0.5)
            m.weight.data.copy_(torch.rand(n, generator=g) + 0.5)
            m.bias.data.copy_(torch.rand(n, generator=g) * 0.2 - 0.1)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out")
    ap.add_argument("--crop", type=int, default=224)
    ap.add_argument("--layout", choices=LAYOUTS, default="frames",
                    help="frames (the default), depthwise2d or conv3d: tools/backbone_export.py")
    args = ap.parse_args()
    torch.manual_seed(0)
    net = Features().eval()
    randomize_norms(net)
    params = sum(p.numel() for p in net.parameters())
    probe = torch.randn(2, 3, 16, args.crop, args.crop)
    with torch.no_grad():
        reference = net(probe)
        scripted = script_backbone(net, args.layout, torch.zeros(1, 3, 16, args.crop, args.crop))
        y = scripted(probe)
    assert tuple(y.shape) == (2, 192), y.shape
    rel = ((y - reference).abs().max() / reference.abs().max()).item()
    assert rel < 1e-4, rel
    print(f"{args.layout} export: features differ from the eager network's by {rel:.1e} relative")
    tmp = args.out + ".partial"
    scripted.save(tmp)
    os.replace(tmp, args.out)
    meta = {"schema": "xtas-backbone", "schema_version": 1, "model": "x3d_m-architecture-random-weights",
            "weights": "RANDOM (benchmark stand-in: features are meaningless)", "parameters": params,
            "layout": args.layout,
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
