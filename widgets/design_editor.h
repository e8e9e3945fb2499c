#pragma once
// DesignEditor: every edit the studio makes to a design, as one undoable step each of a
// DesignDocument, named after what it does ("Delete leg_a and 2 modules below it"). The
// panels ask for edits by signals; the main window calls these. Each returns the outcome and
// reports it once by reported(): what was done, or why it was refused, in words a user can act
// on. Testable without a window.

#include "core/model/config.h"
#include "core/model/subtree.h"

#include <Eigen/Core>
#include <QObject>
#include <QStringList>
#include <array>

namespace roombots::cpg {
struct ParamSpec;
}

namespace roombots::widgets {

class DesignDocument;

class DesignEditor : public QObject {
    Q_OBJECT
public:
    explicit DesignEditor(DesignDocument* document, QObject* parent = nullptr);

    // ---- modules

    model::EditResult rename(const QString& id, const QString& name);
    /// Joint 0..2 of module id [deg]; consecutive moves of one joint are one undo step.
    model::EditResult setJoint(const QString& id, int joint, double degrees);
    model::EditResult setRotation(const QString& id, int rotation);
    /// The root module's pose; consecutive moves are one undo step.
    model::EditResult setRootPose(const model::RootPose& pose);
    /// Attaches a new module newId at parentFace of parent by its face childFace.
    model::EditResult attach(const QString& parent, model::Face parentFace, const QString& newId,
                             model::Face childFace, int rotation, const QString& name);
    /// Deletes module id and everything below it (one step); the report names what went.
    model::EditResult removeSubtree(const QString& id);
    /// The modules a removeSubtree(id) would delete besides id, in design order.
    QStringList modulesBelow(const QString& id) const;
    /// Sets every module's joints (by module index [deg]), e.g. the most symmetric posture.
    model::EditResult applyPosture(const std::vector<std::array<double, 3>>& joints);
    /// Sets the configuration's open parameters (sim::parameterSpace order), e.g. the best
    /// point of an optimization.
    model::EditResult applyParameters(const Eigen::VectorXd& parameters);
    /// Replaces the design and the simulation settings with those of learned (a robot made
    /// ready to learn, sim::learningConfig(), with its learned gait): one undo step.
    model::EditResult applyLearned(const model::RobotConfig& learned);
    /// Moves the robot up or down so that its lowest part touches the ground (one undo step;
    /// nothing when it already does).
    model::EditResult placeOnGround();

    // ---- copy, paste, mirror

    /// Copies module id's subtree (with its neurons) to the editor's clipboard; false when
    /// there is nothing to copy (no such module, or the root: it has no connection to paste).
    bool copy(const QString& id);
    /// Whether something was copied.
    bool canPaste() const { return !clipboard_.isEmpty(); }
    /// The id of the copied subtree's root, or empty.
    QString copiedModule() const;
    /// Pastes the copied subtree at the free face of parent; *ids receives the new modules.
    model::EditResult paste(const QString& parent, model::Face face, QStringList* ids = nullptr);
    /// Pastes a copy of module id's subtree where a symmetry of the robot maps it
    /// (symmetry::mirrorSubtree); the report says where.
    model::EditResult mirror(const QString& id, QStringList* ids = nullptr);

    // ---- the CPG

    model::EditResult setLinkParam(const QString& child, const QString& from, const QString& name,
                                   const cpg::ParamSpec& spec);
    model::EditResult setNeuronParam(const QString& id, const QString& name,
                                     const cpg::ParamSpec& spec);
    model::EditResult setNeuronServo(const QString& id, double sign, double servoOffset);
    /// A neuron on joint of module; *id receives its id.
    model::EditResult addNeuron(const QString& module, int joint, QString* id = nullptr);
    model::EditResult removeNeuron(const QString& id);
    model::EditResult addLink(const QString& child, const QString& from);
    model::EditResult removeLink(const QString& child, const QString& from);
    model::EditResult setCpgModel(const QString& name);
    /// A gait template (empty: none).
    model::EditResult setCpgGait(const QString& gait);
    /// The CPG generated from the structure (symmetry::designCpg) with gait.
    model::EditResult generateCpg(const QString& gait);

Q_SIGNALS:
    /// The outcome of an edit: done (refused false) or refused, in a sentence.
    void reported(const QString& message, bool refused);

private:
    using Edit = std::function<model::EditResult(model::RobotDesign&)>;
    /// One undoable edit called text; reports done or refusal ("refusal: reason").
    model::EditResult apply(const QString& text, const QString& refusal, const Edit& edit,
                            const QString& mergeKey = QString(), const QString& done = QString());

    DesignDocument* document_;
    model::Subtree clipboard_;
};

}  // namespace roombots::widgets
