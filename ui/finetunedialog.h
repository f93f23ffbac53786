#pragma once
// FineTuneDialog: the options of a fine-tuning run (source bundle, domain and split, validation
// split, epochs, seed, how dropout masks are drawn, output folder, the split to calibrate the
// result on), turned into the arguments of `xtas train` and of the `xtas calibrate` that follows it.

#include "data/dataset.h"

#include <QDialog>

class QComboBox;
class QLineEdit;
class QSpinBox;

namespace xtas {

class FineTuneDialog : public QDialog {
    Q_OBJECT
public:
    FineTuneDialog(const Dataset &dataset, const QString &sourceBundle, int threads, QWidget *parent = nullptr);

    // Arguments after "xtas": train --data ... --out ...
    QStringList arguments() const;
    // `xtas calibrate` of the trained bundle on the chosen calibration split; empty when none is chosen.
    QStringList calibrationArguments() const;
    QString outputBundle() const;
    QString validate() const; // empty when the options can run, else what is wrong

    QLineEdit *sourceEdit() const { return m_source; }
    QComboBox *splitBox() const { return m_split; }
    QComboBox *valBox() const { return m_val; }
    QComboBox *calibrationBox() const { return m_cal; }
    QSpinBox *epochsBox() const { return m_epochs; }
    QSpinBox *seedBox() const { return m_seed; }
    QComboBox *dropoutMasksBox() const { return m_masks; }
    QLineEdit *outputEdit() const { return m_output; }

private:
    QString m_root;
    QStringList m_splits;
    int m_threads;
    QLineEdit *m_source;
    QComboBox *m_domain;
    QComboBox *m_split;
    QComboBox *m_val;
    QComboBox *m_cal;
    QSpinBox *m_epochs;
    QSpinBox *m_seed;
    QComboBox *m_masks;
    QLineEdit *m_output;
};

} // namespace xtas
