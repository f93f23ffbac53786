// suggestions.json of xtas vlm.
#include "review/streamoverlay.h"
#include "fuzzinput.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    (void)xtas::loadVlmSuggestions(xtas::fuzz::asFile(data, size, QStringLiteral("suggestions.json")), xtas::fuzz::vocabulary());
    return 0;
}
