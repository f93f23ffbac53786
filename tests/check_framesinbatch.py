#!/usr/bin/env python3
"""tools/framesinbatch.py against the eager network, for test_featureextraction: the X3D-M
stand-in (pytorchvideo's module tree, BatchNorm with trained-looking statistics) converted,
scripted and frozen as tools/backbone_export.py does, run at other batch sizes and clip lengths
(also shorter than the temporal kernels); every layer's output in channels-last memory (the
layout the speed depends on); and layers it does not know refused with the module's name.
Prints one line per case; exit 1 on the first mismatch."""
import copy
import os
import sys

import torch
from torch import nn

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "tools"))
sys.path.insert(0, os.path.join(here, "..", "bench"))
from backbone_export import script_backbone  # noqa: E402
from framesinbatch import convert_x3d  # noqa: E402
import x3d_standin  # noqa: E402

torch.set_num_threads(1)
torch.manual_seed(5)
failed = False


def report(ok, text):
    global failed
    print(f"{'ok' if ok else 'FAIL'} {text}")
    failed |= not ok


net = x3d_standin.Features().eval()
x3d_standin.randomize_norms(net)
with torch.no_grad():
    exported = script_backbone(copy.deepcopy(net), "frames", torch.zeros(1, 3, 16, 32, 32))
    for shape in ((1, 3, 16, 32, 32), (3, 3, 16, 32, 32), (2, 3, 4, 40, 24), (2, 3, 2, 32, 32), (1, 3, 1, 32, 32)):
        x = torch.randn(*shape)
        want, got = net(x), exported(x)
        rel = ((got - want).abs().max() / want.abs().max()).item()
        report(got.shape == want.shape and rel < 1e-5, f"clips {tuple(shape)}: relative difference {rel:.1e}")

    # Every layer hands the next one channels-last frames: a planar (T, C, H, W) view would still
    # be right, only several times slower (what the stem's reshape once did).
    converted = convert_x3d(net.blocks)
    layouts = []
    converted.stem.register_forward_hook(lambda m, i, o: layouts.append(("stem", o.is_contiguous(memory_format=torch.channels_last))))
    for n, block in enumerate(converted.blocks):
        block.register_forward_hook(lambda m, i, o, n=n: layouts.append((f"block {n}", o.is_contiguous(memory_format=torch.channels_last))))
    converted(torch.randn(1, 3, 16, 32, 32))
    planar = [name for name, cl in layouts if not cl]
    report(len(layouts) == 27 and not planar, f"{len(layouts)} layer outputs channels-last, planar: {planar or 'none'}")

    # What the conversion does not know is refused, naming the module.
    def refused(change, expect):
        other = copy.deepcopy(net)
        change(other)
        try:
            convert_x3d(other.blocks)
            report(False, f"refused {expect}: converted anyway")
        except ValueError as e:
            report(expect in str(e), f"refused: {e}")

    refused(lambda m: setattr(m.blocks[1].res_blocks[0].branch2, "act_b", nn.ReLU()), "blocks.1.res_blocks.0.branch2.act_b")
    refused(lambda m: setattr(m.blocks[2].res_blocks[1].branch2, "conv_b",
                              nn.Conv3d(48 * 9 // 4, 48 * 9 // 4, 3, (2, 1, 1), 1, groups=48 * 9 // 4, bias=False)),
            "blocks.2.res_blocks.1.branch2.conv_b")
    refused(lambda m: setattr(m.blocks[0], "pool", nn.MaxPool3d(2)), "blocks.0")
    refused(lambda m: setattr(m.blocks[3].res_blocks[2].branch2, "norm_c", nn.BatchNorm3d(96, track_running_stats=False)),
            "blocks.3.res_blocks.2.branch2.conv_c")
    refused(lambda m: setattr(m.blocks[4], "res_blocks", None), "blocks.4")
sys.exit(1 if failed else 0)
