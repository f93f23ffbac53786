#pragma once
// torch::dropout's CPU keep mask (LibTorch 1.13 without MKL: bernoulli_(1 - p), a serial loop in
// which element i is kept iff the low 53 bits of the generator's random64() over 2^53 are below
// 1 - p, random64() being two draws of its Mersenne Twister, the first the high word), drawn
// in bulk from a copy of the generator's engine. Plain C++ without torch headers, so that one
// copy of it can be compiled for AVX-512 and chosen at run time: the same integer arithmetic,
// so the same bytes and the same engine state afterwards on either path.

#include <cstdint>

namespace xtas::ml::torchmasks {

// at::mt19937's constants (ATen/core/MT19937RNGEngine.h; dropoutresidual.cpp checks them) and the
// fields of its at::mt19937_data_pod that the recurrence uses.
constexpr int kStateWords = 624, kShift = 397;
constexpr std::uint32_t kMatrixA = 0x9908b0dfu, kUpperMask = 0x80000000u, kLowerMask = 0x7fffffffu;
struct TwisterState {
    std::uint32_t words[kStateWords];
    int left = 1;
    std::uint32_t next = 0;
};

// keep[i] = 1 iff element i of n is kept, for `below` = ceil((1 - p) * 2^53); advances `state` by
// 2n draws. The AVX-512 copy where the CPU has it (F, BW, VL, DQ), the portable one otherwise.
void keepBytes(TwisterState &state, std::uint64_t below, std::uint8_t *keep, std::int64_t n);

// Both copies, for the test that they agree and for measurements. keepBytesAvx512 may only be
// called when hasAvx512() (otherwise it faults on the first instruction the CPU lacks); in a build
// for another architecture it is the portable copy and hasAvx512() is false.
void keepBytesPortable(TwisterState &state, std::uint64_t below, std::uint8_t *keep, std::int64_t n);
void keepBytesAvx512(TwisterState &state, std::uint64_t below, std::uint8_t *keep, std::int64_t n);
bool hasAvx512();

} // namespace xtas::ml::torchmasks
