// What goes wrong outside the happy path: a full disk (a small tmpfs mounted by the test, so it
// runs as root and skips otherwise), NaN and Inf in features and logits, training that diverges.
// Each case checks the exit code, that the message names the file and the place, and that nothing
// already there is lost or left half-written.
#include "common/atomicfile.h"
#include "data/finitecheck.h"
#include "data/npy.h"
#include "scriptedserver.h"
#include "testutil.h"

#include <QDir>
#include <QDirIterator>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLockFile>
#include <QProcess>
#include <QRegularExpression>
#include <QTcpServer>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>
#include <functional>
#include <limits>

#include <unistd.h>

using xtas::test::Run;
using xtas::test::runXtas;

namespace {

// A tmpfs of `kib` KiB at `dir`, unmounted when the object goes.
class SmallDisk {
public:
    SmallDisk(const QString &dir, int kib) : m_dir(dir)
    {
        QDir().mkpath(dir);
        if (::geteuid() != 0) {
            m_why = QStringLiteral("mounting a small tmpfs needs root");
            return;
        }
        QProcess mount;
        mount.start(QStringLiteral("mount"), {QStringLiteral("-t"), QStringLiteral("tmpfs"), QStringLiteral("-o"),
                                               QStringLiteral("size=%1k").arg(kib), QStringLiteral("tmpfs"), dir});
        if (!mount.waitForFinished(10000) || mount.exitCode() != 0)
            m_why = QStringLiteral("cannot mount a tmpfs here: %1").arg(QString::fromLocal8Bit(mount.readAllStandardError()).trimmed());
        else
            m_mounted = true;
    }
    ~SmallDisk()
    {
        if (m_mounted)
            QProcess::execute(QStringLiteral("umount"), {m_dir});
    }
    bool ok() const { return m_mounted; }
    QString why() const { return m_why; }
    // Fills what is left with one file, so the next write fails.
    void fill() const
    {
        QFile f(QDir(m_dir).filePath(QStringLiteral("filler")));
        if (!f.open(QIODevice::WriteOnly | QIODevice::Unbuffered))
            return;
        const QByteArray block(4096, 'x');
        while (f.write(block) == block.size()) {
        }
    }

private:
    QString m_dir;
    QString m_why;
    bool m_mounted = false;
};

// Every file under `dir` with its size.
QStringList listing(const QString &dir)
{
    QStringList out;
    QDirIterator it(dir, QDir::Files | QDir::Hidden, QDirIterator::Subdirectories);
    while (it.hasNext()) {
        it.next();
        out << QStringLiteral("%1 %2").arg(QDir(dir).relativeFilePath(it.filePath())).arg(it.fileInfo().size());
    }
    out.sort();
    return out;
}

} // namespace

class TestReliability : public QObject {
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    QString m_data, m_bundle;
    const QStringList m_tiny{QStringLiteral("--stages"), QStringLiteral("2"), QStringLiteral("--layers"), QStringLiteral("3"),
                             QStringLiteral("--maps"), QStringLiteral("8"), QStringLiteral("--threads"), QStringLiteral("2")};

    QString path(const QString &name) const { return m_dir.filePath(name); }
    QString copyOfData(const QString &name)
    {
        const QString to = path(name);
        if (!xtas::test::copyTree(m_data, to))
            return QString();
        return to;
    }

