// annotations/<stream>.json: segments with provenance, confirmed mistakes.
#include "data/annotationdocument.h"
#include "fuzzinput.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    auto doc = xtas::AnnotationDocument::fromJson(xtas::fuzz::bytes(data, size), QStringLiteral("s.json"), xtas::fuzz::vocabulary());
    if (doc) {
        (void)doc->labels();
        (void)doc->toJson(xtas::fuzz::vocabulary());
    }
    return 0;
}
