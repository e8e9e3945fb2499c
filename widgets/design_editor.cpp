#include "widgets/design_editor.h"

#include <QUndoStack>
#include <cmath>

#include "core/model/cpg_edit.h"
#include "core/symmetry/cpg_design.h"
#include "core/symmetry/mirror.h"
#include "core/util/error.h"
#include "sim/gait_evaluation.h"
#include "sim/learning.h"
#include "widgets/design_document.h"

namespace roombots::widgets {

DesignEditor::DesignEditor(DesignDocument* document, QObject* parent)
    : QObject(parent), document_(document) {}

model::EditResult DesignEditor::apply(const QString& text, const QString& refusal, const Edit& edit,
                                      const QString& mergeKey, const QString& done) {
    const model::EditResult r = document_->edit(text, edit, mergeKey);
    if (r.ok())
        Q_EMIT reported(done.isEmpty() ? text + QLatin1Char('.') : done, false);
    else
        Q_EMIT reported(tr("%1: %2.").arg(refusal, r.reason()), true);
    return r;
}

// ---- modules

model::EditResult DesignEditor::rename(const QString& id, const QString& name) {
    return apply(tr("Rename %1 to \u201c%2\u201d").arg(id, name), tr("Cannot rename %1").arg(id),
                 [&](model::RobotDesign& d) { return d.renameModule(id, name); });
}

model::EditResult DesignEditor::setJoint(const QString& id, int joint, double degrees) {
    return apply(
        tr("Set %1 J%2 to %3\u00b0").arg(id).arg(joint).arg(degrees),
        tr("Cannot move J%1 of %2").arg(joint).arg(id),
        [&](model::RobotDesign& d) { return d.setJoint(id, joint, degrees); },
        QStringLiteral("joint:%1:%2").arg(id).arg(joint));
}

model::EditResult DesignEditor::setRotation(const QString& id, int rotation) {
    return apply(tr("Rotate %1 to %2\u00b0").arg(id).arg(rotation * 90),
                 tr("Cannot rotate %1").arg(id),
                 [&](model::RobotDesign& d) { return d.setRotation(id, rotation); });
}

model::EditResult DesignEditor::setRootPose(const model::RootPose& pose) {
    return apply(
        tr("Move the root module"), tr("Cannot move the root module"),
        [&](model::RobotDesign& d) { return d.setRootPose(pose); }, QStringLiteral("rootPose"));
}

model::EditResult DesignEditor::attach(const QString& parent, model::Face parentFace,
                                       const QString& newId, model::Face childFace, int rotation,
                                       const QString& name) {
    return apply(
        tr("Attach %1 to %2 %3").arg(newId, parent, model::faceName(parentFace)),
        tr("Cannot attach %1").arg(newId),
        [&](model::RobotDesign& d) {
            return d.addModule(parent, parentFace, newId, childFace, rotation, name);
        },
        QString(),
        tr("Attached %1 to face %2 of %3.").arg(newId, model::faceName(parentFace), parent));
}

QStringList DesignEditor::modulesBelow(const QString& id) const {
    const model::RobotDesign& d = document_->design();
    QStringList ids;
    const int i = d.indexOf(id);
    if (i < 0)
        return ids;
    for (int k : d.subtree(i))
        if (k != i)
            ids << d.modules()[static_cast<size_t>(k)].id;
    return ids;
}

model::EditResult DesignEditor::removeSubtree(const QString& id) {
    const model::Module* m = document_->design().module(id);
    if (m && !m->connection) {
        // (said at once: the design's own reason names no remedy)
        const QString why = tr("Cannot delete %1: it is the root module, which holds the whole "
                               "robot (File > New starts a new design).")
                                .arg(id);
        Q_EMIT reported(why, true);
        return model::EditResult::refused(why);
    }
    const QStringList below = modulesBelow(id);
    const QString text =
        below.isEmpty()     ? tr("Delete %1").arg(id)
        : below.size() == 1 ? tr("Delete %1 and the module below it").arg(id)
                            : tr("Delete %1 and the %2 modules below it").arg(id).arg(below.size());
    const QString done =
        below.isEmpty()
            ? tr("Deleted %1 (Undo brings it back).").arg(id)
            : tr("Deleted %1 and %2 below it: %3 (Undo brings them back).")
                  .arg(id,
                       below.size() == 1 ? tr("the module") : tr("%1 modules").arg(below.size()),
                       below.join(QStringLiteral(", ")));
    return apply(
        text, tr("Cannot delete %1").arg(id),
        [&](model::RobotDesign& d) { return d.removeModule(id); }, QString(), done);
}

model::EditResult DesignEditor::applyPosture(const std::vector<std::array<double, 3>>& joints) {
    int changed = 0;
    const model::RobotDesign& current = document_->design();
    for (int i = 0; i < current.moduleCount() && i < static_cast<int>(joints.size()); ++i)
        changed +=
            current.modules()[static_cast<size_t>(i)].joints != joints[static_cast<size_t>(i)];
    return apply(
        tr("Apply the most symmetric posture"), tr("Cannot apply the posture"),
        [&](model::RobotDesign& d) {
            if (joints.size() != static_cast<size_t>(d.moduleCount()))
                return model::EditResult::refused(tr("the design changed since the analysis"));
            for (int i = 0; i < d.moduleCount(); ++i) {
                const QString id = d.modules()[static_cast<size_t>(i)].id;
                const auto ok = d.setJoints(id, joints[static_cast<size_t>(i)]);
                if (!ok.ok())
                    return ok;
            }
            return model::EditResult::done();
        },
        QString(),
        changed == 0 ? tr("The design already has the most symmetric posture.")
                     : tr("Applied the most symmetric posture: the joints of %1 module(s) moved "
                          "(Undo restores them).")
                           .arg(changed));
}

model::EditResult DesignEditor::applyParameters(const Eigen::VectorXd& parameters) {
    return apply(
        tr("Apply the best gait"), tr("Cannot apply the best gait"),
        [&](model::RobotDesign& d) {
            model::RobotConfig config = document_->config();
            config.design = d;
            try {
                if (model::parameterSpace(config).size() != parameters.size())
                    return model::EditResult::refused(tr("the open parameters changed"));
                d = model::withParameters(config, parameters).design;
            } catch (const Error& e) {
                return model::EditResult::refused(e.message());
            }
            return model::EditResult::done();
        },
        QString(), tr("Applied the best gait to the design."));
}

model::EditResult DesignEditor::applyLearned(const model::RobotConfig& learned) {
    // checked first, so that the two steps of the one undo step cannot be refused half way
    model::EditResult r = learned.design.check();
    const QStringList problems = model::simulationSettingsProblems(learned.simulation);
    if (r.ok() && !problems.isEmpty())
        r = model::EditResult::refused(problems.join(QStringLiteral("; ")));
    if (!r.ok()) {
        Q_EMIT reported(tr("Cannot apply the learned gait: %1").arg(r.reason()), true);
        return r;
    }
    QUndoStack* stack = document_->undoStack();
    stack->beginMacro(tr("Learn to walk"));
    document_->edit(tr("Learn to walk"), [&](model::RobotDesign& d) {
        d = learned.design;
        return model::EditResult::done();
    });
    document_->editSimulation(learned.simulation);
    stack->endMacro();
    Q_EMIT reported(tr("Applied the learned gait: its CPG, the robot on the ground, the distance "
                       "measured from rest (one undo step)."),
                    false);
    return r;
}

model::EditResult DesignEditor::placeOnGround() {
    const model::RobotDesign placed = sim::placedOnGround(document_->design(), 0.0);
    const double dz = placed.rootPose().z - document_->design().rootPose().z;
    if (std::abs(dz) < 1e-6) {
        Q_EMIT reported(tr("The robot already rests on the ground."), false);
        return model::EditResult::done();
    }
    const model::EditResult r = document_->edit(tr("Place on ground"), [&](model::RobotDesign& d) {
        return d.setRootPose(placed.rootPose());
    });
    if (r.ok())
        Q_EMIT reported(tr("Moved the robot %1 by %2 m: its lowest part touches the ground.")
                            .arg(dz > 0 ? tr("up") : tr("down"))
                            .arg(std::abs(dz), 0, 'f', 3),
                        false);
    else
        Q_EMIT reported(tr("Cannot place the robot on the ground: %1.").arg(r.reason()), true);
    return r;
}

// ---- copy, paste, mirror

bool DesignEditor::copy(const QString& id) {
    const model::Module* m = document_->design().module(id);
    if (!m || !m->connection) {
        Q_EMIT reported(m ? tr("Cannot copy %1: the root module is the whole robot; copy one of "
                               "its children.")
                                .arg(id)
                          : tr("Select a module to copy."),
                        true);
        return false;
    }
    clipboard_ = model::copySubtree(document_->design(), id);
    const int below = static_cast<int>(clipboard_.modules.size()) - 1;
    Q_EMIT reported(below == 0 ? tr("Copied %1: select a free face and paste.").arg(id)
                               : tr("Copied %1 and %2 module(s) below it: select a free face and "
                                    "paste.")
                                     .arg(id)
                                     .arg(below),
                    false);
    return true;
}

QString DesignEditor::copiedModule() const {
    return clipboard_.isEmpty() ? QString() : clipboard_.modules.front().id;
}

model::EditResult DesignEditor::paste(const QString& parent, model::Face face, QStringList* ids) {
    if (!canPaste()) {
        const QString why = tr("Nothing to paste: copy a module first.");
        Q_EMIT reported(why, true);
        return model::EditResult::refused(why);
    }
    QStringList made;
    const model::EditResult r = apply(
        tr("Paste %1 on %2 %3").arg(copiedModule(), parent, model::faceName(face)),
        tr("Cannot paste %1 on face %2 of %3").arg(copiedModule(), model::faceName(face), parent),
        [&](model::RobotDesign& d) {
            return model::pasteSubtree(d, clipboard_, parent, face, &made);
        },
        QString(),
        tr("Pasted a copy of %1 on face %2 of %3.")
            .arg(copiedModule(), model::faceName(face), parent));
    if (ids)
        *ids = made;
    return r;
}

model::EditResult DesignEditor::mirror(const QString& id, QStringList* ids) {
    symmetry::MirrorPlacement placed;
    QStringList made;
    const model::EditResult r = document_->edit(
        tr("Mirror %1").arg(id),
        [&](model::RobotDesign& d) { return symmetry::mirrorSubtree(d, id, &placed, &made); });
    if (r.ok())
        Q_EMIT reported(
            tr("Mirrored %1 onto face %2 of %3 as %4%5.")
                .arg(id, model::faceName(placed.face), placed.parent, made.value(0),
                     placed.exact ? QString()
                                  : tr(" (not an exact image: the parent's posture is not "
                                       "symmetric)")),
            false);
    else
        Q_EMIT reported(tr("Cannot mirror %1: %2.").arg(id, r.reason()), true);
    if (ids)
        *ids = made;
    return r;
}

// ---- the CPG

namespace {

// "1.5, open in [0.5, 3], shared as w": what a parameter is set to
QString describeSpec(const cpg::ParamSpec& s) {
    QString text = QString::number(s.value, 'g', 6);
    if (s.open)
        text += DesignEditor::tr(", open in [%1, %2]")
                    .arg(QString::number(s.min, 'g', 6), QString::number(s.max, 'g', 6)) +
                (s.share.isEmpty() ? QString() : DesignEditor::tr(", shared as %1").arg(s.share));
    return text;
}

}  // namespace

// (the fields of one parameter edited one after the other make one undo step, named after
// what the parameter became)
model::EditResult DesignEditor::setLinkParam(const QString& child, const QString& from,
                                             const QString& name, const cpg::ParamSpec& spec) {
    return apply(
        tr("Set %1 of the link %2 \u2192 %3 to %4").arg(name, from, child, describeSpec(spec)),
        tr("Cannot edit the link %1 \u2192 %2").arg(from, child),
        [&](model::RobotDesign& d) { return model::setLinkParam(d, child, from, name, spec); },
        QStringLiteral("link %1 %2 %3").arg(child, from, name));
}

model::EditResult DesignEditor::setNeuronParam(const QString& id, const QString& name,
                                               const cpg::ParamSpec& spec) {
    return apply(
        tr("Set %1 of neuron %2 to %3").arg(name, id, describeSpec(spec)),
        tr("Cannot edit neuron %1").arg(id),
        [&](model::RobotDesign& d) { return model::setNeuronParam(d, id, name, spec); },
        QStringLiteral("neuron %1 %2").arg(id, name));
}

model::EditResult DesignEditor::setNeuronServo(const QString& id, double sign, double servoOffset) {
    return apply(
        tr("Set the servo of neuron %1").arg(id), tr("Cannot edit neuron %1").arg(id),
        [&](model::RobotDesign& d) { return model::setNeuronServo(d, id, sign, servoOffset); });
}

model::EditResult DesignEditor::addNeuron(const QString& module, int joint, QString* id) {
    const QString newId = model::newNeuronId(document_->design(), module, joint);
    if (id)
        *id = newId;
    return apply(
        tr("Add neuron %1").arg(newId),
        tr("Cannot add a neuron on J%1 of %2").arg(joint).arg(module),
        [&](model::RobotDesign& d) { return model::addNeuron(d, newId, module, joint); }, QString(),
        tr("Added neuron %1 on J%2 of %3.").arg(newId).arg(joint).arg(module));
}

model::EditResult DesignEditor::removeNeuron(const QString& id) {
    return apply(tr("Remove neuron %1").arg(id), tr("Cannot remove neuron %1").arg(id),
                 [&](model::RobotDesign& d) { return model::removeNeuron(d, id); });
}

model::EditResult DesignEditor::addLink(const QString& child, const QString& from) {
    return apply(tr("Add the link %1 \u2192 %2").arg(from, child),
                 tr("Cannot add the link %1 \u2192 %2").arg(from, child),
                 [&](model::RobotDesign& d) { return model::addLink(d, child, from); });
}

model::EditResult DesignEditor::removeLink(const QString& child, const QString& from) {
    return apply(tr("Remove the link %1 \u2192 %2").arg(from, child),
                 tr("Cannot remove the link %1 \u2192 %2").arg(from, child),
                 [&](model::RobotDesign& d) { return model::removeLink(d, child, from); });
}

model::EditResult DesignEditor::setCpgModel(const QString& name) {
    return apply(tr("Switch the CPG to the %1 model").arg(name),
                 tr("Cannot switch to the %1 model").arg(name),
                 [&](model::RobotDesign& d) { return model::setCpgModel(d, name); });
}

model::EditResult DesignEditor::setCpgGait(const QString& gait) {
    return apply(
        gait.isEmpty() ? tr("Remove the gait template") : tr("Apply the %1 gait").arg(gait),
        gait.isEmpty() ? tr("Cannot remove the gait template")
                       : tr("Cannot apply the %1 gait").arg(gait),
        [&](model::RobotDesign& d) { return model::setCpgGait(d, gait); });
}

model::EditResult DesignEditor::generateCpg(const QString& gait) {
    symmetry::CpgDesign generated;
    const model::EditResult r = document_->edit(
        tr("Generate the CPG from the structure (%1)").arg(gait), [&](model::RobotDesign& d) {
            symmetry::CpgDesignSettings settings;
            settings.gait = gait;
            try {
                generated = symmetry::designCpg(d, settings);
            } catch (const Error& e) {
                return model::EditResult::refused(e.message());
            }
            model::RobotDesign next = generated.design;
            const auto checked = model::setCpgNetwork(next, next.network());
            if (checked.ok())
                d = next;
            return checked;
        });
    if (r.ok())
        Q_EMIT reported(tr("Generated a CPG: %1 neurons, %2 %3 coupled as a %4 by fixed links, "
                           "%5 open parameters.")
                            .arg(generated.design.network().neurons.size())
                            .arg(generated.legs.size())
                            .arg(generated.chain ? tr("chain") : tr("legs"))
                            .arg(generated.gait)
                            .arg(generated.openParameterCount),
                        false);
    else
        Q_EMIT reported(tr("Cannot generate a CPG (%1): %2.").arg(gait, r.reason()), true);
    return r;
}

}  // namespace roombots::widgets
