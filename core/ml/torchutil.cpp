#include "ml/torchutil.h"

#include "common/atomicfile.h"
#include "common/textio.h"

#include <QCryptographicHash>

#include <cmath>
#include <limits>
#include <mutex>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace xtas::ml {

torch::Tensor toTensor(const FloatMatrix &m)
{
    return torch::from_blob(const_cast<float *>(m.data()), {1, m.rows(), m.cols()}, torch::kFloat).clone();
}

FloatMatrix toMatrix(const torch::Tensor &t)
{
    const torch::Tensor c = (t.dim() == 3 ? t.squeeze(0) : t).to(torch::kCPU).contiguous().to(torch::kFloat);
    FloatMatrix out(int(c.size(0)), int(c.size(1)));
    std::memcpy(out.mutableData(), c.data_ptr<float>(), sizeof(float) * std::size_t(c.numel()));
    return out;
}

void keepFreedMemory()
{
#if defined(__GLIBC__)
    static std::once_flag once;
    std::call_once(once, [] {
        // glibc before 2.35 refuses thresholds above 32 MiB (HEAP_MAX / 2 on 64-bit); setting the
        // trim threshold alone would then freeze the mmap threshold at its 128 KiB default.
        if (mallopt(M_MMAP_THRESHOLD, 1 << 30) == 0)
            mallopt(M_MMAP_THRESHOLD, 32 << 20);
        mallopt(M_TRIM_THRESHOLD, 1 << 30);
    });
#endif
}

namespace {

Expected<QString> saveArchive(const std::function<void(torch::serialize::OutputArchive &)> &fill, const QString &path)
{
    // Serialised into memory, then written like every other file: torch's file writer throws
    // from a destructor on a full disk (an abort), and it would leave a partial file behind.
    QByteArray bytes;
    try {
        torch::serialize::OutputArchive archive;
        fill(archive);
        archive.save_to([&bytes](const void *data, std::size_t size) -> std::size_t {
            bytes.append(static_cast<const char *>(data), qsizetype(size));
            return size;
        });
    } catch (const std::exception &e) {
        return makeError(QStringLiteral("%1: cannot serialise: %2").arg(path, QString::fromUtf8(e.what()).section(QLatin1Char('\n'), 0, 0)));
    }
    if (auto ok = writeFileAtomically(path, bytes); !ok)
        return Error{ok.error()};
    return QString::fromLatin1(QCryptographicHash::hash(bytes, QCryptographicHash::Sha256).toHex());
}

Expected<void> loadArchive(const std::function<void(torch::serialize::InputArchive &)> &use, const QString &path, const char *what,
                           const QString &sha256)
{
    auto bytes = readWholeFile(path, qint64(1) << 34); // weights may be large; still a regular file
    if (!bytes)
        return Error{bytes.error()};
    if (!sha256.isEmpty()) {
        const QString actual = QString::fromLatin1(QCryptographicHash::hash(*bytes, QCryptographicHash::Sha256).toHex());
        if (actual != sha256)
            return makeError(QStringLiteral("%1: the file does not match model.json (SHA-256 %2..., model.json records %3...): it is damaged, "
                                            "or was written by another epoch than model.json describes")
                                 .arg(path, actual.left(12), sha256.left(12)));
    }
    try {
        torch::serialize::InputArchive archive;
        archive.load_from(bytes->constData(), std::size_t(bytes->size()), device()); // onto the compute device, wherever it was saved
        use(archive);
    } catch (const std::exception &e) {
        return makeError(QStringLiteral("%1: cannot read the %2 (corrupt file, or another architecture): %3")
                             .arg(path, QLatin1String(what), QString::fromUtf8(e.what()).section(QLatin1Char('\n'), 0, 0)));
    }
    return {};
}

} // namespace

FastDropoutDraws fastDropoutDraws(std::int64_t n, double p, const torch::Device &device)
{
    // Full 64-bit draws (from = min, no upper bound), seen as four uint16 each; int16 here, so
    // compare against the threshold shifted by 32768.
    torch::Tensor bits = torch::empty({(n + 3) / 4}, torch::dtype(torch::kInt64).device(device))
                             .random_(std::numeric_limits<std::int64_t>::min(), c10::optional<std::int64_t>());
    return {bits.view(torch::kInt16).narrow(0, 0, n), int(std::lround((1.0 - p) * 65536.0)) - 32768}; // P(u < keepBelow) = 1 - p
}

torch::Tensor fastDropout(const torch::Tensor &x, double p)
{
    if (p <= 0)
        return x;
    const FastDropoutDraws draws = fastDropoutDraws(x.numel(), p, x.device());
    const torch::Tensor keep = draws.u.view(x.sizes()).lt(draws.keepBelow);
    return x * keep.to(x.scalar_type()).mul_(1.0 / (1.0 - p));
}

Expected<QString> saveModule(const torch::nn::Module &module, const QString &path)
{
    return saveArchive([&](torch::serialize::OutputArchive &a) { module.save(a); }, path);
}

Expected<QString> saveOptimizer(const torch::optim::Optimizer &optimizer, const QString &path)
{
    return saveArchive([&](torch::serialize::OutputArchive &a) { optimizer.save(a); }, path);
}

namespace {

// What Module::load would put into `module`, checked first: InputArchive sets each parameter to
// the stored tensor's storage whatever its shape and type, so a float64 file was read as float32
// bytes (garbage labels) and a float16 one read past its storage (an abort).
QString checkStoredWeights(torch::nn::Module &module, torch::serialize::InputArchive &archive, const std::string &prefix)
{
    for (const auto &p : module.named_parameters(/*recurse=*/false)) {
        torch::Tensor stored;
        if (!archive.try_read(p.key(), stored))
            return QStringLiteral("%1 is missing").arg(QString::fromStdString(prefix + p.key()));
        if (stored.sizes() != p.value().sizes())
            return QStringLiteral("%1 has shape %2, the architecture in model.json needs %3")
                .arg(QString::fromStdString(prefix + p.key()), QString::fromStdString(c10::str(stored.sizes())), QString::fromStdString(c10::str(p.value().sizes())));
        if (stored.scalar_type() != p.value().scalar_type())
            return QStringLiteral("%1 is %2, but the weights must be %3")
                .arg(QString::fromStdString(prefix + p.key()), QString::fromLatin1(c10::toString(stored.scalar_type())),
                     QString::fromLatin1(c10::toString(p.value().scalar_type())));
    }
    for (const auto &child : module.named_children()) {
        torch::serialize::InputArchive sub;
        if (!archive.try_read(child.key(), sub))
            return QStringLiteral("%1 is missing").arg(QString::fromStdString(prefix + child.key()));
        if (QString bad = checkStoredWeights(*child.value(), sub, prefix + child.key() + "."); !bad.isEmpty())
            return bad;
    }
    return QString();
}

} // namespace

Expected<void> loadWeights(torch::nn::Module &module, const QString &path, const QString &sha256)
{
    QString bad;
    if (auto ok = loadArchive([&](torch::serialize::InputArchive &a) {
            bad = checkStoredWeights(module, a, std::string());
            if (bad.isEmpty())
                module.load(a);
        }, path, "weights", sha256); !ok)
        return ok;
    if (!bad.isEmpty())
        return makeError(QStringLiteral("%1: the weights do not fit the architecture in model.json (%2)").arg(path, bad));
    return {};
}

Expected<void> loadOptimizer(torch::optim::Optimizer &optimizer, const QString &path, const QString &sha256)
{
    return loadArchive([&](torch::serialize::InputArchive &a) { optimizer.load(a); }, path, "optimizer state", sha256);
}

} // namespace xtas::ml
