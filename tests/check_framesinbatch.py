#!/usr/bin/env python3
"""tools/framesinbatch.py against the eager network, for test_featureextraction: the X3D-M
stand-in (pytorchvideo's module tree, BatchNorm with trained-looking statistics) converted,
scripted and frozen as tools/backbone_export.py does, run at other batch sizes and clip lengths
(also shorter than the temporal kernels); every layer's input and output in channels-last memory
(the layout the speed depends on); convolution biases, missing and non-affine norms; and layers it
does not know refused with the module's name.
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

    # Every layer takes and hands on channels-last frames: a planar (T, C, H, W) view would still
    # be right, only several times slower (what the stem's reshape once did). At crop 64, where no
    # stage is 1x1 (both layouts would look alike there).
    converted = convert_x3d(net.blocks)
    checked, planar = [0], []

    def layout(name):
        def hook(module, inputs, output):
            for what, t in [("input", inputs[0]), ("output", output)]:
                if t.dim() == 4:
                    checked[0] += 1
                    if not t.is_contiguous(memory_format=torch.channels_last):
                        planar.append(f"{name} {what}")
        return hook

    for name, module in converted.named_modules():
        if type(module).__name__ in ("Stem", "PointwiseConv", "DepthwiseConv", "ResBlock"):
            module.register_forward_hook(layout(name))
    converted(torch.randn(1, 3, 16, 64, 64))
    report(checked[0] > 200 and not planar, f"{checked[0]} layer inputs and outputs channels-last, planar: {planar or 'none'}")

    # What pytorchvideo's modules allow and this X3D does not use: convolutions with a bias, a
    # missing norm, a BatchNorm without affine parameters.
    variant = copy.deepcopy(net)
    b = variant.blocks[2].res_blocks[1].branch2
    b.conv_a = nn.Conv3d(b.conv_a.in_channels, b.conv_a.out_channels, 1, bias=True).eval()
    b.norm_a = None
    b.norm_c = nn.BatchNorm3d(b.conv_c.out_channels, affine=False).eval()
    b.norm_c.running_mean.uniform_(-0.2, 0.2)
    b.norm_c.running_var.uniform_(0.5, 2.0)
    x = torch.randn(2, 3, 16, 32, 32)
    want, got = variant(x), script_backbone(copy.deepcopy(variant), "frames", x[:1])(x)
    rel = ((got - want).abs().max() / want.abs().max()).item()
    report(rel < 1e-5, f"conv bias, no norm_a, non-affine norm_c: relative difference {rel:.1e}")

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
            "blocks.3.res_blocks.2.branch2.norm_c")
    refused(lambda m: m.blocks[1].res_blocks[1].branch2.norm_b[0].train(), "blocks.1.res_blocks.1.branch2.norm_b.0: in training mode: call .eval()")
    refused(lambda m: setattr(m.blocks[0].conv, "conv_xy_first", True), "blocks.0.conv")
    refused(lambda m: setattr(m.blocks[2].res_blocks[0], "branch_fusion", lambda x, y: x * y), "blocks.2.res_blocks.0")
    refused(lambda m: setattr(m.blocks[4], "res_blocks", None), "blocks.4")
sys.exit(1 if failed else 0)
