// VideoFrameReader: seeking gives exactly the frame sequential decoding gives; bad inputs are
// errors naming the file and the frame.
#include "media/videoframereader.h"
#include "media/videoprobe.h"
#include "synth/synthesizer.h"
#include "testutil.h"

#include <QTemporaryDir>
#include <QtTest>

using namespace xtas;

class TestVideoFrameReader : public QObject {
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    QString m_video;
    int m_frames = 0;

private Q_SLOTS:
    void initTestCase()
    {
        SynthConfig c;
        c.handTrain = 1;
        c.handVal = 0;
        c.robotTrain = c.robotVal = c.robotTest = c.robotCal = 0;
        c.lengthScale = 0.15;
        auto ds = Synthesizer(c).run(m_dir.filePath(QStringLiteral("ds")));
        QVERIFY2(ds.ok(), qPrintable(ds.error()));
        m_video = ds->absolutePath(ds->demonstrations[0].streams[0].video);
        m_frames = ds->demonstrations[0].streams[0].frames;
    }

    void seekingIsFrameExact()
    {
        VideoFrameReader sequential;
        QVERIFY(sequential.open(m_video).ok());
        QCOMPARE(sequential.frameCount(), m_frames);
        std::vector<QImage> all;
        for (int t = 0; t < m_frames; ++t) {
            auto f = sequential.frame(t);
            QVERIFY2(f.ok(), qPrintable(f.error()));
            all.push_back(*f);
        }
        QCOMPARE(all.front().size(), QSize(320, 240));
        QVERIFY(all.front() != all[std::size_t(m_frames / 2)]); // the scene moves
        VideoFrameReader seeking;
        QVERIFY(seeking.open(m_video).ok());
        for (int t : {m_frames - 1, 7, m_frames / 2, 0, m_frames / 3, 8, 9, 3})
            QVERIFY2(*seeking.frame(t) == all[std::size_t(t)], qPrintable(QStringLiteral("frame %1").arg(t)));
        auto probe = probeVideo(m_video, true);
        QVERIFY(probe.ok());
        QCOMPARE(probe->frames, m_frames);
        QCOMPARE(probe->fps, 15.0);
    }

    void badInputs()
    {
        VideoFrameReader r;
        auto missing = r.open(m_dir.filePath(QStringLiteral("none.mp4")));
        QVERIFY(!missing.ok());
        QVERIFY(missing.error().contains(QStringLiteral("none.mp4: video not found")));
        test::writeFile(m_dir.filePath(QStringLiteral("junk.mp4")), "not a video at all");
        auto junk = r.open(m_dir.filePath(QStringLiteral("junk.mp4")));
        QVERIFY(!junk.ok());
        QVERIFY(junk.error().contains(QStringLiteral("junk.mp4: the video cannot be opened")));
        QVERIFY(!r.frame(0).ok());
        QVERIFY(r.open(m_video).ok());
        auto outside = r.frame(m_frames);
        QVERIFY(!outside.ok());
        QVERIFY2(outside.error().contains(QStringLiteral("frame %1 is outside the video").arg(m_frames)), qPrintable(outside.error()));
        QVERIFY(!r.frame(-1).ok());
    }
};

QTEST_GUILESS_MAIN(TestVideoFrameReader)
#include "test_videoframereader.moc"
