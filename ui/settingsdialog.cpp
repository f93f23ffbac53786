#include "settingsdialog.h"

#include "annotation/annotationworkspace.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QLabel>
#include <QLineEdit>
#include <QSpinBox>
#include <QThread>
#include <QVBoxLayout>

namespace xtas {

SettingsDialog::SettingsDialog(const WorkbenchSettings &settings, QWidget *parent)
    : QDialog(parent), m_base(settings), m_endpoint(new QLineEdit(settings.vlm.endpoint)), m_model(new QLineEdit(settings.vlm.model)),
      m_maxTokens(new QSpinBox), m_temperature(new QDoubleSpinBox), m_timeout(new QSpinBox), m_threads(new QSpinBox),
      m_autosave(new QSpinBox), m_language(new QComboBox), m_annotator(new QLineEdit(settings.annotator))
{
    setWindowTitle(tr("Settings"));
    m_endpoint->setPlaceholderText(QStringLiteral("http://127.0.0.1:8000/v1"));
    m_model->setPlaceholderText(QStringLiteral("Qwen/Qwen2.5-VL-7B-Instruct"));
    m_maxTokens->setRange(1, 4096);
    m_maxTokens->setValue(settings.vlm.maxTokens);
    m_temperature->setRange(0.0, 2.0);
    m_temperature->setSingleStep(0.1);
    m_temperature->setValue(settings.vlm.temperature);
    m_timeout->setRange(1, 3600);
    m_timeout->setSuffix(tr(" s"));
    m_timeout->setValue(settings.vlm.timeoutMs / 1000);
    m_threads->setRange(0, 1024);
    m_threads->setSpecialValueText(tr("all cores (%1)").arg(QThread::idealThreadCount()));
    m_threads->setValue(settings.threads);
    m_autosave->setRange(0, 3600);
    m_autosave->setSuffix(tr(" s"));
    m_autosave->setSpecialValueText(tr("off"));
    m_autosave->setValue(settings.autosaveSeconds);
    m_language->addItem(tr("System default"), QString());
    for (const auto &[code, name] : WorkbenchSettings::languages())
        m_language->addItem(name, code);
    m_language->setCurrentIndex(std::max(0, m_language->findData(settings.language)));
    const QString login = AnnotationWorkspace::loginName();
    m_annotator->setPlaceholderText(login.isEmpty() ? tr("your name (no login name is set)") : tr("empty: the login name, %1").arg(login));
    m_annotator->setToolTip(tr("Recorded as the author of every segment you edit"));

    auto *vlm = new QGroupBox(tr("Vision-language model (OpenAI-compatible server)"));
    auto *vlmForm = new QFormLayout(vlm);
    vlmForm->addRow(tr("Endpoint"), m_endpoint);
    vlmForm->addRow(tr("Model"), m_model);
    vlmForm->addRow(tr("Max answer tokens"), m_maxTokens);
    vlmForm->addRow(tr("Temperature"), m_temperature);
    vlmForm->addRow(tr("Timeout"), m_timeout);
    const bool hasKey = !qEnvironmentVariableIsEmpty("XTAS_VLM_API_KEY");
    auto *key = new QLabel(hasKey ? tr("API key: taken from XTAS_VLM_API_KEY (set).")
                                  : tr("API key: set XTAS_VLM_API_KEY in the environment if the server needs one; it is never stored."));
    key->setWordWrap(true);
    vlmForm->addRow(key);
    auto *general = new QGroupBox(tr("General"));
    auto *generalForm = new QFormLayout(general);
    generalForm->addRow(tr("Annotator"), m_annotator);
    generalForm->addRow(tr("Torch threads"), m_threads);
    generalForm->addRow(tr("Autosave every"), m_autosave);
    generalForm->addRow(tr("Language (after restart)"), m_language);
    auto *buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
    connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    auto *layout = new QVBoxLayout(this);
    layout->addWidget(vlm);
    layout->addWidget(general);
    layout->addWidget(buttons);
}

WorkbenchSettings SettingsDialog::settings() const
{
    WorkbenchSettings s = m_base;
    s.vlm.endpoint = m_endpoint->text().trimmed();
    s.vlm.model = m_model->text().trimmed();
    s.vlm.maxTokens = m_maxTokens->value();
    s.vlm.temperature = m_temperature->value();
    s.vlm.timeoutMs = m_timeout->value() * 1000;
    s.threads = m_threads->value();
    s.autosaveSeconds = m_autosave->value();
    s.language = m_language->currentData().toString();
    s.annotator = m_annotator->text().trimmed();
    return s;
}

} // namespace xtas
