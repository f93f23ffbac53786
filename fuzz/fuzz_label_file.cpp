// MS-TCN label files in either form (one label per line, or the results form).
#include "data/labelfile.h"
#include "fuzzinput.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const xtas::ParsedLabels parsed = xtas::parseLabelText(xtas::fuzz::bytes(data, size), xtas::fuzz::vocabulary());
    for (const xtas::LabelProblem &p : parsed.problems)
        (void)xtas::formatProblem(QStringLiteral("fuzz.txt"), p);
    return 0;
}
