// The .npy header parser on arbitrary bytes: magic, version, header length, the dictionary.
#include "data/npy.h"
#include "fuzzinput.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    auto header = xtas::parseNpyHeader(xtas::fuzz::bytes(data, size), QStringLiteral("fuzz.npy"));
    if (header)
        (void)header->elementCount();
    return 0;
}
