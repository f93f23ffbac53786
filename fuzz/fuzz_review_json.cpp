// annotations/review.json: the decisions of the review queue.
#include "review/reviewqueue.h"
#include "fuzzinput.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    xtas::ReviewQueue queue;
    const QString path = xtas::fuzz::asFile(data, size, QStringLiteral("review.json"));
    if (queue.loadDecisions(path, xtas::fuzz::vocabulary()))
        (void)queue.decisionsJson(xtas::fuzz::vocabulary());
    return 0;
}
