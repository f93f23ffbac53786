"""X3D with the frames in the batch: the whole backbone as 2-D operations on channels-last memory.

Why: LibTorch 1.13's oneDNN has no fast 3-D depthwise convolution (README, Benchmarks), and
swapping only the depthwise convolutions for 2-D ones (tools/depthwise2d.py) leaves a layout copy
in and out of each of them, a BatchNorm after every convolution and Swish as two passes. Here every
tensor between two layers is (B*T, C, H, W) in channels-last memory, so nothing is copied between
layers:
- a 1x1x1 convolution is a 1x1 conv2d, with its BatchNorm folded into weight and bias;
- a depthwise kt x kh x kw convolution is one op, xtas::depthwise3d, zero padding at the clip's
  ends, BatchNorm folded, with the ReLU before it and the Swish after it, and X3D's
  squeeze-and-excitation (which averages over (T, H, W) of each clip) between the two where the
  block has one (xtas::depthwise3d_excite_silu);
- X3D's stem: its (1, 3, 3) convolution is a 3x3 conv2d per frame, its depthwise (5, 1, 1) one a
  (5, 1) depthwise conv2d over the (B, C, T, H*W) view, BatchNorm folded;
- the residual sum and its ReLU are one pass (aten::_add_relu_).
The xtas:: ops run xtas's own kernels (core/ml/x3dops.cpp: one pass over memory, two with the
excitation, where torch's operations make one pass per step; README, Benchmarks); tools/x3d_ops.py
defines them for Python with reference implementations, for the export's checks.
Float32 throughout: the arithmetic is the network's, only the summation order differs (and the
folded BatchNorm rounds once instead of twice).

convert_x3d(blocks) takes blocks[0..4] of an X3D network as pytorchvideo builds it (create_x3d:
ResNetBasicStem of Conv2plus1d + BatchNorm3d + ReLU; ResStage of ResBlock / BottleneckBlock with
fvcore's SqueezeExcitation and Swish) and returns a scriptable module (B, 3, T, H, W) -> (B, C),
the mean over (T, H, W) of the last block. Anything else raises ValueError naming the module.
"""
from typing import List

import torch
import torch.nn.functional as F
from torch import nn

import x3d_ops  # noqa: F401 - defines torch.ops.xtas


# Weights are stored channels-last: conv2d then returns channels-last output even for an input that
# is not, so one stray layout cannot spread through the network.
CHANNELS_LAST = torch.channels_last


def _need(ok, where, what, hint="not an X3D layer this conversion knows (use --layout depthwise2d)"):
    if not ok:
        raise ValueError(f"{where}: {what}: {hint}")


def _conv3d(conv, where):
    _need(isinstance(conv, nn.Conv3d), where, f"expected a Conv3d, found {type(conv).__name__}")
    _need(conv.padding_mode == "zeros" and isinstance(conv.padding, tuple), where, "padding must be explicit zeros")
    return conv


def _fold(conv, norm, where):
    """The convolution's weight and bias with an eval-mode BatchNorm3d after it (at `where`) folded
    in; without a norm, copies of the convolution's own."""
    w = conv.weight.detach().clone()
    b = torch.zeros(w.shape[0]) if conv.bias is None else conv.bias.detach().clone()
    if norm is None:
        return w, b
    _need(isinstance(norm, nn.BatchNorm3d) and norm.track_running_stats and norm.running_mean is not None,
          where, "expected a BatchNorm3d with running statistics")
    _need(not norm.training, where, "in training mode", "call .eval() first: folding uses the running statistics")
    scale = torch.rsqrt(norm.running_var.detach() + norm.eps)
    if norm.affine:
        scale = scale * norm.weight.detach()
    shift = -norm.running_mean.detach() * scale
    if norm.affine:
        shift = shift + norm.bias.detach()
    return w * scale.view(-1, 1, 1, 1, 1), b * scale + shift


def _is_relu(m):
    return isinstance(m, nn.ReLU)


