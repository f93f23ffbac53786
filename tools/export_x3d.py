#!/usr/bin/env python3
"""Export the frozen X3D-M feature backbone for `xtas extract` (run once; not run by CI).

Loads pytorchvideo's x3d_m pretrained on Kinetics-400, keeps blocks[0..4] (stem + the four
stages, "s5", 192 channels), appends a global average pool over (T, H, W), writes it in eval mode
as frozen TorchScript, checked against the eager network on a (2, 3, 16, CROP, CROP) probe, with a
JSON beside it (same name, .json) recording the output size and the preprocessing that `xtas
extract` reads back:

    pip install torch pytorchvideo            # on any machine with Python and internet access
    python3 tools/export_x3d.py --out x3d_m.pt  # copy the whole tools/ folder: it imports its neighbours
    # -> x3d_m.pt and x3d_m.json; copy both to the machine running xtas:
    xtas extract --backbone x3d_m.pt --data DATASET

Without internet on that machine, download the weights first
(https://dl.fbaipublicfiles.com/pytorchvideo/model_zoo/kinetics/X3D_M.pyth) and pass
--weights X3D_M.pyth. The xtas programs themselves never download anything.

--layout (backbone_export.py): frames, the default, rewrites the whole network with the frames in
the batch in channels-last memory, its depthwise convolutions as xtas's own ops (framesinbatch.py,
x3d_ops.py; on the project's machine the X3D-M stand-in ran 2.7x faster than depthwise2d, README,
feature extraction). Such a file loads in xtas, and in Python after `import x3d_ops`. depthwise2d
keeps pytorchvideo's modules and swaps only the depthwise convolutions for 2-D ones
(depthwise2d.py); conv3d keeps torch's conv3d. Both load anywhere TorchScript does. All three
give the same features within float32 rounding.
"""
import argparse
import json
import os
import sys

import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from backbone_export import LAYOUTS, script_backbone  # noqa: E402

MEAN = [0.45, 0.45, 0.45]
STD = [0.225, 0.225, 0.225]


class X3DFeatures(torch.nn.Module):
    """blocks[0..4] of an X3D network followed by the mean over (T, H, W): (B, 3, T, H, W) -> (B, 192)."""

    def __init__(self, net):
        super().__init__()
        self.blocks = torch.nn.ModuleList(list(net.blocks)[:5])

    def forward(self, x):
        for block in self.blocks:
            x = block(x)
        return x.mean(dim=(2, 3, 4))


def load_x3d_m(weights):
    try:
        from pytorchvideo.models.hub import x3d_m
    except ImportError:
        sys.exit("export_x3d.py: pytorchvideo is not installed (pip install pytorchvideo)")
    if weights is None:
        return x3d_m(pretrained=True)  # downloads X3D_M.pyth into torch's hub cache
    net = x3d_m(pretrained=False)
    checkpoint = torch.load(weights, map_location="cpu")
    state = checkpoint.get("model_state", checkpoint) if isinstance(checkpoint, dict) else checkpoint
    net.load_state_dict(state, strict=True)
    return net


def write_atomically(path, write):
    partial = path + ".partial"
    write(partial)
    os.replace(partial, path)


def main():
    ap = argparse.ArgumentParser(description="Export X3D-M blocks[0..4] + global average pooling to TorchScript for xtas extract.")
    ap.add_argument("--out", default="x3d_m.pt", help="TorchScript file to write (default x3d_m.pt); the JSON goes beside it")
    ap.add_argument("--crop", type=int, default=224, help="spatial size traced and recorded (224, or 256 as docs/method.md allows)")
    ap.add_argument("--short-side", type=int, default=256, help="short side before the centre crop, recorded in the JSON (256)")
    ap.add_argument("--weights", help="a local X3D_M.pyth instead of downloading it")
    ap.add_argument("--layout", choices=LAYOUTS, default="frames",
                    help="frames (the whole network with the frames in the batch, fastest on the CPU), "
                         "depthwise2d (only the depthwise convolutions as 2-D ones) or conv3d (torch's conv3d)")
    args = ap.parse_args()
    if args.short_side < args.crop:
        sys.exit(f"export_x3d.py: --short-side {args.short_side} is smaller than --crop {args.crop}")

    net = load_x3d_m(args.weights).eval()
    features = X3DFeatures(net).eval()
    for p in features.parameters():
        p.requires_grad_(False)
    example = torch.zeros(1, 3, 16, args.crop, args.crop)
    probe = torch.randn(2, 3, 16, args.crop, args.crop)
    with torch.no_grad():
        # The eager network as pytorchvideo builds it: what the exported module must equal, also
        # for another batch size than the one a traced layout was traced with.
        eager = features(probe)
        try:
            exported = script_backbone(features, args.layout, example)
        except ValueError as e:
            sys.exit(f"export_x3d.py: --layout {args.layout}: {e}")
        script = exported(probe)
    if tuple(script.shape) != (2, 192):
        sys.exit(f"export_x3d.py: the exported backbone returns {tuple(script.shape)}, expected (2, 192)")
    diff = (eager - script).abs().max().item()
    if diff > 1e-4:
        sys.exit(f"export_x3d.py: exported and eager outputs differ by {diff}")
    print(f"{args.layout} export: features differ from the eager network's by {diff:.1e} (largest magnitude {eager.abs().max().item():.3g})")

    import pytorchvideo
    meta = {
        "schema": "xtas-backbone",
        "schema_version": 1,
        "model": "x3d_m",
        "weights": args.weights or "pytorchvideo hub x3d_m(pretrained=True), Kinetics-400",
        "layers": "blocks[0..4] (s5) + mean over (T, H, W)",
        "layout": args.layout,
        "input": [1, 3, 16, args.crop, args.crop],
        "clip_length": 16,
        "output_dim": 192,
        "preprocessing": {"color": "rgb", "scale": 255, "mean": MEAN, "std": STD,
                          "short_side": args.short_side, "crop": args.crop},
        # The model zoo samples its 16 frames with stride 5; the paper (and xtas's default) uses 1.
        "zoo_sampling_stride": 5,
        "exported_with": {"torch": torch.__version__, "pytorchvideo": getattr(pytorchvideo, "__version__", "unknown")},
    }
    write_atomically(args.out, exported.save)
    json_path = os.path.splitext(args.out)[0] + ".json"

    def write_json(path):
        with open(path, "w") as f:
            json.dump(meta, f, indent=2)
            f.write("\n")

    write_atomically(json_path, write_json)
    print(f"{args.out}: X3D-M blocks[0..4] + mean, output (B, 192); {json_path}: preprocessing "
          f"(short side {args.short_side}, crop {args.crop}, mean {MEAN[0]}, std {STD[0]})")


if __name__ == "__main__":
    main()
