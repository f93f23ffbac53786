// Tracks as CSV (start_frame,end_frame,label) and as Label Studio exports, imported into an
// annotation; the first byte picks the format.
#include "fuzzinput.h"
#include "interchange/segmenttables.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    if (size == 0)
        return 0;
    const QByteArray text = xtas::fuzz::bytes(data + 1, size - 1);
    auto track = (data[0] & 1) ? xtas::parseTrackCsv(text, QStringLiteral("fuzz.csv")) : xtas::parseLabelStudio(text, QStringLiteral("fuzz.json"));
    if (track)
        (void)xtas::documentFromTrack(*track, QStringLiteral("fuzz"), QStringLiteral("s"), 1000, xtas::fuzz::vocabulary(), {}, nullptr);
    return 0;
}
