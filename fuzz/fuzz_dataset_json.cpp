// dataset.json, the manifest of a dataset folder (the folder itself is empty).
#include "data/datasetmanifest.h"
#include "fuzzinput.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    static const QString path = QDir(xtas::fuzz::workFolder()).filePath(QStringLiteral("dataset.json"));
    auto ds = xtas::parseManifest(xtas::fuzz::bytes(data, size), path);
    if (ds)
        (void)ds->allStreams();
    return 0;
}
