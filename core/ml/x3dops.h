#pragma once
// The TorchScript ops `xtas::...` that backbones exported with the frames in the batch call
// (tools/framesinbatch.py; Python defines the same schemas in tools/x3d_ops.py, with reference
// implementations, for export and its checks). Plain C++: loading such a backbone needs nothing
// but this library; registerX3dOps() is what the loader calls so that the linker keeps the
// registration (a static initialiser in x3dops.cpp) in the program.

namespace xtas::ml {

void registerX3dOps();

} // namespace xtas::ml