def _computes(module, want):
    """Whether module(x) equals want(x) on a random probe: how Swish (pytorchvideo's own class) and
    the branch fusion (a lambda) are recognised."""
    x = torch.randn(64, generator=torch.Generator().manual_seed(0))  # not the caller's random stream
    try:
        return torch.allclose(module(x), want(x), rtol=1e-5, atol=1e-6)
    except Exception:  # noqa: BLE001 - anything that cannot even run on a tensor is not it
        return False


class PointwiseConv(nn.Module):
    """A 1x1x1 Conv3d (spatial stride allowed) + BatchNorm as a 1x1 conv2d over the frames."""

    def __init__(self, conv, norm, where, norm_where):
        super().__init__()
        _conv3d(conv, where)
        _need(conv.kernel_size == (1, 1, 1) and conv.groups == 1 and conv.stride[0] == 1 and conv.padding == (0, 0, 0),
              where, "expected a 1x1x1 convolution with temporal stride 1")
        w, b = _fold(conv, norm, norm_where)
        self.register_buffer("weight", w.view(w.shape[0], w.shape[1], 1, 1).contiguous(memory_format=CHANNELS_LAST))
        self.register_buffer("bias", b)
        self.stride = (conv.stride[1], conv.stride[2])

    def forward(self, x):
        return F.conv2d(x, self.weight, self.bias, self.stride)


class DepthwiseConv(nn.Module):
    """A depthwise kt x kh x kw Conv3d (temporal stride 1, padding kt // 2, dilation 1) + BatchNorm
    over (B*T, C, H, W) channels-last frames, of relu(x) (the ReLU before it), then the Swish after
    it, with fvcore's SqueezeExcitation between the two where `se` is one (3-D: channel weights
    from each clip's mean over (T, H, W)): xtas::depthwise3d or xtas::depthwise3d_excite_silu
    (tools/x3d_ops.py), one pass over memory in xtas, or two with the excitation."""

    def __init__(self, conv, norm, se, where, norm_where, se_where):
        super().__init__()
        _conv3d(conv, where)
        kt = conv.kernel_size[0]
        _need(conv.groups == conv.in_channels == conv.out_channels and kt % 2 == 1 and conv.stride[0] == 1
              and conv.dilation == (1, 1, 1) and conv.padding[0] == kt // 2, where,
              "expected a depthwise convolution with an odd temporal kernel, temporal stride 1, padding kt // 2 and dilation 1")
        w, b = _fold(conv, norm, norm_where)  # (C, 1, kt, kh, kw)
        self.register_buffer("taps", w.permute(2, 0, 1, 3, 4).contiguous())  # (kt, C, 1, kh, kw)
        self.register_buffer("bias", b)
        self.stride = [conv.stride[1], conv.stride[2]]
        self.padding = [conv.padding[1], conv.padding[2]]
        self.excite = se is not None
        if se is None:  # placeholders TorchScript can type; never used
            se_weights = [torch.zeros(0, 0), torch.zeros(0), torch.zeros(0, 0), torch.zeros(0)]
        else:
            block = getattr(se, "block", None)
            _need(isinstance(block, nn.Sequential) and len(block) == 4 and _is_relu(block[1])
                  and isinstance(block[3], nn.Sigmoid), se_where, "expected SqueezeExcitation(conv, ReLU, conv, Sigmoid)")
            fc1, fc2 = _conv3d(block[0], se_where + ".block.0"), _conv3d(block[2], se_where + ".block.2")
            _need(fc1.kernel_size == (1, 1, 1) and fc2.kernel_size == (1, 1, 1) and fc1.bias is not None
                  and fc2.bias is not None, se_where, "expected 1x1x1 convolutions with bias")
            se_weights = [fc1.weight.detach().flatten(1).clone(), fc1.bias.detach().clone(),
                          fc2.weight.detach().flatten(1).clone(), fc2.bias.detach().clone()]
        for name, value in zip(("w1", "b1", "w2", "b2"), se_weights):
            self.register_buffer(name, value)

    def forward(self, x, t: int):
        if self.excite:
            return torch.ops.xtas.depthwise3d_excite_silu(x, self.taps, self.bias, t, self.stride, self.padding, True,
                                                          self.w1, self.b1, self.w2, self.b2)
        return torch.ops.xtas.depthwise3d(x, self.taps, self.bias, t, self.stride, self.padding, True, True)


