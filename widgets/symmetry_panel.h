#pragma once
// SymmetryPanel: the structure analysis of report chapter 4 (core/symmetry) for the edited
// design: the elected root and why, the body/effector roles with the 3D view's colours, and
// the two graphs side by side: the labelled structural graph (modules and how each connection
// is made) and the plain module tree; for each its group order, automorphism generators and
// the module pairs symmetric at the most symmetric posture, which the main window applies as
// one undoable edit (the outcome is shown below the button).

#include "core/symmetry/analysis.h"

#include <QWidget>
#include <optional>

class QLabel;
class QListWidget;
class QTimer;
class QPushButton;

namespace roombots::widgets {

class SymmetryPanel : public QWidget {
    Q_OBJECT
public:
    explicit SymmetryPanel(QWidget* parent = nullptr);

    /// The design to analyse; a new design clears the previous results, and once analyse()
    /// succeeded, is analysed in its turn a moment later (one analysis for a burst of edits).
    void setDesign(const model::RobotDesign& design);
    /// Runs the analysis (small robots: milliseconds); false with the message shown when it
    /// fails. From then on the results follow the design.
    bool analyse();
    /// Whether an analysis of the current design is due (after an edit).
    bool isAnalysisDue() const;
    /// The last analysis, if it is current.
    const std::optional<symmetry::StructureAnalysis>& analysis() const { return analysis_; }
    /// Shows the outcome of the last apply (e.g. the main window's report of the edit).
    void showFeedback(const QString& text);

    /// The widgets, for tests and keyboard users.
    QPushButton* analyseButton() const { return analyse_; }
    QPushButton* applyButton() const { return apply_; }
    /// The labelled graph's symmetric pairs and generators.
    QListWidget* pairList() const { return pairs_; }
    QListWidget* generatorList() const { return generators_; }
    /// The plain module tree's symmetric (effector) pairs and generators.
    QListWidget* plainPairList() const { return plainPairs_; }
    QListWidget* plainGeneratorList() const { return plainGenerators_; }
    /// The summary: root and why, roles with their colours.
    QLabel* summaryLabel() const { return summary_; }
    QLabel* feedbackLabel() const { return feedback_; }

Q_SIGNALS:
    /// The modules of the selected pair (the same id twice for a module against itself);
    /// empty ids when the selection is cleared.
    void pairSelected(const QString& a, const QString& b);
    /// The user asked to apply the most symmetric posture (joints by module index [deg]).
    void applyPostureRequested(const std::vector<std::array<double, 3>>& joints);

private:
    void fillGenerators(QListWidget* list, const symmetry::AutomorphismGroup& group);
    void fillPairs(QListWidget* list, const std::vector<symmetry::PairSymmetry>& pairs);
    QString rootExplanation() const;
    void clearResults();
    bool run();

    model::RobotDesign design_;
    std::optional<symmetry::StructureAnalysis> analysis_;
    bool live_ = false;        // analysed once: the results follow the design
    QTimer* again_ = nullptr;  // the analysis after a burst of edits
    QLabel* summary_ = nullptr;
    QLabel* labelledTitle_ = nullptr;
    QLabel* plainTitle_ = nullptr;
    QListWidget* generators_ = nullptr;
    QListWidget* pairs_ = nullptr;
    QListWidget* plainGenerators_ = nullptr;
    QListWidget* plainPairs_ = nullptr;
    QPushButton* analyse_ = nullptr;
    QPushButton* apply_ = nullptr;
    QLabel* feedback_ = nullptr;
};

}  // namespace roombots::widgets
