#pragma once
// CpgEditor: the CPG of the design (QGraphicsView), laid out as the report draws it
// (cpg_layout.h: the body's neurons in a row, a column per leg with its master ringed):
// neurons as nodes labelled by module and joint (and leg, when a gait template uses it);
// links as arrows parent -> child labelled with their parameters where a label overlaps
// nothing; a gait template's couplings as dashed arcs. A row of buttons chooses the
// model and the gait template, generates a CPG from the structure, adds a neuron (on a module's
// joint) or a link (from one neuron to another) and removes the selected one. Selecting a
// neuron or a link shows one of its parameters (those of the chosen model; for a neuron also
// the sign and offset of its servo) with its open flag, bounds and share group; Enter in a field
// (or Apply) asks for the change. The editor edits nothing itself: every change goes out as a
// request signal, which the main window applies as one undoable edit of the design (saved in the
// XML).

#include "core/cpg/model.h"
#include "core/model/robot_design.h"

#include <QWidget>
#include <optional>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QGraphicsItem;
class QGraphicsScene;
class QGraphicsView;
class QLabel;
class QLineEdit;
class QPushButton;
class QStackedWidget;
class QToolButton;

namespace roombots::widgets {

class CpgEditor : public QWidget {
    Q_OBJECT
public:
    /// What the form beside the graph shows.
    enum class Page {
        Edit,       ///< the selected neuron's or link's parameter
        AddNeuron,  ///< module and joint of a new neuron
        AddLink,    ///< from and to neurons of a new link
    };

    explicit CpgEditor(QWidget* parent = nullptr);
    ~CpgEditor() override;

    /// Shows the design's CPG; keeps the selection when it still exists.
    void setDesign(const model::RobotDesign& design);
    /// Selects the link from -> child (empty ids: none) and shows the chosen parameter.
    bool selectLink(const QString& child, const QString& from);
    /// Selects neuron id (empty: none) and shows the chosen parameter.
    bool selectNeuron(const QString& id);
    /// The selected link (child, from), empty when none.
    const QString& selectedChild() const { return child_; }
    const QString& selectedFrom() const { return from_; }
    /// The selected neuron, empty when none.
    const QString& selectedNeuron() const { return neuron_; }

    /// Shows the form for a new neuron (Add neuron) or a new link (Add link), or the edit form.
    void showPage(Page page);
    Page page() const;

    /// Number of neuron nodes, link arrows and gait template couplings drawn.
    int nodeCount() const { return nodes_; }
    int linkCount() const { return links_; }
    int gaitLinkCount() const { return gaitLinks_; }
    /// The label of the arrow from -> child ("w 1, ψ 90°"; Hopf: "k 1"), empty when none.
    QString linkLabel(const QString& child, const QString& from) const;
    /// The label of neuron id's node: module and joint ("leg_a\nJ0" for leg_a.j0), with the
    /// id first when it is not "<module>.j<joint>" ("hip_a\nbody J0"), and the leg of a gait
    /// template after the joint ("leg_c\nJ0 LH"); empty when there is no such neuron.
    QString nodeLabel(const QString& id) const;

    /// The scene and the widgets, for tests and keyboard users.
    QGraphicsScene* scene() const { return scene_; }
    /// The model ("phase", "hopf") and the gait template (item data; "" for none).
    QComboBox* modelBox() const { return model_; }
    QComboBox* gaitBox() const { return gait_; }
    /// Generate from structure: a menu of gaits (action data: the gait of symmetry::designCpg).
    QToolButton* generateButton() const { return generate_; }
    /// The buttons that open the add forms and remove the selected neuron or link.
    QToolButton* addNeuronButton() const { return addNeuron_; }
    QToolButton* addLinkButton() const { return addLink_; }
    QToolButton* removeButton() const { return remove_; }
    /// The add-neuron form: module (item data: its id), joint (0..2) and its Add button.
    QComboBox* neuronModuleBox() const { return newModule_; }
    QComboBox* neuronJointBox() const { return newJoint_; }
    QPushButton* createNeuronButton() const { return createNeuron_; }
    /// The add-link form: from and to neurons (item data: their ids) and its Add button.
    QComboBox* linkFromBox() const { return newFrom_; }
    QComboBox* linkToBox() const { return newTo_; }
    QPushButton* createLinkButton() const { return createLink_; }
    /// The edit form: the parameter edited (its name), its value, open flag, bounds, group.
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
    /// The user asked to set parameter name of neuron id to spec.
    void neuronParamRequested(const QString& id, const QString& name,
                              const roombots::cpg::ParamSpec& spec);
    /// The user asked neuron id to drive its servo with sign (1 or -1) and servoOffset [deg].
    void neuronServoRequested(const QString& id, double sign, double servoOffset);
    /// The user asked for a neuron on joint 0..2 of module.
    void addNeuronRequested(const QString& module, int joint);
    /// The user asked to remove neuron id (with its links).
    void removeNeuronRequested(const QString& id);
    /// The user asked for a link from -> child.
    void addLinkRequested(const QString& child, const QString& from);
    /// The user asked to remove the link from -> child.
    void removeLinkRequested(const QString& child, const QString& from);
    /// The user chose the CPG model called name.
    void modelRequested(const QString& name);
    /// The user chose the gait template called name (empty: none).
    void gaitRequested(const QString& name);
    /// The user asked for a CPG generated from the structure with gait (symmetry::designCpg).
    void generateRequested(const QString& gait);

private:
    void rebuild();
    void highlight();
    void fitGraph();
    void showSelected();
    void updateToolbar();
    void updateAddForms();
    void updateJointBox();
    void pickFreeJoint();
    void setBoundsEnabled();
    cpg::ParamSpec formSpec() const;
    void applyForm(bool always);
    const cpg::NeuronSpec* neuronSpec(const QString& id) const;
    const cpg::LinkSpec* linkSpec(const QString& child, const QString& from) const;
    std::vector<cpg::ParamInfo> shownParams() const;

    model::RobotDesign design_;
    QString child_, from_, neuron_;
    QString linkParam_ = QStringLiteral("phase_bias");  // last link parameter chosen
    QString neuronParam_;                               // last neuron parameter chosen
    std::optional<cpg::ParamSpec> shownSpec_;           // the form as last filled
    int nodes_ = 0, links_ = 0, gaitLinks_ = 0;
    QGraphicsScene* scene_ = nullptr;
    QGraphicsView* view_ = nullptr;
    QComboBox* model_ = nullptr;
    QComboBox* gait_ = nullptr;
    QToolButton* generate_ = nullptr;
    QToolButton* addNeuron_ = nullptr;
    QToolButton* addLink_ = nullptr;
    QToolButton* remove_ = nullptr;
    QStackedWidget* pages_ = nullptr;
    QComboBox* newModule_ = nullptr;
    QComboBox* newJoint_ = nullptr;
    QLabel* newId_ = nullptr;
    QPushButton* createNeuron_ = nullptr;
    QComboBox* newFrom_ = nullptr;
    QComboBox* newTo_ = nullptr;
    QPushButton* createLink_ = nullptr;
    QLabel* title_ = nullptr;
    QLabel* legend_ = nullptr;  // what the drawing's marks mean, for the design's model
    QComboBox* param_ = nullptr;
    QDoubleSpinBox* value_ = nullptr;
    QCheckBox* open_ = nullptr;
    QDoubleSpinBox* min_ = nullptr;
    QDoubleSpinBox* max_ = nullptr;
    QLineEdit* share_ = nullptr;
    QPushButton* apply_ = nullptr;
};

}  // namespace roombots::widgets
