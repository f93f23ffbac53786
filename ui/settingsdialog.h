#pragma once
// SettingsDialog: edits WorkbenchSettings (VLM server, threads, autosave, language, annotator). The API key
// is deliberately not a field: it is read from XTAS_VLM_API_KEY and never stored.

#include "settings/workbenchsettings.h"

#include <QDialog>

class QComboBox;
class QDoubleSpinBox;
class QLineEdit;
class QSpinBox;

namespace xtas {

class SettingsDialog : public QDialog {
    Q_OBJECT
public:
    SettingsDialog(const WorkbenchSettings &settings, QWidget *parent = nullptr);
    WorkbenchSettings settings() const;

    QLineEdit *endpointEdit() const { return m_endpoint; }
    QComboBox *languageBox() const { return m_language; }
    QSpinBox *autosaveBox() const { return m_autosave; }
    QLineEdit *annotatorEdit() const { return m_annotator; }

private:
    WorkbenchSettings m_base;
    QLineEdit *m_endpoint;
    QLineEdit *m_model;
    QSpinBox *m_maxTokens;
    QDoubleSpinBox *m_temperature;
    QSpinBox *m_timeout;
    QSpinBox *m_threads;
    QSpinBox *m_autosave;
    QComboBox *m_language;
    QLineEdit *m_annotator;
};

} // namespace xtas