    // A copy of the dataset with `edit` applied to every robot stream's features; empty on failure.
    QString copyWithRobotFeatures(const QString &name, const std::function<void(xtas::FloatMatrix &)> &edit)
    {
        const QString data = copyOfData(name);
        const QStringList files = QDir(data + QStringLiteral("/features")).entryList({QStringLiteral("robot_*.npy")}, QDir::Files, QDir::Name);
        if (data.isEmpty() || files.isEmpty())
            return QString();
        for (const QString &file : files) {
            const QString path = data + QStringLiteral("/features/") + file;
            auto m = xtas::readNpyMatrix(path);
            if (!m)
                return QString();
            xtas::FloatMatrix changed = *m;
            edit(changed);
            if (!xtas::writeNpy(path, changed))
                return QString();
        }
        return data;
    }

private Q_SLOTS:
    void initTestCase()
    {
        m_data = path(QStringLiteral("ds"));
        const Run synth = runXtas({QStringLiteral("synth"), QStringLiteral("--out"), m_data, QStringLiteral("--no-video"),
                                   QStringLiteral("--hand-train"), QStringLiteral("1"), QStringLiteral("--hand-val"), QStringLiteral("1"),
                                   QStringLiteral("--robot-train"), QStringLiteral("2"), QStringLiteral("--robot-val"), QStringLiteral("1"),
                                   QStringLiteral("--robot-test"), QStringLiteral("1"), QStringLiteral("--robot-cal"), QStringLiteral("1"),
                                   QStringLiteral("--length-scale"), QStringLiteral("0.3")});
        QVERIFY2(synth.code == 0, qPrintable(synth.err));
        m_bundle = path(QStringLiteral("bundle"));
        const Run train = runXtas(QStringList{QStringLiteral("train"), QStringLiteral("--data"), m_data, QStringLiteral("--domain"), QStringLiteral("robot"),
                                              QStringLiteral("--epochs"), QStringLiteral("1"), QStringLiteral("--out"), m_bundle} + m_tiny);
        QVERIFY2(train.code == 0, qPrintable(train.err));
    }

    void atomicWriteOnAFullDisk()
    {
        SmallDisk disk(path(QStringLiteral("disk-atomic")), 64);
        if (!disk.ok())
            QSKIP(qPrintable(disk.why()));
        const QString file = path(QStringLiteral("disk-atomic/kept.txt"));
        QVERIFY(xtas::writeFileAtomically(file, "the user's work\n"));
        const auto r = xtas::writeFileAtomically(file, QByteArray(256 * 1024, 'y'));
        QVERIFY(!r);
        QVERIFY2(r.error().contains(file), qPrintable(r.error()));
        QVERIFY2(r.error().contains(QStringLiteral("No space left on device")), qPrintable(r.error()));
        QCOMPARE(xtas::test::readFile(file), QByteArray("the user's work\n"));
        QCOMPARE(listing(path(QStringLiteral("disk-atomic"))), QStringList{QStringLiteral("kept.txt 16")}); // no temporary file left
    }

    void trainOnAFullDisk()
    {
        SmallDisk disk(path(QStringLiteral("disk-train")), 16);
        if (!disk.ok())
            QSKIP(qPrintable(disk.why()));
        const QString out = path(QStringLiteral("disk-train/bundle"));
        const Run r = runXtas(QStringList{QStringLiteral("train"), QStringLiteral("--data"), m_data, QStringLiteral("--domain"), QStringLiteral("robot"),
                                          QStringLiteral("--epochs"), QStringLiteral("1"), QStringLiteral("--maps"), QStringLiteral("64"),
                                          QStringLiteral("--out"), out} + m_tiny.mid(0, 4));
        QCOMPARE(r.code, 1); // not an abort (134)
        QVERIFY2(r.err.contains(QStringLiteral("No space left on device")), qPrintable(r.err));
        QVERIFY2(r.err.contains(QStringLiteral("model.pt")), qPrintable(r.err));
        for (const QString &f : listing(path(QStringLiteral("disk-train"))))
            QVERIFY2(!f.contains(QStringLiteral(".partial")) && !f.endsWith(QStringLiteral(" 0")), qPrintable(f));
    }

