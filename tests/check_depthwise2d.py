#!/usr/bin/env python3
"""tools/depthwise2d.py against torch's conv3d, for test_featureextraction: every eligible kind of
depthwise Conv3d (strides, padding, dilation, bias, clips shorter than the kernel), the swapped
module traced at one batch size and run at others, and what is not eligible left alone. Prints one
line per case; exit 1 on the first mismatch."""
import os
import sys

import torch
from torch import nn

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
from depthwise2d import DepthwiseConv3dAs2d, TemporalDepthwiseConvAs2d, replace_depthwise  # noqa: E402

torch.set_num_threads(1)
torch.manual_seed(3)
failed = False


def check(name, conv, shape, swapped_type):
    global failed
    net = nn.Sequential(conv)
    with torch.no_grad():
        x = torch.randn(*shape)
        want = conv(x)
        n = replace_depthwise(net)
        ok = n == 1 and isinstance(net[0], swapped_type)
        traced = torch.jit.trace(net, x[:1])
        got = traced(x)  # traced at batch 1, run at the whole batch
        rel = ((got - want).abs().max() / want.abs().max()).item()
    ok = ok and got.shape == want.shape and rel < 1e-5
    print(f"{'ok' if ok else 'FAIL'} {name}: relative difference {rel:.1e}")
    failed |= not ok


C = 6
check("3x3x3, stride (1, 2, 2)", nn.Conv3d(C, C, 3, (1, 2, 2), 1, groups=C, bias=False), (3, C, 8, 11, 11), DepthwiseConv3dAs2d)
check("5x3x3, padding (2, 0, 1), dilation (1, 2, 1), bias", nn.Conv3d(C, C, (5, 3, 3), 1, (2, 0, 1), (1, 2, 1), groups=C),
      (2, C, 7, 9, 10), DepthwiseConv3dAs2d)
check("3x3x3, a clip of 1 frame", nn.Conv3d(C, C, 3, 1, 1, groups=C, bias=False), (2, C, 1, 6, 6), DepthwiseConv3dAs2d)
check("5x3x3, a clip of 2 frames", nn.Conv3d(C, C, (5, 3, 3), 1, (2, 1, 1), groups=C), (2, C, 2, 6, 6), DepthwiseConv3dAs2d)
check("1x3x3 (one temporal tap)", nn.Conv3d(C, C, (1, 3, 3), (1, 2, 2), (0, 1, 1), groups=C), (2, C, 4, 9, 9), DepthwiseConv3dAs2d)
check("temporal 5x1x1 (X3D's stem)", nn.Conv3d(C, C, (5, 1, 1), 1, (2, 0, 0), groups=C, bias=False), (2, C, 16, 7, 5),
      TemporalDepthwiseConvAs2d)
for name, conv in (("not depthwise", nn.Conv3d(C, 2 * C, 3, 1, 1, groups=C)),
                   ("temporal stride 2", nn.Conv3d(C, C, 3, 2, 1, groups=C)),
                   ("even temporal kernel", nn.Conv3d(C, C, (2, 3, 3), 1, (1, 1, 1), groups=C)),
                   ("temporal padding 0", nn.Conv3d(C, C, 3, 1, (0, 1, 1), groups=C)),
                   ("reflect padding", nn.Conv3d(C, C, 3, 1, 1, groups=C, padding_mode="reflect"))):
    net = nn.Sequential(conv)
    ok = replace_depthwise(net) == 0 and net[0] is conv
    print(f"{'ok' if ok else 'FAIL'} left alone: {name}")
    failed |= not ok
sys.exit(1 if failed else 0)
