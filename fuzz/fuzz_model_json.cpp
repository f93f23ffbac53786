// model.json of a model bundle: architecture, recipe, calibration, history, checksums.
#include "fuzzinput.h"
#include "ml/modelbundle.h"

#include <QJsonDocument>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const QJsonDocument doc = QJsonDocument::fromJson(xtas::fuzz::bytes(data, size));
    if (doc.isObject()) {
        auto bundle = xtas::ModelBundle::fromJson(doc.object(), QStringLiteral("/nonexistent/bundle"));
        if (bundle)
            (void)bundle->toJson();
    }
    return 0;
}
