// What a vision-language model answers, parsed into one of the candidate actions (or "keep").
#include "fuzzinput.h"
#include "vlm/answerparser.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    static const QStringList candidates = xtas::fuzz::vocabulary().names();
    const bool allowKeep = size > 0 && (data[0] & 1);
    (void)xtas::parseActionAnswer(QString::fromUtf8(xtas::fuzz::bytes(data, size)), candidates, allowKeep);
    (void)xtas::parseActionAnswer(QString::fromUtf8(xtas::fuzz::bytes(data, size)), candidates.mid(0, 3), !allowKeep);
    return 0;
}
