// ELAN .eaf files: every tier read as frames at 29.97 fps and imported into an annotation.
#include "fuzzinput.h"
#include "interchange/eaffile.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    auto tiers = xtas::parseEaf(xtas::fuzz::bytes(data, size), QStringLiteral("fuzz.eaf"));
    if (!tiers)
        return 0;
    for (const xtas::EafTier &t : *tiers) {
        auto track = xtas::eafTierTrack(*tiers, t.id, xtas::Rational{30000, 1001}, QStringLiteral("fuzz.eaf"));
        if (track)
            (void)xtas::documentFromTrack(*track, QStringLiteral("fuzz.eaf"), QStringLiteral("s"), 1000, xtas::fuzz::vocabulary(), {}, nullptr);
    }
    return 0;
}
