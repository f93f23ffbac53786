// ml/torchmasks.h's AVX-512 copy: this file alone is compiled with -mavx512f/bw/vl/dq
// (core/CMakeLists.txt), and torchmasks.cpp calls it only on a CPU that has them.
#include "ml/torchmasks.h"

#define XTAS_TORCHMASKS_NAME keepBytesAvx512
#include "ml/torchmasks_body.inc"
