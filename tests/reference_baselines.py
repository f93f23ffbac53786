"""Independent PyTorch forward passes of the ASFormer and BiLSTM baselines, for test_ml.

Written from the published ASFormer code's behaviour (ChinaYi/ASFormer, model.py) one video at a
time, the way the release runs: sliding-window attention block by block in a Python loop, the
window mask built by the release's loop, torch's own instance norm and LSTM. Reads the pickle that
probe::saveReferenceCase writes (parameters, "input", "stage<k>") and prints the largest absolute
difference of any stage's logits.

usage: reference_baselines.py CASE.pt asformer|bilstm
"""
import math
import sys

import torch
import torch.nn.functional as F

case = torch.load(sys.argv[1])
arch = sys.argv[2]
x = case["input"]
mask = torch.ones(1, 1, x.shape[2])


def conv(name, t, dilation=1, padding=0):
    return F.conv1d(t, case[name + ".weight"], case[name + ".bias"], dilation=dilation, padding=padding)


def window_attention(name, x1, x2, block):
    q, k, v = conv(name + ".query", x1), conv(name + ".key", x1), conv(name + ".value", x2)
    length = q.shape[2]
    blocks = -(-length // block)
    extra = blocks * block - length
    half = block // 2
    q = F.pad(q, (0, extra))
    k = F.pad(k, (half, extra + half))
    v = F.pad(v, (half, extra + half))
    frames = F.pad(mask, (half, extra + half))
    window = torch.zeros(1, block, block + 2 * half)
    for i in range(block):  # the release's construct_window_mask
        window[:, :, i:i + block] = 1
    outs = []
    for b in range(blocks):
        keys = slice(b * block, b * block + block + 2 * half)
        m = window * frames[:, :, keys]
        energy = torch.bmm(q[:, :, b * block:(b + 1) * block].permute(0, 2, 1), k[:, :, keys]) / math.sqrt(q.shape[1])
        att = torch.softmax(energy + torch.log(m + 1e-6), dim=-1) * m
        outs.append(torch.bmm(v[:, :, keys], att.permute(0, 2, 1)))
    out = conv(name + ".conv_out", F.relu(torch.cat(outs, dim=2)))
    return out[:, :, :length] * mask


def attention_stage(name, inputs, encoder_features, alpha):
    layers = sum(1 for key in case if key.startswith(name + ".layer") and key.endswith(".feed_forward.weight"))
    f = conv(name + ".conv_in", inputs)
    for i in range(layers):
        layer, d = "%s.layer%d" % (name, i), 2 ** i
        out = F.relu(conv(layer + ".feed_forward", f, dilation=d, padding=d))
        normed = F.instance_norm(out, eps=1e-5)
        values = normed if encoder_features is None else encoder_features
        out = alpha * window_attention(layer + ".attention", normed, values, d) + out
        f = (f + conv(layer + ".conv_1x1", out)) * mask
    return conv(name + ".conv_out", f) * mask, f


def asformer():
    out, f = attention_stage("asformer.encoder", x, None, 1.0)
    stages = [out]
    s = 0
    while ("asformer.decoder%d.conv_in.weight" % s) in case:
        out, f = attention_stage("asformer.decoder%d" % s, F.softmax(out, dim=1) * mask, f * mask, math.exp(-3 * s))
        stages.append(out)
        s += 1
    return stages


def bilstm():
    weights = {k[len("bilstm.lstm."):]: v for k, v in case.items() if k.startswith("bilstm.lstm.")}
    layers = sum(1 for k in weights if k.startswith("weight_ih_l") and not k.endswith("_reverse"))
    hidden = weights["weight_hh_l0"].shape[1]
    lstm = torch.nn.LSTM(x.shape[1], hidden, layers, bidirectional=True, batch_first=True)
    lstm.load_state_dict(weights)
    lstm.eval()
    out = lstm(x.permute(0, 2, 1))[0]
    logits = F.linear(out, case["bilstm.classifier.weight"], case["bilstm.classifier.bias"])
    return [logits.permute(0, 2, 1)]


with torch.no_grad():
    stages = asformer() if arch == "asformer" else bilstm()
worst = 0.0
for s, logits in enumerate(stages):
    worst = max(worst, (logits - case["stage%d" % s]).abs().max().item())
print("stages %d max_abs_diff %.3g" % (len(stages), worst))
