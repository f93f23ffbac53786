#include "ml/torchmasks.h"

#define XTAS_TORCHMASKS_NAME keepBytesPortable
#include "ml/torchmasks_body.inc"

namespace xtas::ml::torchmasks {

bool hasAvx512()
{
#if defined(XTAS_TORCHMASKS_AVX512)
    static const bool has = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl")
                            && __builtin_cpu_supports("avx512dq");
    return has;
#else
    return false;
#endif
}

#if !defined(XTAS_TORCHMASKS_AVX512)
void keepBytesAvx512(TwisterState &state, std::uint64_t below, std::uint8_t *keep, std::int64_t n)
{
    keepBytesPortable(state, below, keep, n); // a build without the AVX-512 copy (not x86-64)
}
#endif

void keepBytes(TwisterState &state, std::uint64_t below, std::uint8_t *keep, std::int64_t n)
{
    // 2.07 against 0.85 ns per element on a 2.6 GHz Xeon (README, Benchmarks).
    if (hasAvx512())
        keepBytesAvx512(state, below, keep, n);
    else
        keepBytesPortable(state, below, keep, n);
}

} // namespace xtas::ml::torchmasks