class ResBlock(nn.Module):
    """pytorchvideo's ResBlock around an X3D BottleneckBlock: conv_a, BN, ReLU, depthwise conv_b,
    BN, SE (or none), Swish, conv_c, BN; plus the shortcut; ReLU."""

    def __init__(self, block, where):
        super().__init__()
        _need(all(hasattr(block, a) for a in ("branch1_conv", "branch1_norm", "branch2", "activation")), where,
              "expected pytorchvideo's ResBlock")
        fusion = getattr(block, "branch_fusion", None)
        if fusion is not None:
            y = torch.linspace(-3.0, 3.0, 64)
            _need(_computes(lambda x: fusion(x, y), lambda x: x + y), where, "branch_fusion is not an addition")
        _need(_is_relu(block.activation), where, "expected a ReLU after the addition")
        if block.branch1_conv is None:
            _need(block.branch1_norm is None, where, "a shortcut norm without a shortcut convolution")
            self.shortcut = nn.Identity()
        else:
            self.shortcut = PointwiseConv(block.branch1_conv, block.branch1_norm, where + ".branch1_conv", where + ".branch1_norm")
        b = block.branch2
        b2 = where + ".branch2"
        _need(all(hasattr(b, a) for a in ("conv_a", "norm_a", "act_a", "conv_b", "norm_b", "act_b", "conv_c", "norm_c")),
              b2, "expected pytorchvideo's BottleneckBlock")
        _need(_is_relu(b.act_a), b2 + ".act_a", "expected ReLU")
        _need(_computes(b.act_b, lambda x: x * torch.sigmoid(x)), b2 + ".act_b", "expected Swish")
        self.conv_a = PointwiseConv(b.conv_a, b.norm_a, b2 + ".conv_a", b2 + ".norm_a")
        norm_b, se, norm_b_where = b.norm_b, None, b2 + ".norm_b"
        if isinstance(norm_b, nn.Sequential):  # X3D: Sequential(BatchNorm3d, SqueezeExcitation or Identity)
            _need(len(norm_b) == 2, b2 + ".norm_b", "expected (BatchNorm3d, SE or Identity)")
            norm_b, se, norm_b_where = norm_b[0], norm_b[1], b2 + ".norm_b.0"
        # conv_a's ReLU is applied as conv_b reads, the SE and Swish as it writes.
        self.conv_b = DepthwiseConv(b.conv_b, norm_b, None if isinstance(se, nn.Identity) else se, b2 + ".conv_b",
                                    norm_b_where, b2 + ".norm_b.1")
        self.conv_c = PointwiseConv(b.conv_c, b.norm_c, b2 + ".conv_c", b2 + ".norm_c")

    def forward(self, x, t: int):
        shortcut = self.shortcut(x)
        y = self.conv_b(self.conv_a(x), t)
        return torch.ops.aten._add_relu_(self.conv_c(y), shortcut)  # one pass for the sum and its ReLU


