#include "ml/x3dkernels.h"

#include <cstdio>
#include <cstdlib>

namespace xtas::ml::x3dkernels {

bool hasAvx512()
{
#if defined(XTAS_X3DKERNELS_AVX512)
    static const bool has = __builtin_cpu_supports("avx512f");
    return has;
#else
    return false;
#endif
}

#if !defined(XTAS_X3DKERNELS_AVX512)
// A build for another architecture: hasAvx512() is false, so nothing calls these.
void depthwiseRowsAvx512(const DepthwiseShape &, const float *, const float *, const float *, float *, float *, std::int64_t, std::int64_t)
{
    std::fputs("xtas: ml::x3dkernels::depthwiseRowsAvx512 called in a build without it\n", stderr);
    std::abort();
}
void scaleSiluAvx512(const float *, const float *, std::int64_t, std::int64_t, float *)
{
    std::fputs("xtas: ml::x3dkernels::scaleSiluAvx512 called in a build without it\n", stderr);
    std::abort();
}
#endif

} // namespace xtas::ml::x3dkernels
