// mapping.txt: "<id> <name>" lines.
#include "fuzzinput.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    auto v = xtas::Vocabulary::parseMapping(xtas::fuzz::bytes(data, size), QStringLiteral("mapping.txt"));
    if (v && !v->isEmpty())
        (void)v->mappingText();
    return 0;
}
