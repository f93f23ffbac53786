#pragma once
// The MS-TCN family's convolutions as matrix products on the CPU. The kernel-3 dilated
// convolution becomes three shifted matrix products: tap k multiplies the whole (C, T) input by
// its (O, C) weight matrix and adds the result into the output columns it reaches, so the work is
// three large GEMMs straight out of the input and output buffers, with no im2col or padding copy.
// For 64 maps over thousands of frames at batch 1 this beats torch's CPU conv1d (oneDNN),
// backward included (README, Benchmarks). The arithmetic is the convolution's (float32, zero
// padding); only the summation order differs. Internal to core/ml: includes torch.

#include <torch/torch.h>

namespace xtas::ml {

// x (B, C, T), weight (O, C, 1), bias (O): bias + W x, at batch 1 on the CPU one matrix product
// with addmm's bits forward and backward (torch's conv1d sends a 1x1 kernel at batch 1 through its
// generic slow_conv2d path), conv1d otherwise.
torch::Tensor pointwiseConv1d(const torch::Tensor &x, const torch::Tensor &weight, const torch::Tensor &bias);

// x (B, C, T), weight (O, C, 3), bias (O). Non-causal: out[t] = bias + W0 x[t-d] + W1 x[t] +
// W2 x[t+d]; causal: out[t] = bias + W0 x[t-2d] + W1 x[t-d] + W2 x[t]; frames outside [0, T)
// read as zero. Float32 CPU tensors take the shifted-GEMM path (differentiable in all three
// inputs), anything else torch's conv1d.
torch::Tensor dilatedConv1d(const torch::Tensor &x, const torch::Tensor &weight, const torch::Tensor &bias, int dilation, bool causal);

// torch's conv1d for every input of both instead: the reference path, for tests and bench_engine.
void setReferenceConvolutions(bool on);
bool referenceConvolutions();

} // namespace xtas::ml
