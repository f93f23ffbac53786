"""The three ways tools/export_x3d.py (and bench/x3d_standin.py) can write an X3D backbone as
TorchScript, all float32 and frozen (weights as constants, BatchNorm folded by torch where it can):
- frames (the default): the whole network with the frames in the batch, channels-last
  (tools/framesinbatch.py), scripted, so any batch and clip length runs;
- depthwise2d: the network's own modules with only the depthwise convolutions as 2-D ones
  (tools/depthwise2d.py), traced;
- conv3d: the network as it is, traced (torch's conv3d, slow on the CPU: README, Benchmarks).
"""
import torch

from depthwise2d import replace_depthwise
from framesinbatch import convert_x3d

LAYOUTS = ("frames", "depthwise2d", "conv3d")


def script_backbone(features, layout, example):
    """features: an eval-mode module with .blocks (X3D's blocks[0..4]) whose forward returns the mean
    over (T, H, W) of the last block; example: a clip batch to trace with. Changes features in
    place for depthwise2d; returns the frozen TorchScript module."""
    if layout not in LAYOUTS:
        raise ValueError(f"unknown layout {layout!r} (one of {', '.join(LAYOUTS)})")
    with torch.no_grad():
        if layout == "frames":
            module = torch.jit.script(convert_x3d(features.blocks))
        else:
            if layout == "depthwise2d":
                replace_depthwise(features)
            module = torch.jit.trace(features, example)
        return torch.jit.freeze(module.eval())
