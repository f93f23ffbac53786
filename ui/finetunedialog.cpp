#include "finetunedialog.h"

#include <QComboBox>
#include <QDateTime>
#include <QDialogButtonBox>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QPushButton>
#include <QRegularExpression>
#include <QSpinBox>
#include <QVBoxLayout>

namespace xtas {

FineTuneDialog::FineTuneDialog(const Dataset &dataset, const QString &sourceBundle, int threads, QWidget *parent)
    : QDialog(parent), m_root(dataset.root), m_splits(dataset.splitNames()), m_threads(threads), m_source(new QLineEdit(sourceBundle)),
      m_domain(new QComboBox), m_split(new QComboBox), m_val(new QComboBox), m_cal(new QComboBox), m_epochs(new QSpinBox), m_seed(new QSpinBox), m_masks(new QComboBox),
      m_output(new QLineEdit)
{
    setWindowTitle(tr("Fine-tune a Model"));
    m_source->setPlaceholderText(tr("(none: train from scratch)"));
    auto *browse = new QPushButton(tr("Browse..."));
    connect(browse, &QPushButton::clicked, this, [this] {
        const QString dir = QFileDialog::getExistingDirectory(this, tr("Source Model Bundle"), m_source->text().isEmpty() ? m_root : m_source->text());
        if (!dir.isEmpty())
            m_source->setText(dir);
    });
    auto *sourceRow = new QHBoxLayout;
    sourceRow->addWidget(m_source, 1);
    sourceRow->addWidget(browse);
    m_domain->addItem(tr("robot"), QStringLiteral("robot"));
    m_domain->addItem(tr("hand"), QStringLiteral("hand"));
    const auto fillSplits = [this] {
        const QString domain = m_domain->currentData().toString();
        m_split->clear();
        m_val->clear();
        m_val->addItem(tr("(no validation)"), QString());
        for (const QString &s : m_splits)
            if (s.startsWith(domain + QLatin1Char('_'))) {
                m_split->addItem(s, s);
                m_val->addItem(s, s);
            }
        const int train = m_split->findData(domain + QStringLiteral("_train"));
        if (train >= 0)
            m_split->setCurrentIndex(train);
        const int val = m_val->findData(domain + QStringLiteral("_val"));
        if (val >= 0)
            m_val->setCurrentIndex(val);
        // Without calibration the bundle has no conformal sets (no set-size track, no set-safe).
        m_cal->clear();
        m_cal->addItem(tr("(do not calibrate)"), QString());
        for (const QString &s : m_splits)
            if (s.startsWith(domain + QLatin1Char('_')))
                m_cal->addItem(s, s);
        const int cal = m_cal->findData(domain + QStringLiteral("_cal"));
        if (cal >= 0)
            m_cal->setCurrentIndex(cal);
    };
    connect(m_domain, &QComboBox::currentIndexChanged, this, fillSplits);
    fillSplits();
    m_epochs->setRange(1, 10000);
    m_epochs->setValue(sourceBundle.isEmpty() ? 100 : 30);
    m_seed->setRange(0, 2147483647);
    m_seed->setValue(42);
    // Left to xtas train by default: a fine-tuning run draws them as its source did, else torch's.
    m_masks->addItem(QString(), QString());
    const auto nameDefault = [this] { m_masks->setItemText(0, m_source->text().trimmed().isEmpty() ? tr("torch (default)") : tr("as the source bundle")); };
    connect(m_source, &QLineEdit::textChanged, this, nameDefault);
    nameDefault();
    m_masks->addItem(tr("torch"), QStringLiteral("torch"));
    m_masks->addItem(tr("fast (cheaper on CPU)"), QStringLiteral("fast"));
    m_masks->setToolTip(tr("How training draws its dropout masks: torch's, or fast 16-bit draws that make training on a CPU "
                           "faster (README, Benchmarks)"));
    // "hand-ft-20261217-0930" fine-tuned again is "hand-ft-<now>", not "hand-ft-...-ft-<now>".
    QString stem = sourceBundle.isEmpty() ? QStringLiteral("model") : QFileInfo(sourceBundle).fileName();
    stem.remove(QRegularExpression(QStringLiteral("(-ft-\\d{8}-\\d{4})+$")));
    m_output->setText(QDir(m_root).filePath(QStringLiteral("models/%1-ft-%2").arg(stem, QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-HHmm")))));
    auto *form = new QFormLayout;
    form->addRow(tr("Source bundle"), sourceRow);
    form->addRow(tr("Domain"), m_domain);
    form->addRow(tr("Training split"), m_split);
    form->addRow(tr("Validation split"), m_val);
    form->addRow(tr("Calibrate on"), m_cal);
    form->addRow(tr("Epochs"), m_epochs);
    form->addRow(tr("Seed"), m_seed);
    form->addRow(tr("Dropout masks"), m_masks);
    form->addRow(tr("Output bundle"), m_output);
    auto *buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
    buttons->button(QDialogButtonBox::Ok)->setText(tr("Start"));
    connect(buttons, &QDialogButtonBox::accepted, this, [this] {
        if (const QString bad = validate(); !bad.isEmpty())
            QMessageBox::warning(this, tr("Cannot start"), bad);
        else
            accept();
    });
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    auto *layout = new QVBoxLayout(this);
    layout->addLayout(form);
    layout->addWidget(new QLabel(tr("The run is `xtas train` in the background; its curves and log are in the Jobs panel.")));
    layout->addWidget(buttons);
}

QString FineTuneDialog::outputBundle() const { return m_output->text().trimmed(); }

QString FineTuneDialog::validate() const
{
    if (m_split->currentData().toString().isEmpty())
        return tr("The dataset has no %1 split to train on.").arg(m_domain->currentData().toString());
    const QString train = m_split->currentData().toString();
    if (m_val->currentData().toString() == train)
        return tr("The validation split is the training split; choose another one (or none).");
    if (m_cal->currentData().toString() == train)
        return tr("Calibrating on the training split would make the prediction sets too small; choose another split.");
    if (!m_source->text().trimmed().isEmpty() && !QFileInfo::exists(QDir(m_source->text().trimmed()).filePath(QStringLiteral("model.json"))))
        return tr("%1 is not a model bundle (no model.json).").arg(m_source->text().trimmed());
    if (outputBundle().isEmpty())
        return tr("Choose an output folder.");
    if (QFileInfo::exists(QDir(outputBundle()).filePath(QStringLiteral("model.json"))))
        return tr("%1 already holds a model; choose another output folder.").arg(outputBundle());
    return {};
}

QStringList FineTuneDialog::arguments() const
{
    QStringList args{QStringLiteral("train"), QStringLiteral("--data"), m_root, QStringLiteral("--domain"), m_domain->currentData().toString(),
                     QStringLiteral("--split"), m_split->currentData().toString()};
    if (!m_val->currentData().toString().isEmpty())
        args << QStringLiteral("--val") << m_val->currentData().toString();
    if (!m_source->text().trimmed().isEmpty())
        args << QStringLiteral("--init") << m_source->text().trimmed();
    args << QStringLiteral("--epochs") << QString::number(m_epochs->value()) << QStringLiteral("--seed") << QString::number(m_seed->value());
    if (const QString masks = m_masks->currentData().toString(); !masks.isEmpty())
        args << QStringLiteral("--dropout-masks") << masks;
    if (m_threads > 0)
        args << QStringLiteral("--threads") << QString::number(m_threads);
    args << QStringLiteral("--out") << outputBundle();
    return args;
}

QStringList FineTuneDialog::calibrationArguments() const
{
    const QString cal = m_cal->currentData().toString();
    if (cal.isEmpty())
        return {};
    // The temperature is fitted on the validation split when there is one, else on the calibration split.
    const QString val = m_val->currentData().toString().isEmpty() ? cal : m_val->currentData().toString();
    QStringList args{QStringLiteral("calibrate"), QStringLiteral("--model"), outputBundle(), QStringLiteral("--data"), m_root,
                     QStringLiteral("--val"), val, QStringLiteral("--cal"), cal};
    if (m_threads > 0)
        args << QStringLiteral("--threads") << QString::number(m_threads);
    return args;
}

} // namespace xtas
