"""Depthwise 3-D convolutions as 2-D ones, for exporting X3D backbones that run fast on the CPU.

X3D's depthwise 3x3x3 convolutions are most of its time on the CPU: LibTorch 1.13's oneDNN has no
fast kernel for a 3-D depthwise convolution and runs it at 1-2 GFLOP/s, while its 2-D depthwise
kernel is several times faster (README, Benchmarks). A depthwise convolution with a temporal kernel
of kt taps is the sum of kt depthwise 2-D convolutions, tap k applied to the frames shifted by k:
the frames go into the batch dimension, each tap is one conv2d over the frames it reaches, and
the taps add into the output frames. The arithmetic is the convolution's (float32, zero padding);
only the summation order differs.

replace_depthwise(module) swaps every eligible nn.Conv3d of a module (in place) and returns how
many it swapped; tools/export_x3d.py and bench/x3d_standin.py call it before tracing.
"""
import torch
import torch.nn.functional as F
from torch import nn


class DepthwiseConv3dAs2d(nn.Module):
    """A depthwise nn.Conv3d (groups == in == out channels, temporal stride and dilation 1, temporal
    padding kt // 2 with kt odd) computed as kt depthwise conv2d calls; same weights, same output."""

    def __init__(self, conv):
        super().__init__()
        kt = conv.kernel_size[0]
        self.channels = conv.in_channels
        self.kt = kt
        self.pad_t = conv.padding[0]
        self.stride = tuple(conv.stride[1:])
        self.padding = tuple(conv.padding[1:])
        self.dilation = tuple(conv.dilation[1:])
        # One (C, 1, kh, kw) weight per temporal tap, as buffers: the backbone is frozen.
        self.register_buffer("taps", conv.weight.detach().permute(2, 0, 1, 3, 4).contiguous(memory_format=torch.contiguous_format))
        self.register_buffer("bias", None if conv.bias is None else conv.bias.detach().clone())

    @staticmethod
    def eligible(m):
        return (isinstance(m, nn.Conv3d) and m.groups == m.in_channels == m.out_channels and m.padding_mode == "zeros"
                and isinstance(m.padding, tuple) and m.kernel_size[0] % 2 == 1 and m.stride[0] == 1 and m.dilation[0] == 1
                and m.padding[0] == m.kernel_size[0] // 2 and m.kernel_size[1:] != (1, 1))

    def forward(self, x):
        # The frames go into the batch in channels-last memory, (B*T, H, W, C): oneDNN's 2-D
        # depthwise kernel is several times faster on it than on (B*T, C, H, W). -1 for the batch
        # everywhere: the traced module must take any batch size.
        c, t, h, w = x.shape[1], x.shape[2], x.shape[3], x.shape[4]
        shaped = x.permute(0, 2, 3, 4, 1).contiguous()  # (B, T, H, W, C)
        frames = shaped.view(-1, h, w, c).permute(0, 3, 1, 2)  # (B*T, C, H, W), channels-last strides
        out = F.conv2d(frames, self.taps[self.pad_t], self.bias, self.stride, self.padding, self.dilation, self.channels)
        out = out.permute(0, 2, 3, 1)  # (B*T, Ho, Wo, C), a view: conv2d keeps the channels-last memory
        ho, wo = out.shape[1], out.shape[2]
        out = out.view(-1, t, ho, wo, c)
        for k in range(self.kt):
            d = k - self.pad_t  # output frame s reads input frame s + d
            if d == 0 or abs(d) >= t:
                continue
            lo, hi = max(0, -d), min(t, t - d)  # output frames that this tap reaches
            src = shaped[:, lo + d:hi + d].reshape(-1, h, w, c).permute(0, 3, 1, 2)
            y = F.conv2d(src, self.taps[k], None, self.stride, self.padding, self.dilation, self.channels)
            out[:, lo:hi] += y.permute(0, 2, 3, 1).reshape(-1, hi - lo, ho, wo, c)
        return out.permute(0, 4, 1, 2, 3).contiguous()  # (B, C, T, Ho, Wo)


class TemporalDepthwiseConvAs2d(nn.Module):
    """A depthwise nn.Conv3d with a (kt, 1, 1) kernel (X3D's stem), stride 1, padding (kt // 2, 0, 0):
    a (kt, 1) depthwise conv2d over the (B, C, T, H*W) view of the input, without a copy."""

    def __init__(self, conv):
        super().__init__()
        self.channels = conv.in_channels
        self.pad_t = conv.padding[0]
        self.register_buffer("weight", conv.weight.detach().view(conv.out_channels, 1, conv.kernel_size[0], 1).clone())
        self.register_buffer("bias", None if conv.bias is None else conv.bias.detach().clone())

    @staticmethod
    def eligible(m):
        return (isinstance(m, nn.Conv3d) and m.groups == m.in_channels == m.out_channels and m.padding_mode == "zeros"
                and m.kernel_size[1:] == (1, 1) and m.kernel_size[0] % 2 == 1 and m.stride == (1, 1, 1)
                and m.dilation == (1, 1, 1) and m.padding == (m.kernel_size[0] // 2, 0, 0))

    def forward(self, x):
        c, t, h, w = x.shape[1], x.shape[2], x.shape[3], x.shape[4]
        y = F.conv2d(x.reshape(-1, c, t, h * w), self.weight, self.bias, 1, (self.pad_t, 0), 1, self.channels)
        return y.view(-1, c, t, h, w)


def replace_depthwise(module):
    swapped = 0
    for name, child in module.named_children():
        if DepthwiseConv3dAs2d.eligible(child):
            setattr(module, name, DepthwiseConv3dAs2d(child))
            swapped += 1
        elif TemporalDepthwiseConvAs2d.eligible(child):
            setattr(module, name, TemporalDepthwiseConvAs2d(child))
            swapped += 1
        else:
            swapped += replace_depthwise(child)
    return swapped
