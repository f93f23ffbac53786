#include "cliutil.h"
#include "commands.h"

#include "synth/synthesizer.h"

#include <QElapsedTimer>

namespace xtas::cli {

namespace {

struct IntKnob {
    const char *name;
    int SynthConfig::*field;
    int min, max;
    const char *help;
};
struct DoubleKnob {
    const char *name;
    double SynthConfig::*field;
    double min, max;
    const char *help;
};

const IntKnob kIntKnobs[] = {
    {"hand-train", &SynthConfig::handTrain, 0, 10000, "hand videos in hand_train (51)"},
    {"hand-val", &SynthConfig::handVal, 0, 10000, "hand videos in hand_val (10)"},
    {"robot-train", &SynthConfig::robotTrain, 0, 10000, "robot demonstrations (two views each) in robot_train (16)"},
    {"robot-val", &SynthConfig::robotVal, 0, 10000, "robot demonstrations in robot_val (10)"},
    {"robot-test", &SynthConfig::robotTest, 0, 10000, "robot demonstrations in robot_test (8)"},
    {"robot-cal", &SynthConfig::robotCal, 0, 10000, "robot demonstrations in robot_cal (6)"},
    {"feature-dim", &SynthConfig::featureDim, 1, 4096, "feature dimension (192)"},
    {"fps", &SynthConfig::fps, 1, 240, "frames per second (15)"},
    {"signal-dims", &SynthConfig::signalDims, 1, 4096, "dimensions that carry class information (12)"},
};
const DoubleKnob kDoubleKnobs[] = {
    {"length-scale", &SynthConfig::lengthScale, 0.05, 20, "multiplies every segment duration (1)"},
    {"robot-slowdown", &SynthConfig::robotSlowdown, 0.1, 20, "robot durations relative to the hand (1.4)"},
    {"mistake-rate", &SynthConfig::mistakeRate, 0, 1, "probability of a mistake in a demonstration (0.25)"},
    {"domain-rotation", &SynthConfig::domainRotation, 0, 1, "rotation of the embodiment's signal, 0 none, 1 random (1)"},
    {"shared-signal", &SynthConfig::sharedSignal, 0, 1, "share of the signal both embodiments see alike (0.4)"},
    {"domain-offset", &SynthConfig::domainOffset, 0, 100, "robot feature offset per dimension (0.35)"},
    {"hand-noise", &SynthConfig::handNoise, 0, 100, "hand feature noise std (1.0)"},
    {"robot-noise", &SynthConfig::robotNoise, 0, 100, "robot feature noise std (3)"},
    {"noise-correlation", &SynthConfig::noiseCorrelation, 0, 0.999, "AR(1) coefficient of the noise (0.9)"},
    {"view-occlusion", &SynthConfig::viewOcclusion, 0, 1, "dimming of actions a wrist view sees poorly (0.45)"},
};

QString formatSeconds(double s)
{
    return s < 90 ? QStringLiteral("%1 s").arg(qRound(s)) : QStringLiteral("%1 min").arg(s / 60.0, 0, 'f', 1);
}

} // namespace

int runSynth(const QStringList &args)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "Writes a synthetic toy-car assembly dataset in the paper's shape (22 actions, 192-d features; 51 + 10 hand\n"
        "videos; 40 robot demonstrations with left and right wrist views split 16/10/8/6 by demonstration) as\n"
        "dataset.json and the MS-TCN layout, with rendered videos. Deterministic for a seed.\n"
        "The knobs are explained in docs/synthetic-data.md."));
    parser.addHelpOption();
    parser.addOption({QStringLiteral("out"), QStringLiteral("Output folder (new, empty, or an earlier synthetic dataset)."), QStringLiteral("DIR")});
    parser.addOption({QStringLiteral("seed"), QStringLiteral("Random seed (42)."), QStringLiteral("N")});
    parser.addOption({QStringLiteral("no-video"), QStringLiteral("Do not render videos (much faster).")});
    parser.addOption({QStringLiteral("threads"), QStringLiteral("Worker threads (all cores)."), QStringLiteral("N")});
    for (const IntKnob &k : kIntKnobs)
        parser.addOption({QLatin1String(k.name), QLatin1String(k.help), QStringLiteral("N")});
    for (const DoubleKnob &k : kDoubleKnobs)
        parser.addOption({QLatin1String(k.name), QLatin1String(k.help), QStringLiteral("X")});
    if (auto code = parseArguments(parser, args, QStringLiteral("synth")))
        return *code;
    if (!parser.isSet(QStringLiteral("out")))
        return usageError(parser, QStringLiteral("synth"), QStringLiteral("--out DIR is required"));
    if (!parser.positionalArguments().isEmpty())
        return usageError(parser, QStringLiteral("synth"), QStringLiteral("unexpected argument \"%1\"").arg(parser.positionalArguments().front()));

    SynthConfig config;
    if (parser.isSet(QStringLiteral("seed"))) {
        bool ok = false;
        config.seed = parser.value(QStringLiteral("seed")).toULongLong(&ok);
        if (!ok)
            return usageError(parser, QStringLiteral("synth"), QStringLiteral("--seed: expected a non-negative integer"));
    }
    config.videos = !parser.isSet(QStringLiteral("no-video"));
    for (const IntKnob &k : kIntKnobs)
        if (!intOption(parser, QLatin1String(k.name), k.min, k.max, &(config.*k.field)))
            return 2;
    for (const DoubleKnob &k : kDoubleKnobs)
        if (!doubleOption(parser, QLatin1String(k.name), k.min, k.max, &(config.*k.field)))
            return 2;
    int threads = 0;
    if (!intOption(parser, QStringLiteral("threads"), 1, 256, &threads))
        return 2;
    if (config.handTrain + config.handVal + config.robotTrain + config.robotVal + config.robotTest + config.robotCal == 0)
        return usageError(parser, QStringLiteral("synth"), QStringLiteral("every split is empty: nothing to generate"));

    installInterruptHandler();
    QElapsedTimer timer;
    timer.start();
    const QString outDir = parser.value(QStringLiteral("out"));
    const Synthesizer synth(config);
    err() << "xtas synth: writing " << outDir << (config.videos ? " (with videos)" : " (no videos)") << "\n";
    err().flush();
    const auto progress = [&](const SynthProgress &p) {
        const double elapsed = timer.elapsed() / 1000.0;
        const double eta = p.done > 0 ? elapsed * (p.total - p.done) / p.done : 0.0;
        err() << QStringLiteral("[%1/%2] %3  elapsed %4, ETA %5\n")
                     .arg(p.done, QString::number(p.total).size()).arg(p.total).arg(p.stream, formatSeconds(elapsed), formatSeconds(eta));
        err().flush();
    };
    Expected<Dataset> ds = synth.run(outDir, progress, &interruptFlag(), threads);
    if (!ds) {
        err() << "xtas synth: " << ds.error() << "\n";
        err().flush();
        return interruptFlag().load() ? 130 : 1;
    }
    qint64 frames = 0;
    for (const StreamRef &r : ds->allStreams())
        frames += ds->stream(r).frames;
    out() << QStringLiteral("%1: %2 demonstrations, %3 streams, %4 frames in %5\n")
                 .arg(ds->root).arg(ds->demonstrations.size()).arg(ds->streamCount()).arg(frames)
                 .arg(formatSeconds(timer.elapsed() / 1000.0));
    out().flush();
    return 0;
}

} // namespace xtas::cli
