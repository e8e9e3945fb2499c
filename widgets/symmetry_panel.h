#pragma once
// SymmetryPanel: the structure analysis of seed chapter 4 (core/symmetry) for the edited
// design: body/effector roles, automorphism generators, symmetric module pairs, and the most
// symmetric posture, which the main window applies as one undoable edit.

#include "core/symmetry/analysis.h"

#include <QWidget>
#include <optional>

class QLabel;
class QListWidget;
class QPushButton;

namespace roombots::widgets {

class SymmetryPanel : public QWidget {
    Q_OBJECT
public:
    explicit SymmetryPanel(QWidget* parent = nullptr);

    /// The design to analyse; a new design clears the previous results.
    void setDesign(const model::RobotDesign& design);
    /// Runs the analysis (small robots: a fraction of a second); false with the message
    /// shown when it fails.
    bool analyse();
    /// The last analysis, if it is current.
    const std::optional<symmetry::StructureAnalysis>& analysis() const { return analysis_; }

    /// The widgets, for tests and keyboard users.
    QPushButton* analyseButton() const { return analyse_; }
    QPushButton* applyButton() const { return apply_; }
    QListWidget* pairList() const { return pairs_; }
    QListWidget* generatorList() const { return generators_; }

Q_SIGNALS:
    /// The modules of the selected pair (the same id twice for a module against itself);
    /// empty ids when the selection is cleared.
    void pairSelected(const QString& a, const QString& b);
    /// Roles by module index (true: effector) after an analysis; empty when cleared.
    void rolesChanged(const std::vector<bool>& effector);
    /// The user asked to apply the most symmetric posture (joints by module index [deg]).
    void applyPostureRequested(const std::vector<std::array<double, 3>>& joints);

private:
    model::RobotDesign design_;
    std::optional<symmetry::StructureAnalysis> analysis_;
    QLabel* summary_ = nullptr;
    QListWidget* generators_ = nullptr;
    QListWidget* pairs_ = nullptr;
    QPushButton* analyse_ = nullptr;
    QPushButton* apply_ = nullptr;
};

}  // namespace roombots::widgets
