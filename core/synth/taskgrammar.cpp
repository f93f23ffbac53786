#include "synth/taskgrammar.h"

#include <QJsonObject>

#include <algorithm>
#include <cmath>

namespace xtas {

namespace {

// Mean durations in frames at 15 fps for a human hand: picks are quick, insertions and screwing
// take longer, inspection longest.
struct DurationEntry {
    const char *name;
    double frames;
};
constexpr DurationEntry kDurations[] = {
    {"idle", 30},          {"pick_chassis", 40},     {"place_chassis", 45},     {"pick_axle", 36},
    {"insert_axle", 60},   {"pick_wheel", 34},       {"mount_wheel", 55},       {"pick_bolt", 32},
    {"insert_bolt", 42},   {"pick_screwdriver", 38}, {"screw_bolt", 70},        {"place_screwdriver", 34},
    {"pick_battery", 34},  {"insert_battery", 52},   {"close_cover", 42},       {"pick_body", 40},
    {"align_body", 45},    {"place_body", 50},       {"fasten_clip", 40},       {"flip_car", 48},
    {"inspect_car", 70},   {"adjust_part", 38},
};

} // namespace

TaskGrammar::TaskGrammar(const Vocabulary &vocabulary, const SynthConfig &config)
    : m_vocab(vocabulary), m_config(config), m_meanDuration(std::size_t(vocabulary.size()), 40.0)
{
    for (const DurationEntry &e : kDurations) {
        const int i = id(e.name);
        if (i >= 0)
            m_meanDuration[std::size_t(i)] = e.frames;
    }
}

int TaskGrammar::id(const char *name) const { return m_vocab.id(QString::fromLatin1(name)); }

double TaskGrammar::meanDuration(int action) const
{
    return action >= 0 && action < int(m_meanDuration.size()) ? m_meanDuration[std::size_t(action)] : 40.0;
}

std::vector<std::vector<int>> TaskGrammar::sampleSteps(Rng &rng, std::vector<InjectedMistake> *mistakes, std::vector<QString> *stepNames) const
{
    std::vector<std::vector<int>> steps;
    const auto step = [&](const QString &name, std::vector<int> actions) {
        stepNames->push_back(name);
        steps.push_back(std::move(actions));
    };
    step(QStringLiteral("chassis"), {id("pick_chassis"), id("place_chassis")});
    step(QStringLiteral("axles"), {id("pick_axle"), id("insert_axle"), id("pick_axle"), id("insert_axle")});
    std::vector<int> wheels;
    for (int w = 0; w < 4; ++w) {
        wheels.insert(wheels.end(), {id("pick_wheel"), id("mount_wheel")});
        if (w == 1 && rng.chance(0.5))
            wheels.push_back(id("flip_car")); // turn the car to reach the other side
    }
    step(QStringLiteral("wheels"), wheels);
    std::vector<int> bolts{id("pick_screwdriver")};
    const int boltCount = 2 + rng.below(3);
    for (int b = 0; b < boltCount; ++b)
        bolts.insert(bolts.end(), {id("pick_bolt"), id("insert_bolt"), id("screw_bolt")});
    bolts.push_back(id("place_screwdriver"));
    step(QStringLiteral("bolts"), bolts);
    if (rng.chance(0.75))
        step(QStringLiteral("battery"), {id("pick_battery"), id("insert_battery"), id("close_cover")});
    std::vector<int> body{id("pick_body")};
    if (rng.chance(0.6))
        body.push_back(id("align_body"));
    body.push_back(id("place_body"));
    for (int c = 1 + rng.below(2); c > 0; --c)
        body.push_back(id("fasten_clip"));
    step(QStringLiteral("body"), body);
    std::vector<int> inspection{id("inspect_car")};
    if (rng.chance(0.3))
        inspection.insert(inspection.end(), {id("adjust_part"), id("inspect_car")});
    step(QStringLiteral("inspection"), inspection);
    // Operators sometimes put the battery in before the bolts: a valid alternative order.
    const auto battery = std::find(stepNames->begin(), stepNames->end(), QStringLiteral("battery"));
    if (battery != stepNames->end() && rng.chance(0.3)) {
        const std::size_t b = std::size_t(battery - stepNames->begin());
        std::swap(steps[b], steps[b - 1]);
        std::swap((*stepNames)[b], (*stepNames)[b - 1]);
    }

    if (rng.chance(m_config.mistakeRate)) {
        const int kind = rng.below(3);
        // Mistakes never touch the first step (there is nothing to assemble without a chassis).
        const std::size_t s = 1 + std::size_t(rng.below(int(steps.size()) - 2));
        if (kind == 0) {
            mistakes->push_back({QStringLiteral("skipped_step"), (*stepNames)[s], s});
            steps.erase(steps.begin() + std::ptrdiff_t(s));
            stepNames->erase(stepNames->begin() + std::ptrdiff_t(s));
        } else if (kind == 1) {
            // A failed attempt: the first two actions of the step are done twice.
            std::vector<int> &a = steps[s];
            const std::vector<int> again(a.begin(), a.begin() + std::min<std::ptrdiff_t>(2, std::ptrdiff_t(a.size())));
            a.insert(a.begin() + std::ptrdiff_t(again.size()), again.begin(), again.end());
            mistakes->push_back({QStringLiteral("repeated_action"), (*stepNames)[s], s});
        } else {
            std::swap(steps[s], steps[s + 1]);
            std::swap((*stepNames)[s], (*stepNames)[s + 1]);
            mistakes->push_back({QStringLiteral("out_of_order"), (*stepNames)[s], s});
        }
    }
    return steps;
}

SampledTask TaskGrammar::sample(Rng &rng, double durationFactor) const
{
    SampledTask out;
    std::vector<QString> stepNames;
    std::vector<InjectedMistake> mistakes;
    const std::vector<std::vector<int>> steps = sampleSteps(rng, &mistakes, &stepNames);
    const int idle = id("idle");
    const double scale = durationFactor * m_config.lengthScale;
    const double shape = m_config.durationShape;
    const auto emit = [&](int action) {
        const double mean = meanDuration(action) * scale;
        const int frames = std::max(4, int(std::lround(rng.gamma(shape, mean / shape))));
        out.labels.insert(out.labels.end(), std::size_t(frames), action);
    };
    if (rng.chance(0.7))
        emit(idle);
    for (std::size_t s = 0; s < steps.size(); ++s) {
        // A mistake is located where the step it concerns starts (for a skipped step: where the
        // step that took its place starts).
        for (const InjectedMistake &m : mistakes)
            if (m.stepIndex == s)
                out.mistakes.append(QJsonObject{{QStringLiteral("type"), m.type},
                                                {QStringLiteral("step"), m.step},
                                                {QStringLiteral("frame"), int(out.labels.size())}});
        for (int action : steps[s])
            emit(action);
        if (s + 1 < steps.size() && rng.chance(m_config.idleBetweenSteps))
            emit(idle);
    }
    if (rng.chance(0.5))
        emit(idle);
    return out;
}

} // namespace xtas
