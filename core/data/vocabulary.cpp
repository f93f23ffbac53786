#include "data/vocabulary.h"

#include "common/atomicfile.h"
#include "common/textio.h"

#include <QSet>
#include <QStringDecoder>

#include <cmath>

namespace xtas {

Vocabulary::Vocabulary(const QStringList &names) : m_names(names)
{
    for (int i = 0; i < m_names.size(); ++i)
        m_ids.insert(m_names[i], i);
}

Vocabulary Vocabulary::toyCarAssembly()
{
    // Order follows the assembly: chassis, axles, wheels, bolts, battery, body, inspection.
    Vocabulary v({QStringLiteral("idle"),
                  QStringLiteral("pick_chassis"),     QStringLiteral("place_chassis"),
                  QStringLiteral("pick_axle"),        QStringLiteral("insert_axle"),
                  QStringLiteral("pick_wheel"),       QStringLiteral("mount_wheel"),
                  QStringLiteral("pick_bolt"),        QStringLiteral("insert_bolt"),
                  QStringLiteral("pick_screwdriver"), QStringLiteral("screw_bolt"),
                  QStringLiteral("place_screwdriver"),
                  QStringLiteral("pick_battery"),     QStringLiteral("insert_battery"),
                  QStringLiteral("close_cover"),
                  QStringLiteral("pick_body"),        QStringLiteral("align_body"),
                  QStringLiteral("place_body"),       QStringLiteral("fasten_clip"),
                  QStringLiteral("flip_car"),         QStringLiteral("inspect_car"),
                  QStringLiteral("adjust_part")});
    auto ids = [&v](std::initializer_list<const char *> names) {
        std::vector<int> out;
        for (const char *n : names)
            out.push_back(v.id(QString::fromLatin1(n)));
        return out;
    };
    v.setSteps({
        {QStringLiteral("idle"), ids({"idle"})},
        {QStringLiteral("chassis"), ids({"pick_chassis", "place_chassis"})},
        {QStringLiteral("axles"), ids({"pick_axle", "insert_axle"})},
        {QStringLiteral("wheels"), ids({"pick_wheel", "mount_wheel", "flip_car"})},
        {QStringLiteral("bolts"), ids({"pick_bolt", "insert_bolt", "pick_screwdriver", "screw_bolt",
                                       "place_screwdriver"})},
        {QStringLiteral("battery"), ids({"pick_battery", "insert_battery", "close_cover"})},
        {QStringLiteral("body"), ids({"pick_body", "align_body", "place_body", "fasten_clip"})},
        {QStringLiteral("inspection"), ids({"inspect_car", "adjust_part"})},
    });
    return v;
}

Expected<Vocabulary> Vocabulary::readMapping(const QString &path)
{
    auto bytes = readWholeFile(path);
    if (!bytes)
        return Error{bytes.error()};
    return parseMapping(*bytes, path);
}

Expected<Vocabulary> Vocabulary::parseMapping(const QByteArray &text, const QString &fileName)
{
    QStringList names;
    QSet<QString> seen;
    const TextLines lines = splitLines(text);
    for (int i = 0; i < int(lines.lines.size()); ++i) {
        const int lineNo = i + 1;
        // Decoded strictly: a replaced byte would make a class no label file can name, and the
        // label files would be blamed for it.
        QStringDecoder utf8(QStringDecoder::Utf8, QStringDecoder::Flag::Stateless);
        const QString line = QString(utf8.decode(lines.lines[i])).trimmed();
        if (utf8.hasError())
            return makeError(QStringLiteral("%1:%2: not valid UTF-8 text (the mapping must be UTF-8)").arg(fileName).arg(lineNo));
        if (line.isEmpty()) {
            if (i + 1 == int(lines.lines.size()))
                break;
            return makeError(QStringLiteral("%1:%2: empty line in the mapping").arg(fileName).arg(lineNo));
        }
        const int space = line.indexOf(QLatin1Char(' '));
        if (space < 0)
            return makeError(QStringLiteral("%1:%2: expected \"<id> <name>\", got \"%3\"")
                                 .arg(fileName).arg(lineNo).arg(excerpt(line)));
        bool okId = false;
        const int id = line.left(space).toInt(&okId);
        const QString name = line.mid(space + 1).trimmed();
        if (!okId)
            return makeError(QStringLiteral("%1:%2: the id \"%3\" is not an integer")
                                 .arg(fileName).arg(lineNo).arg(excerpt(line.left(space))));
        if (id != names.size())
            return makeError(QStringLiteral("%1:%2: expected id %3, got %4 (ids must run 0, 1, 2, ... in order)")
                                 .arg(fileName).arg(lineNo).arg(names.size()).arg(id));
        if (name.contains(QLatin1Char(' ')) || name.isEmpty())
            return makeError(QStringLiteral("%1:%2: the class name \"%3\" must be one word")
                                 .arg(fileName).arg(lineNo).arg(excerpt(name)));
        if (seen.contains(name)) // a set: 50k classes were quadratic with a list
            return makeError(QStringLiteral("%1:%2: the class name \"%3\" appears twice")
                                 .arg(fileName).arg(lineNo).arg(excerpt(name)));
        seen.insert(name);
        names.append(name);
    }
    if (names.isEmpty())
        return makeError(QStringLiteral("%1: the mapping holds no classes").arg(fileName));
    return Vocabulary(names);
}

QByteArray Vocabulary::mappingText() const
{
    QByteArray out;
    for (int i = 0; i < m_names.size(); ++i)
        out += QByteArray::number(i) + ' ' + m_names[i].toUtf8() + '\n';
    return out;
}

Expected<void> Vocabulary::writeMapping(const QString &path) const
{
    return writeFileAtomically(path, mappingText());
}

QString Vocabulary::name(int id) const
{
    return id >= 0 && id < m_names.size() ? m_names[id] : QString();
}

QString Vocabulary::displayName(int id) const
{
    if (auto it = m_display.constFind(id); it != m_display.constEnd())
        return *it;
    QString n = name(id);
    n.replace(QLatin1Char('_'), QLatin1Char(' '));
    if (!n.isEmpty())
        n[0] = n[0].toUpper();
    return n;
}

void Vocabulary::setDisplayName(int id, const QString &display) { m_display.insert(id, display); }

QColor Vocabulary::color(int id) const
{
    if (auto it = m_colors.constFind(id); it != m_colors.constEnd())
        return *it;
    return defaultClassColor(id);
}

void Vocabulary::setColor(int id, const QColor &color) { m_colors.insert(id, color); }

bool Vocabulary::isBackground(int id) const { return m_background.contains(name(id)); }

std::vector<bool> Vocabulary::backgroundMask() const
{
    std::vector<bool> mask(std::size_t(size()), false);
    for (int c = 0; c < size(); ++c)
        mask[std::size_t(c)] = isBackground(c);
    return mask;
}

std::vector<TaskStep> Vocabulary::steps() const
{
    if (!m_steps.empty())
        return m_steps;
    std::vector<TaskStep> out;
    for (int i = 0; i < m_names.size(); ++i)
        out.push_back({m_names[i], {i}});
    return out;
}

int Vocabulary::stepOf(int id) const
{
    const auto all = steps();
    for (int s = 0; s < int(all.size()); ++s)
        for (int a : all[s].actions)
            if (a == id)
                return s;
    return -1;
}

QColor defaultClassColor(int id)
{
    if (id < 0)
        return QColor(200, 200, 200);
    // Golden-ratio hue steps keep neighbouring ids apart; alternate lightness for more contrast.
    const double hue = std::fmod(0.11 + id * 0.618033988749895, 1.0);
    const double value = (id % 2 == 0) ? 0.92 : 0.72;
    const double saturation = (id % 3 == 0) ? 0.55 : 0.75;
    return QColor::fromHsvF(float(hue), float(saturation), float(value));
}

} // namespace xtas
