"""The ops `xtas::...` that tools/framesinbatch.py's network calls, defined for Python with
reference implementations: what scripting, the export's checks and the tests run. xtas itself
registers the same schemas with its own kernels (core/ml/x3dops.cpp), so a backbone exported
with them loads in xtas and, in Python, wherever this module has been imported.

Importing this module defines the ops once per process.
"""
from typing import List

import torch
import torch.nn.functional as F

# The schemas core/ml/x3dops.cpp registers in xtas: the two must match.
SCHEMAS = {
    "depthwise3d": "depthwise3d(Tensor x, Tensor taps, Tensor bias, int frames, int[2] stride, int[2] padding, "
                   "bool relu_input, bool silu) -> Tensor",
    "depthwise3d_excite_silu": "depthwise3d_excite_silu(Tensor x, Tensor taps, Tensor bias, int frames, int[2] stride, "
                               "int[2] padding, bool relu_input, Tensor w1, Tensor b1, Tensor w2, Tensor b2) -> Tensor",
}


def depthwise3d_reference(x, taps, bias, frames: int, stride: List[int], padding: List[int], relu_input: bool, silu: bool):
    """A depthwise kt x kh x kw convolution of each clip of `frames` frames, x (B*T, C, H, W)
    channels-last, taps (kt, C, 1, kh, kw), bias (C): temporal stride 1 and zero padding kt // 2
    at each clip's ends; of relu(x) when relu_input, silu of the result when silu. One depthwise
    conv2d per temporal tap, the outer taps added into the frames they reach."""
    kt, c = taps.shape[0], taps.shape[1]
    pad = kt // 2
    x = x.contiguous(memory_format=torch.channels_last)
    if relu_input:
        x = torch.relu(x)
    out = F.conv2d(x, taps[pad], bias, stride, padding, 1, c).contiguous(memory_format=torch.channels_last)
    h, w = x.shape[2], x.shape[3]
    ho, wo = out.shape[2], out.shape[3]
    clips = x.permute(0, 2, 3, 1).reshape(-1, frames, h, w, c)
    into = out.permute(0, 2, 3, 1).view(-1, frames, ho, wo, c)  # a view: the taps add into out
    for k in range(kt):
        d = k - pad  # output frame s reads input frame s + d
        if d != 0 and abs(d) < frames:
            lo, hi = max(0, -d), min(frames, frames - d)
            src = clips[:, lo + d:hi + d].reshape(-1, h, w, c).permute(0, 3, 1, 2)
            y = F.conv2d(src, taps[k], None, stride, padding, 1, c)
            into[:, lo:hi].add_(y.permute(0, 2, 3, 1).reshape(-1, hi - lo, ho, wo, c))
    return F.silu(out) if silu else out


def depthwise3d_excite_silu_reference(x, taps, bias, frames: int, stride: List[int], padding: List[int], relu_input: bool,
                                      w1, b1, w2, b2):
    """depthwise3d (without its Swish), then squeeze-excitation and Swish: silu(y * s), s =
    sigmoid(w2 relu(w1 m + b1) + b2), m the mean of each clip of y over (T, H, W)."""
    y = depthwise3d_reference(x, taps, bias, frames, stride, padding, relu_input, False)
    c, h, w = y.shape[1], y.shape[2], y.shape[3]
    clips = y.permute(0, 2, 3, 1).reshape(-1, frames * h * w, c)
    s = torch.sigmoid(F.linear(torch.relu(F.linear(clips.mean(1), w1, b1)), w2, b2))
    z = (clips * s.unsqueeze(1)).view(-1, h, w, c).permute(0, 3, 1, 2)
    return F.silu(z).contiguous(memory_format=torch.channels_last)


REFERENCES = {"depthwise3d": depthwise3d_reference, "depthwise3d_excite_silu": depthwise3d_excite_silu_reference}


def _define():
    if hasattr(torch.ops, "xtas") and hasattr(torch.ops.xtas, "depthwise3d"):
        return None  # already defined in this process (by this module or by a loaded xtas library)
    lib = torch.library.Library("xtas", "DEF")
    for name, schema in SCHEMAS.items():
        lib.define(schema)
        lib.impl(name, REFERENCES[name], "CompositeExplicitAutograd")  # any device
    return lib


_LIBRARY = _define()  # kept: the definitions last as long as the Library object
