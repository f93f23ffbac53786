#pragma once
// The TorchScript ops `xtas::...` that backbones exported with the frames in the batch call
// (tools/framesinbatch.py; Python defines the same schemas in tools/x3d_ops.py, with reference
// implementations, for export and its checks). Plain C++: loading such a backbone needs nothing
// but this library; registerX3dOps() is what the loader calls so that the linker keeps the
// registration (a static initialiser in x3dops.cpp) in the program.

#include "common/expected.h"

namespace xtas::ml {

void registerX3dOps();

// For tests (they do not include torch): one op on random channels-last frames, called through
// torch's dispatcher as a loaded backbone calls it (xtas's kernels on a CPU with AVX-512), against
// the same op computed from torch's own operations (the path of other devices and CPUs); the
// largest difference relative to the largest output. Errors carry the op's message.
struct X3dOpCase {
    int clips = 2, frames = 4, channels = 24, height = 12, width = 20, stride = 1;
    bool reluInput = true, silu = false;
    bool excite = false; // xtas::depthwise3d_excite_silu, else xtas::depthwise3d
    int biasSize = -1;   // -1: the channel count; anything else is wrong
};
Expected<double> x3dOpDifference(const X3dOpCase &c, unsigned seed);

} // namespace xtas::ml