    void predictOnAFullDisk()
    {
        SmallDisk disk(path(QStringLiteral("disk-predict")), 16);
        if (!disk.ok())
            QSKIP(qPrintable(disk.why()));
        const QString out = path(QStringLiteral("disk-predict/pred"));
        const Run r = runXtas({QStringLiteral("predict"), QStringLiteral("--model"), m_bundle, QStringLiteral("--data"), m_data,
                               QStringLiteral("--split"), QStringLiteral("robot_train"), QStringLiteral("--out"), out});
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains(QStringLiteral("No space left on device")), qPrintable(r.err));
        // What was written is whole: no empty and no temporary files (QSaveFile's end in a random suffix).
        const QRegularExpression whole(QStringLiteral("\\.(npy|txt|json) [1-9][0-9]*$"));
        for (const QString &f : listing(path(QStringLiteral("disk-predict"))))
            QVERIFY2(whole.match(f).hasMatch(), qPrintable(f));
    }

    void calibrateOnAFullDiskKeepsTheBundle()
    {
        SmallDisk disk(path(QStringLiteral("disk-cal")), 1024);
        if (!disk.ok())
            QSKIP(qPrintable(disk.why()));
        const QString bundle = path(QStringLiteral("disk-cal/bundle"));
        QVERIFY(xtas::test::copyTree(m_bundle, bundle));
        const QStringList before = listing(bundle);
        const QByteArray json = xtas::test::readFile(bundle + QStringLiteral("/model.json"));
        disk.fill();
        const Run r = runXtas({QStringLiteral("calibrate"), QStringLiteral("--model"), bundle, QStringLiteral("--data"), m_data,
                               QStringLiteral("--val"), QStringLiteral("robot_val"), QStringLiteral("--cal"), QStringLiteral("robot_cal"),
                               QStringLiteral("--alpha"), QStringLiteral("0.1")});
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains(QStringLiteral("No space left on device")), qPrintable(r.err));
        QCOMPARE(xtas::test::readFile(bundle + QStringLiteral("/model.json")), json);
        QCOMPARE(listing(bundle), before);
        const Run load = runXtas({QStringLiteral("eval"), QStringLiteral("--model"), bundle, QStringLiteral("--data"), m_data,
                                  QStringLiteral("--split"), QStringLiteral("robot_test")});
        QVERIFY2(load.code == 0, qPrintable(load.err));
    }

    void findNonFiniteNamesTheFirstFrame()
    {
        xtas::FloatMatrix m(3, 10, 0.5f);
        QVERIFY(!xtas::findNonFinite(m));
        QVERIFY(xtas::requireFinite(m, QStringLiteral("x.npy"), QStringLiteral("features"), QStringLiteral("channel")));
        m.set(2, 4, std::numeric_limits<float>::infinity());
        m.set(0, 7, std::nanf(""));
        m.set(1, 4, -std::numeric_limits<float>::infinity());
        const auto bad = xtas::findNonFinite(m);
        QVERIFY(bad);
        QCOMPARE(bad->count, qint64(3));
        QCOMPARE(bad->col, 4);
        QCOMPARE(bad->row, 1);
        const auto e = xtas::requireFinite(m, QStringLiteral("x.npy"), QStringLiteral("features"), QStringLiteral("channel"));
        QVERIFY(!e);
        QCOMPARE(e.error(), QStringLiteral("x.npy: frame 4, channel 1 is -Inf (3 non-finite values in all): features must be finite numbers"));
    }

    void nonFiniteFeaturesAreRefused()
    {
        // One NaN in every robot stream's features (the same place), so each command meets one
        // in the first stream it reads.
        const QString data = copyWithRobotFeatures(QStringLiteral("ds-nan"), [](xtas::FloatMatrix &m) { m.set(3, 5, std::nanf("")); });
        QVERIFY(!data.isEmpty());
        const QString where = QStringLiteral(".npy: frame 5, channel 3 is NaN (1 non-finite values in all)");
        const Run p = runXtas({QStringLiteral("predict"), QStringLiteral("--model"), m_bundle, QStringLiteral("--data"), data,
                               QStringLiteral("--split"), QStringLiteral("robot_train"), QStringLiteral("--out"), path(QStringLiteral("nanpred"))});
        QCOMPARE(p.code, 1);
        QVERIFY2(p.err.contains(QStringLiteral("/features/robot_")) && p.err.contains(where), qPrintable(p.err));
        const Run t = runXtas(QStringList{QStringLiteral("train"), QStringLiteral("--data"), data, QStringLiteral("--domain"), QStringLiteral("robot"),
                                          QStringLiteral("--epochs"), QStringLiteral("1"), QStringLiteral("--out"), path(QStringLiteral("nanbundle"))} + m_tiny);
        QCOMPARE(t.code, 1);
        QVERIFY2(t.err.contains(where), qPrintable(t.err));
        QVERIFY(!QFileInfo::exists(path(QStringLiteral("nanbundle/model.pt"))));
        const Run e = runXtas({QStringLiteral("eval"), QStringLiteral("--model"), m_bundle, QStringLiteral("--data"), data,
                               QStringLiteral("--split"), QStringLiteral("robot_test")});
        QCOMPARE(e.code, 1);
        QVERIFY2(e.err.contains(where), qPrintable(e.err));
        const Run v = runXtas({QStringLiteral("validate"), data});
        QCOMPARE(v.code, 1);
        QVERIFY2((v.out + v.err).contains(QStringLiteral("1 NaN/Inf values (first at frame 5, channel 3)")), qPrintable(v.out + v.err));
    }

    void nonFiniteLogitsAreRefused()
    {
        const QString pred = path(QStringLiteral("infpred"));
        for (const QString &split : {QStringLiteral("robot_cal"), QStringLiteral("robot_test")}) {
            const Run p = runXtas({QStringLiteral("predict"), QStringLiteral("--model"), m_bundle, QStringLiteral("--data"), m_data,
                                   QStringLiteral("--split"), split, QStringLiteral("--out"), pred + QLatin1Char('/') + split});
            QVERIFY2(p.code == 0, qPrintable(p.err));
        }
        const QStringList logits = QDir(pred + QStringLiteral("/robot_cal")).entryList({QStringLiteral("*.logits.npy")}, QDir::Files);
        QVERIFY(!logits.isEmpty());
        const QString file = pred + QStringLiteral("/robot_cal/") + logits.first();
        auto m = xtas::readNpyMatrix(file);
        QVERIFY(m);
        xtas::FloatMatrix poisoned = *m;
        poisoned.set(7, 2, std::numeric_limits<float>::infinity());
        QVERIFY(xtas::writeNpy(file, poisoned));
        const Run c = runXtas({QStringLiteral("conformal"), QStringLiteral("--cal"), pred + QStringLiteral("/robot_cal"), QStringLiteral("--test"),
                               pred + QStringLiteral("/robot_test"), QStringLiteral("--gt"), m_data + QStringLiteral("/groundTruth"), QStringLiteral("--mapping"),
                               m_data + QStringLiteral("/mapping.txt"), QStringLiteral("--temperature"), QStringLiteral("1"), QStringLiteral("--alpha"),
                               QStringLiteral("0.1")});
        QCOMPARE(c.code, 1);
        QVERIFY2(c.err.contains(logits.first()) && c.err.contains(QStringLiteral("frame 2, class 7 is +Inf")), qPrintable(c.err));
    }

    void divergingTrainingStops()
    {
        // Features that are finite but absurd (3e38 in one frame) overflow the first convolution:
        // the loss turns non-finite, training stops with exit 1, names the videos of the step and
        // writes no weights it would call finished.
        const QString data = copyWithRobotFeatures(QStringLiteral("ds-huge"), [](xtas::FloatMatrix &m) {
            for (int r = 0; r < m.rows(); ++r)
                m.set(r, 1, 3e38f);
        });
        QVERIFY(!data.isEmpty());
        const QString out = path(QStringLiteral("diverged"));
        const Run r = runXtas(QStringList{QStringLiteral("train"), QStringLiteral("--data"), data, QStringLiteral("--domain"), QStringLiteral("robot"),
                                          QStringLiteral("--epochs"), QStringLiteral("2"), QStringLiteral("--out"), out} + m_tiny);
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains(QStringLiteral("loss is not finite")) && r.err.contains(QStringLiteral("robot_")), qPrintable(r.err));
        QVERIFY(!QFileInfo::exists(out + QStringLiteral("/model.pt")));
        QVERIFY(!xtas::test::readFile(out + QStringLiteral("/model.json")).contains("\"complete\""));
    }

    void specialFilesAreRefused()
    {
        // A mapping that is a symlink to /dev/zero (read without end before), a label file that is
        // a FIFO (validate blocked on it forever): refused by name, and validate finishes.
        const QString data = copyOfData(QStringLiteral("ds-special"));
        QVERIFY(!data.isEmpty());
        QVERIFY(QFile::rename(data + QStringLiteral("/mapping.txt"), data + QStringLiteral("/mapping.real")));
        QVERIFY(QFile::link(QStringLiteral("/dev/zero"), data + QStringLiteral("/mapping.txt")));
        Run v = runXtas({QStringLiteral("validate"), data});
        QCOMPARE(v.code, 1);
        QVERIFY2((v.out + v.err).contains(QStringLiteral("\"mapping.txt\" is a symlink to a file outside the dataset folder")), qPrintable(v.out + v.err));
        qputenv("XTAS_ALLOW_EXTERNAL_LINKS", "1"); // links out allowed: still only regular files
        v = runXtas({QStringLiteral("validate"), data});
        qunsetenv("XTAS_ALLOW_EXTERNAL_LINKS");
        QCOMPARE(v.code, 1);
        QVERIFY2((v.out + v.err).contains(QStringLiteral("mapping.txt: not a regular file")), qPrintable(v.out + v.err));
        QVERIFY((v.out + v.err).contains(QStringLiteral("symlink to /dev/zero")));
        QVERIFY(QFile::remove(data + QStringLiteral("/mapping.txt")));
        QVERIFY(QFile::rename(data + QStringLiteral("/mapping.real"), data + QStringLiteral("/mapping.txt")));

        const QStringList labels = QDir(data + QStringLiteral("/groundTruth")).entryList({QStringLiteral("robot_*.txt")}, QDir::Files, QDir::Name);
        QVERIFY(!labels.isEmpty());
        const QString fifo = data + QStringLiteral("/groundTruth/") + labels.first();
        QVERIFY(QFile::remove(fifo));
        QCOMPARE(QProcess::execute(QStringLiteral("mkfifo"), {fifo}), 0);
        v = runXtas({QStringLiteral("validate"), data});
        QCOMPARE(v.code, 1);
        QVERIFY2((v.out + v.err).contains(labels.first() + QStringLiteral(": not a regular file")), qPrintable(v.out + v.err));
    }

    void pathsStayInTheDataset()
    {
        // A mapping named outside the folder is not read (its first line used to appear in the
        // validator's message); a label file that is a symlink out of the folder is refused by
        // every reader unless the user allows such links.
        const QString data = copyOfData(QStringLiteral("ds-paths"));
        QVERIFY(!data.isEmpty());
        xtas::test::writeFile(path(QStringLiteral("outside/secret.txt")), "0 topsecret_line\n");
        QJsonObject manifest = QJsonDocument::fromJson(xtas::test::readFile(data + QStringLiteral("/dataset.json"))).object();
        const QJsonObject original = manifest;
        QJsonObject vocabulary = manifest.value(QStringLiteral("vocabulary")).toObject();
        vocabulary.insert(QStringLiteral("mapping"), QStringLiteral("../outside/secret.txt"));
        manifest.insert(QStringLiteral("vocabulary"), vocabulary);
        xtas::test::writeFile(data + QStringLiteral("/dataset.json"), QJsonDocument(manifest).toJson());
        Run v = runXtas({QStringLiteral("validate"), data});
        QCOMPARE(v.code, 1);
        QVERIFY2((v.out + v.err).contains(QStringLiteral("leaves the dataset folder")), qPrintable(v.out + v.err));
        QVERIFY(!(v.out + v.err).contains(QStringLiteral("topsecret")));
        xtas::test::writeFile(data + QStringLiteral("/dataset.json"), QJsonDocument(original).toJson());

        const QStringList labels = QDir(data + QStringLiteral("/groundTruth")).entryList({QStringLiteral("robot_*.txt")}, QDir::Files, QDir::Name);
        QVERIFY(!labels.isEmpty());
        const QString inside = data + QStringLiteral("/groundTruth/") + labels.first(), outside = path(QStringLiteral("outside/labels.txt"));
        QVERIFY(QFile::rename(inside, outside));
        QVERIFY(QFile::link(outside, inside));
        const QStringList eval{QStringLiteral("eval"), QStringLiteral("--model"), m_bundle, QStringLiteral("--data"), data, QStringLiteral("--split"),
                               QStringLiteral("robot_train")};
        for (const QStringList &args : {QStringList{QStringLiteral("validate"), data}, eval}) {
            const Run r = runXtas(args);
            QCOMPARE(r.code, 1);
            QVERIFY2((r.out + r.err).contains(QStringLiteral("is a symlink to a file outside the dataset folder")), qPrintable(r.out + r.err));
        }
        qputenv("XTAS_ALLOW_EXTERNAL_LINKS", "1");
        const Run allowed = runXtas({QStringLiteral("validate"), data});
        qunsetenv("XTAS_ALLOW_EXTERNAL_LINKS");
        QVERIFY2(allowed.code == 0, qPrintable(allowed.out + allowed.err));
    }

    void longLinesAreNotEchoed()
    {
        // A label file whose one line is a megabyte: the message quotes 60 characters of it.
        const QString data = copyOfData(QStringLiteral("ds-long"));
        QVERIFY(!data.isEmpty());
        const QStringList labels = QDir(data + QStringLiteral("/groundTruth")).entryList({QStringLiteral("robot_*.txt")}, QDir::Files, QDir::Name);
        QVERIFY(!labels.isEmpty());
        xtas::test::writeFile(data + QStringLiteral("/groundTruth/") + labels.first(), QByteArray(1000000, 'z') + "\n");
        const Run v = runXtas({QStringLiteral("validate"), data});
        QCOMPARE(v.code, 1);
        QVERIFY2((v.out + v.err).contains(QStringLiteral("... (1000000 characters)")), qPrintable((v.out + v.err).left(2000)));
        QVERIFY((v.out + v.err).size() < 20000);
    }

    void predictRemovesAnEarlierRunsSets()
    {
        // A calibrated model's run, then an uncalibrated one into the same folder: the first run's
        // confidences and sets must not be read as the second's (the workbench would show them).
        const QString calibrated = path(QStringLiteral("calibrated"));
        QVERIFY(xtas::test::copyTree(m_bundle, calibrated));
        const Run c = runXtas({QStringLiteral("calibrate"), QStringLiteral("--model"), calibrated, QStringLiteral("--data"), m_data, QStringLiteral("--val"),
                               QStringLiteral("robot_val"), QStringLiteral("--cal"), QStringLiteral("robot_cal"), QStringLiteral("--alpha"), QStringLiteral("0.1")});
        QVERIFY2(c.code == 0, qPrintable(c.err));
        const QString out = path(QStringLiteral("stale"));
        const auto predict = [&](const QString &bundle) {
            return runXtas({QStringLiteral("predict"), QStringLiteral("--model"), bundle, QStringLiteral("--data"), m_data,
                            QStringLiteral("--split"), QStringLiteral("robot_test"), QStringLiteral("--out"), out});
        };
        QCOMPARE(predict(calibrated).code, 0);
        QVERIFY(!QDir(out).entryList({QStringLiteral("*.sets.npy")}, QDir::Files).isEmpty());
        QCOMPARE(predict(m_bundle).code, 0);
        for (const QString &pattern : {QStringLiteral("*.sets.npy"), QStringLiteral("*.confidence.npy"), QStringLiteral("*.setsize.npy")})
            QVERIFY2(QDir(out).entryList({pattern}, QDir::Files).isEmpty(), qPrintable(pattern));
        QVERIFY(!QDir(out).entryList({QStringLiteral("*.logits.npy")}, QDir::Files).isEmpty());
    }

    void damagedBundlesAreRefused()
    {
        // model.json records the weights' SHA-256: one flipped byte in model.pt is caught.
        const QJsonObject json = QJsonDocument::fromJson(xtas::test::readFile(m_bundle + QStringLiteral("/model.json"))).object();
        QCOMPARE(json.value(QStringLiteral("files")).toObject().value(QStringLiteral("model.pt")).toString().size(), 64);
        const QStringList eval{QStringLiteral("--data"), m_data, QStringLiteral("--split"), QStringLiteral("robot_test")};
        const QString flipped = path(QStringLiteral("flipped"));
        QVERIFY(xtas::test::copyTree(m_bundle, flipped));
        QByteArray weights = xtas::test::readFile(flipped + QStringLiteral("/model.pt"));
        weights[weights.size() / 2] = char(weights[weights.size() / 2] ^ 0x10);
        xtas::test::writeFile(flipped + QStringLiteral("/model.pt"), weights);
        Run r = runXtas(QStringList{QStringLiteral("eval"), QStringLiteral("--model"), flipped} + eval);
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains(QStringLiteral("model.pt: the file does not match model.json")), qPrintable(r.err));

        // Fields out of range or of the wrong type, each named.
        const auto withJson = [&](const QString &name, const std::function<void(QJsonObject &)> &edit) {
            const QString dir = path(name);
            if (!xtas::test::copyTree(m_bundle, dir))
                return QString();
            QJsonObject j = json;
            edit(j);
            xtas::test::writeFile(dir + QStringLiteral("/model.json"), QJsonDocument(j).toJson());
            return dir;
        };
        const auto refused = [&](const QString &dir, const QString &message) {
            const Run e = runXtas(QStringList{QStringLiteral("eval"), QStringLiteral("--model"), dir} + eval);
            QVERIFY2(e.code == 1 && e.err.contains(message), qPrintable(e.err));
        };
        refused(withJson(QStringLiteral("huge-dim"), [](QJsonObject &j) {
                    QJsonObject c = j.value(QStringLiteral("config")).toObject();
                    c.insert(QStringLiteral("feature_dim"), 2e9);
                    j.insert(QStringLiteral("config"), c);
                }), QStringLiteral("feature dimension in 1-65536"));
        const auto calibrated = [&](const QJsonValue &temperature) {
            return [temperature](QJsonObject &j) { j.insert(QStringLiteral("calibration"), QJsonObject{{QStringLiteral("temperature"), temperature}}); };
        };
        refused(withJson(QStringLiteral("hot"), calibrated(QStringLiteral("hot"))), QStringLiteral("calibration.temperature must be a number in [0.01, 100], got \"hot\""));
        refused(withJson(QStringLiteral("zero"), calibrated(0.0)), QStringLiteral("calibration.temperature must be a number"));
        // A conformal threshold above any score would put every class in every set.
        const QString cal = path(QStringLiteral("cal-source"));
        QVERIFY(xtas::test::copyTree(m_bundle, cal));
        const Run c = runXtas({QStringLiteral("calibrate"), QStringLiteral("--model"), cal, QStringLiteral("--data"), m_data, QStringLiteral("--val"),
                               QStringLiteral("robot_val"), QStringLiteral("--cal"), QStringLiteral("robot_cal"), QStringLiteral("--alpha"), QStringLiteral("0.1")});
        QVERIFY2(c.code == 0, qPrintable(c.err));
        const QJsonObject good = QJsonDocument::fromJson(xtas::test::readFile(cal + QStringLiteral("/model.json"))).object().value(QStringLiteral("calibration")).toObject();
        refused(withJson(QStringLiteral("q-high"), [good](QJsonObject &j) {
                    QJsonObject calibration = good, conformal = good.value(QStringLiteral("conformal")).toObject();
                    conformal.insert(QStringLiteral("global"), QJsonObject{{QStringLiteral("q"), 2.5}});
                    calibration.insert(QStringLiteral("conformal"), conformal);
                    j.insert(QStringLiteral("calibration"), calibration);
                }), QStringLiteral("calibration.conformal.global.q must be in [0, 1"));
    }

    void oneTrainingPerBundle()
    {
        // While another process holds the bundle folder, a second training refuses it.
        const QString out = path(QStringLiteral("locked"));
        QDir().mkpath(out);
        QLockFile held(out + QStringLiteral("/.xtas-train.lock"));
        QVERIFY(held.tryLock(0));
        const Run r = runXtas(QStringList{QStringLiteral("train"), QStringLiteral("--data"), m_data, QStringLiteral("--domain"), QStringLiteral("robot"),
                                          QStringLiteral("--epochs"), QStringLiteral("1"), QStringLiteral("--out"), out} + m_tiny);
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains(QStringLiteral("another training (process %1").arg(QCoreApplication::applicationPid())), qPrintable(r.err));
        QVERIFY(!QFileInfo::exists(out + QStringLiteral("/model.json")));
        held.unlock();
        const Run again = runXtas(QStringList{QStringLiteral("train"), QStringLiteral("--data"), m_data, QStringLiteral("--domain"), QStringLiteral("robot"),
                                              QStringLiteral("--epochs"), QStringLiteral("1"), QStringLiteral("--out"), out} + m_tiny);
        QVERIFY2(again.code == 0, qPrintable(again.err));
        QVERIFY(!QFileInfo::exists(out + QStringLiteral("/.xtas-train.lock")));
    }

    void vlmWithNoAnswerFails()
    {
        // Nothing listens at the endpoint: every question fails, so does the command (exit 1,
        // saying why), instead of exiting 0 with the prediction relabelled as "corrected".
        const QString sample = QStringLiteral(XTAS_SOURCE_DIR "/samples/toycar");
        const QString pred = path(QStringLiteral("vlm-pred"));
        const Run p = runXtas({QStringLiteral("predict"), QStringLiteral("--model"), sample + QStringLiteral("/models/toycar-small"), QStringLiteral("--data"),
                               sample, QStringLiteral("--split"), QStringLiteral("robot_test"), QStringLiteral("--out"), pred});
        QVERIFY2(p.code == 0, qPrintable(p.err));
        QTcpServer probe;
        QVERIFY(probe.listen(QHostAddress::LocalHost, 0));
        const QString endpoint = QStringLiteral("http://127.0.0.1:%1/v1").arg(probe.serverPort());
        probe.close();
        const Run r = runXtas({QStringLiteral("vlm"), QStringLiteral("--data"), sample, QStringLiteral("--pred"), pred, QStringLiteral("--split"),
                               QStringLiteral("robot_test"), QStringLiteral("--endpoint"), endpoint, QStringLiteral("--vlm-model"), QStringLiteral("any"), QStringLiteral("--retries"), QStringLiteral("0"),
                               QStringLiteral("--accept"), QStringLiteral("none"), QStringLiteral("--out"), path(QStringLiteral("vlm-out"))});
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains(QStringLiteral("no question was answered")) && r.err.contains(QStringLiteral("connection failed")), qPrintable(r.err));
    }

    void vlmStopsOnSigtermDuringAHangingRequest()
    {
        // The server takes the question and never answers; SIGTERM must end the command (130)
        // without waiting for the request's timeout (it was still running 90 s later).
        const QString sample = QStringLiteral(XTAS_SOURCE_DIR "/samples/toycar");
        const QString pred = path(QStringLiteral("vlm-term-pred"));
        const Run p = runXtas({QStringLiteral("predict"), QStringLiteral("--model"), sample + QStringLiteral("/models/toycar-small"), QStringLiteral("--data"),
                               sample, QStringLiteral("--split"), QStringLiteral("robot_test"), QStringLiteral("--out"), pred});
        QVERIFY2(p.code == 0, qPrintable(p.err));
        xtas::test::ScriptedServer server;
        xtas::test::Reply never;
        never.hang = true;
        server.script.push_back(never);
        QProcess vlm;
        vlm.start(QStringLiteral(XTAS_BIN), {QStringLiteral("vlm"), QStringLiteral("--data"), sample, QStringLiteral("--pred"), pred, QStringLiteral("--split"),
                                             QStringLiteral("robot_test"), QStringLiteral("--endpoint"), server.endpoint(), QStringLiteral("--vlm-model"),
                                             QStringLiteral("any"), QStringLiteral("--timeout"), QStringLiteral("600"), QStringLiteral("--out"),
                                             path(QStringLiteral("vlm-term-out"))});
        QVERIFY(vlm.waitForStarted());
        // Until the first question has arrived (the event loop serves the server meanwhile).
        while (server.requests.empty() && vlm.state() == QProcess::Running)
            QCoreApplication::processEvents(QEventLoop::WaitForMoreEvents, 100);
        QVERIFY2(!server.requests.empty(), vlm.readAllStandardError().constData());
        vlm.terminate();
        QVERIFY(vlm.waitForFinished(60000)); // a bound against hanging, not a speed test
        QCOMPARE(vlm.exitStatus(), QProcess::NormalExit);
        QCOMPARE(vlm.exitCode(), 130);
        QVERIFY(!QFileInfo::exists(path(QStringLiteral("vlm-term-out/suggestions.json.partial"))));
    }
};

QTEST_GUILESS_MAIN(TestReliability)
#include "test_reliability.moc"
