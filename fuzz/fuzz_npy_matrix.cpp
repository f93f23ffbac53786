// A whole .npy file read as a float matrix (read and memory-mapped) and as a byte matrix:
// truncated bodies, huge shapes, every dtype and order the header may claim.
#include "data/npy.h"
#include "fuzzinput.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const QString path = xtas::fuzz::asFile(data, size, QStringLiteral("matrix.npy"));
    for (const std::int64_t threshold : {std::int64_t(0), std::int64_t(1) << 40}) {
        xtas::NpyReadOptions options;
        options.mapThresholdBytes = threshold;
        auto m = xtas::readNpyMatrix(path, options);
        if (m && !m->isEmpty())
            (void)m->at(m->rows() - 1, m->cols() - 1);
    }
    auto b = xtas::readNpyByteMatrix(path);
    if (b && b->rows > 0 && b->cols > 0)
        (void)b->at(b->rows - 1, b->cols - 1);
    return 0;
}
