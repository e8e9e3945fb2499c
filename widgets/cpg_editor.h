#pragma once
// CpgEditor: the CPG graph of the design (QGraphicsView): neurons as nodes labelled by id,
// module and joint; links as arrows parent -> child labelled with weight and phase bias.
// Selecting a link shows one of its parameters (phase bias or weight) with its open flag,
// bounds and share group; the change goes out as linkParamRequested(), which the main window
// applies as one undoable edit of the design (saved in the XML with it).

#include "core/model/robot_design.h"

#include <QWidget>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QGraphicsScene;
class QGraphicsView;
class QLabel;
class QLineEdit;
class QPushButton;

namespace roombots::widgets {

class CpgEditor : public QWidget {
    Q_OBJECT
public:
    explicit CpgEditor(QWidget* parent = nullptr);

    /// Shows the design's CPG; keeps the selected link when it still exists.
    void setDesign(const model::RobotDesign& design);
    /// Selects the link from -> child (empty ids: none) and shows the chosen parameter.
    bool selectLink(const QString& child, const QString& from);
    /// The selected link (child, from), empty when none.
    const QString& selectedChild() const { return child_; }
    const QString& selectedFrom() const { return from_; }

    /// Number of neuron nodes and link arrows drawn.
    int nodeCount() const { return nodes_; }
    int linkCount() const { return links_; }
    /// The label of the arrow from -> child ("w 1, ψ 90°"), empty when there is none.
    QString linkLabel(const QString& child, const QString& from) const;

    /// The scene and the widgets, for tests and keyboard users.
    QGraphicsScene* scene() const { return scene_; }
    /// The link parameter edited ("phase_bias" or "weight") and its value.
    QComboBox* paramBox() const { return param_; }
    QDoubleSpinBox* valueBox() const { return value_; }
    QCheckBox* openBox() const { return open_; }
    QDoubleSpinBox* minBox() const { return min_; }
    QDoubleSpinBox* maxBox() const { return max_; }
    QLineEdit* shareEdit() const { return share_; }
    QPushButton* applyButton() const { return apply_; }

Q_SIGNALS:
    /// The user asked to set parameter name of the link from -> child to spec.
    void linkParamRequested(const QString& child, const QString& from, const QString& name,
                            const roombots::cpg::ParamSpec& spec);

private:
    void rebuild();
    void showSelected();

    model::RobotDesign design_;
    QString child_, from_;
    int nodes_ = 0, links_ = 0;
    QGraphicsScene* scene_ = nullptr;
    QGraphicsView* view_ = nullptr;
    QLabel* title_ = nullptr;
    QComboBox* param_ = nullptr;
    QDoubleSpinBox* value_ = nullptr;
    QCheckBox* open_ = nullptr;
    QDoubleSpinBox* min_ = nullptr;
    QDoubleSpinBox* max_ = nullptr;
    QLineEdit* share_ = nullptr;
    QPushButton* apply_ = nullptr;
};

}  // namespace roombots::widgets