class Stem(nn.Module):
    """X3D's ResNetBasicStem: Conv2plus1d (its conv_t is the spatial (1, kh, kw) convolution, its
    conv_xy the depthwise temporal (kt, 1, 1) one, as pytorchvideo names them), BatchNorm, ReLU."""

    def __init__(self, stem, where):
        super().__init__()
        conv = getattr(stem, "conv", None)
        _need(conv is not None and hasattr(conv, "conv_t") and hasattr(conv, "conv_xy"), where,
              "expected ResNetBasicStem(Conv2plus1d)")
        _need(getattr(conv, "norm", None) is None and getattr(conv, "activation", None) is None,
              where + ".conv", "expected no norm or activation between the two convolutions")
        _need(not getattr(conv, "conv_xy_first", False), where + ".conv", "expected conv_t (spatial) before conv_xy (temporal)")
        _need(getattr(stem, "pool", None) is None and _is_relu(stem.activation), where, "expected ReLU and no pooling")
        spatial = _conv3d(conv.conv_t, where + ".conv.conv_t")
        _need(spatial.kernel_size[0] == 1 and spatial.stride[0] == 1 and spatial.padding[0] == 0 and spatial.groups == 1,
              where + ".conv.conv_t", "expected a (1, kh, kw) convolution")
        temporal = _conv3d(conv.conv_xy, where + ".conv.conv_xy")
        kt = temporal.kernel_size[0]
        _need(temporal.groups == temporal.in_channels == temporal.out_channels == spatial.out_channels
              and temporal.kernel_size[1:] == (1, 1) and kt % 2 == 1 and temporal.stride == (1, 1, 1)
              and temporal.dilation == (1, 1, 1) and temporal.padding == (kt // 2, 0, 0),
              where + ".conv.conv_xy", "expected a depthwise (kt, 1, 1) convolution, stride 1, padding kt // 2")
        ws, bs = _fold(spatial, None, where)  # no norm: the weight and bias as they are
        self.register_buffer("spatial_weight", ws[:, :, 0].contiguous(memory_format=CHANNELS_LAST))
        self.register_buffer("spatial_bias", bs)
        wt, bt = _fold(temporal, stem.norm, where + ".norm")
        self.register_buffer("temporal_weight", wt.view(wt.shape[0], 1, kt, 1).contiguous())
        self.register_buffer("temporal_bias", bt)
        self.channels = spatial.out_channels
        self.pad_t = kt // 2
        self.stride = (spatial.stride[1], spatial.stride[2])
        self.padding = (spatial.padding[1], spatial.padding[2])
        self.dilation = (spatial.dilation[1], spatial.dilation[2])

    def forward(self, x):  # (B, 3, T, H, W) -> (B*T, C, H', W') channels-last
        cin, t, h, w = x.shape[1], x.shape[2], x.shape[3], x.shape[4]
        # An explicit copy: reshape alone would keep the (T, C, H, W) planes as a view.
        frames = x.permute(0, 2, 3, 4, 1).contiguous().view(-1, h, w, cin).permute(0, 3, 1, 2)
        y = F.conv2d(frames, self.spatial_weight, self.spatial_bias, self.stride, self.padding, self.dilation)
        c, ho, wo = self.channels, y.shape[2], y.shape[3]
        series = y.permute(0, 2, 3, 1).reshape(-1, t, ho * wo, c).permute(0, 3, 1, 2)  # (B, C, T, H'W')
        z = F.conv2d(series, self.temporal_weight, self.temporal_bias, 1, (self.pad_t, 0), 1, c)
        out = z.permute(0, 2, 3, 1).reshape(-1, ho, wo, c).permute(0, 3, 1, 2)
        return torch.relu_(out.contiguous(memory_format=torch.channels_last))  # a no-op when conv2d kept it


class X3DFramesInBatch(nn.Module):
    def __init__(self, stem, blocks: List[ResBlock]):
        super().__init__()
        self.stem = stem
        self.blocks = nn.ModuleList(blocks)

    def forward(self, x):
        if x.dim() != 5 or x.shape[1] != 3:
            raise ValueError("expected clips (B, 3, T, H, W)")
        t = x.shape[2]
        y = self.stem(x)
        for block in self.blocks:
            y = block(y, t)
        c, h, w = y.shape[1], y.shape[2], y.shape[3]
        return y.permute(0, 2, 3, 1).reshape(-1, t * h * w, c).mean(1)


def convert_x3d(blocks):
    """blocks[0..4] of pytorchvideo's X3D (stem + four ResStages), in eval mode -> X3DFramesInBatch."""
    blocks = list(blocks)
    if len(blocks) < 2:
        raise ValueError(f"expected the stem and at least one stage, found {len(blocks)} blocks")
    stem = Stem(blocks[0], "blocks.0")
    converted = []
    for i, stage in enumerate(blocks[1:], start=1):
        res = getattr(stage, "res_blocks", None)
        _need(res is not None, f"blocks.{i}", "expected pytorchvideo's ResStage")
        converted += [ResBlock(b, f"blocks.{i}.res_blocks.{j}") for j, b in enumerate(res)]
    return X3DFramesInBatch(stem, converted).eval()
