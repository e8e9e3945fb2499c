#pragma once
// SimulationSettingsDialog: the <simulation> settings of a configuration (duration, time step,
// solver, idle joints, trials, contacts, where the CPG runs and its bus), checked against the
// file's rules as they are typed.

#include "core/model/config.h"

#include <QDialog>
#include <vector>

class QCheckBox;
class QComboBox;
class QDialogButtonBox;
class QDoubleSpinBox;
class QFormLayout;
class QLabel;
class QSpinBox;

namespace roombots::widgets {

class SimulationSettingsDialog : public QDialog {
    Q_OBJECT
public:
    /// A dialog showing settings; settings() gives them back as edited.
    explicit SimulationSettingsDialog(const model::SimulationSettings& settings,
                                      QWidget* parent = nullptr);

    /// The settings as edited; a value left as shown is the original, unrounded.
    model::SimulationSettings settings() const;
    /// What is wrong with them (model::simulationSettingsProblems), empty when nothing is; OK
    /// is disabled while something is.
    QStringList problems() const;

private:
    // a number field: its box, the factor from the setting to what is shown, the setting,
    // and what the box showed at first (rounded to its decimals)
    struct NumberField {
        QDoubleSpinBox* box;
        double scale;
        double model::SimulationSettings::*member;
        double shown;
    };
    void addNumber(const QString& label, double model::SimulationSettings::*member, double scale,
                   double min, double max, int decimals, const QString& tip);
    void check();
    QDoubleSpinBox* numberBox(double model::SimulationSettings::*member) const;

    model::SimulationSettings original_;
    std::vector<NumberField> numbers_;
    QComboBox* engine_ = nullptr;
    QComboBox* solver_ = nullptr;
    QSpinBox* iterations_ = nullptr;
    QComboBox* idleJoints_ = nullptr;
    QSpinBox* trials_ = nullptr;
    QSpinBox* robustness_ = nullptr;
    QComboBox* cpg_ = nullptr;
    QCheckBox* fromRest_ = nullptr;
    QSpinBox* busSeed_ = nullptr;
    QLabel* problem_ = nullptr;
    QDialogButtonBox* buttons_ = nullptr;
    QFormLayout* form_ = nullptr;
};

}  // namespace roombots::widgets
