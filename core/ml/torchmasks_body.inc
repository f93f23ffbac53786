// The body of ml/torchmasks.h's keepBytes, compiled twice: torchmasks.cpp (the build's baseline
// instruction set) and torchmasks_avx512.cpp (AVX-512), each defining XTAS_TORCHMASKS_NAME first.
// Plain loops that the compiler vectorises for whichever instructions the file is built for.
// Everything here has internal linkage, and no inline function from a header is called: the
// linker keeps one copy of such a function, and the AVX-512 one must never serve the baseline.

namespace xtas::ml::torchmasks {

namespace {
constexpr int N = kStateWords, M = kShift;

constexpr std::int64_t smaller(std::int64_t a, std::int64_t b) { return a < b ? a : b; }

inline std::uint32_t temper(std::uint32_t y)
{
    y ^= (y >> 11);
    y ^= (y << 7) & 0x9d2c5680u;
    y ^= (y << 15) & 0xefc60000u;
    y ^= (y >> 18);
    return y;
}

inline std::uint32_t twist(std::uint32_t u, std::uint32_t v)
{
    return (((u & kUpperMask) | (v & kLowerMask)) >> 1) ^ ((v & 1u) ? kMatrixA : 0u);
}

// at::mt19937's next_state(): the whole state regenerated in place.
void nextState(TwisterState &s)
{
    std::uint32_t *p = s.words;
    for (int j = 0; j < N - M; ++j)
        p[j] = p[j + M] ^ twist(p[j], p[j + 1]);
    for (int j = N - M; j < N - 1; ++j)
        p[j] = p[j + M - N] ^ twist(p[j], p[j + 1]);
    p[N - 1] = p[M - 1] ^ twist(p[N - 1], p[0]);
    s.left = N;
    s.next = 0;
}

// The next `count` words, as `count` calls of at::mt19937::operator() would return them, with the
// same bookkeeping of left and next.
void fill(TwisterState &s, std::uint32_t *out, std::int64_t count)
{
    while (count > 0) {
        if (s.left == 1) { // the call that regenerates the state returns its first word
            nextState(s);
            *out++ = temper(s.words[0]);
            s.next = 1;
            --count;
            continue;
        }
        const std::int64_t take = smaller(s.left - 1, count);
        const std::uint32_t *w = s.words + s.next;
        for (std::int64_t j = 0; j < take; ++j)
            out[j] = temper(w[j]);
        s.left -= int(take);
        s.next += std::uint32_t(take);
        out += take;
        count -= take;
    }
}
} // namespace

void XTAS_TORCHMASKS_NAME(TwisterState &state, std::uint64_t below, std::uint8_t *keep, std::int64_t n)
{
    // (v & (2^53 - 1)) * 2^-53 < q, both sides exact: the integer below q * 2^53 (exact too).
    constexpr std::uint64_t mask53 = (std::uint64_t(1) << 53) - 1;
    constexpr std::int64_t chunk = 2048;
    alignas(64) std::uint32_t words[2 * chunk];
    for (std::int64_t i0 = 0; i0 < n; i0 += chunk) {
        const std::int64_t m = smaller(chunk, n - i0);
        fill(state, words, 2 * m);
        for (std::int64_t i = 0; i < m; ++i)
            keep[i0 + i] = std::uint8_t((((std::uint64_t(words[2 * i]) << 32) | words[2 * i + 1]) & mask53) < below);
    }
}

} // namespace xtas::ml::torchmasks
