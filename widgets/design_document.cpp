#include "widgets/design_document.h"

#include "core/model/config_xml.h"

namespace roombots::widgets {

DesignSnapshotCommand::DesignSnapshotCommand(DesignDocument* document, const QString& text,
                                             const model::RobotDesign& before,
                                             const model::RobotDesign& after,
                                             const QString& mergeKey)
    : QUndoCommand(text),
      document_(document),
      mergeKey_(mergeKey),
      before_(before),
      after_(after) {}

void DesignSnapshotCommand::undo() {
    document_->setDesign(before_);
}

void DesignSnapshotCommand::redo() {
    document_->setDesign(after_);
}

int DesignSnapshotCommand::id() const {
    // one id for all mergeable commands; mergeWith compares the keys
    return mergeKey_.isEmpty() ? -1 : 1;
}

bool DesignSnapshotCommand::mergeWith(const QUndoCommand* other) {
    const auto* o = static_cast<const DesignSnapshotCommand*>(other);
    if (o->mergeKey_ != mergeKey_)
        return false;
    // one step, named after its latest value ("Set J0 to 160" after dragging to 160)
    after_ = o->after_;
    setText(o->text());
    return true;
}

SimulationSettingsCommand::SimulationSettingsCommand(DesignDocument* document,
                                                     const model::SimulationSettings& before,
                                                     const model::SimulationSettings& after)
    : QUndoCommand(QObject::tr("Change Simulation Settings")),
      document_(document),
      before_(before),
      after_(after) {}

void SimulationSettingsCommand::undo() {
    document_->setSimulation(before_);
}

void SimulationSettingsCommand::redo() {
    document_->setSimulation(after_);
}

DesignDocument::DesignDocument(QObject* parent) : QObject(parent) {
    config_.name = QStringLiteral("robot");
    connect(&undoStack_, &QUndoStack::cleanChanged, this,
            [this](bool clean) { Q_EMIT modifiedChanged(!clean); });
}

model::EditResult DesignDocument::edit(const QString& text, const Edit& edit,
                                       const QString& mergeKey) {
    // try on a copy, so a refused edit changes nothing
    model::RobotDesign after = config_.design;
    model::EditResult result = edit(after);
    if (!result.ok() || after == config_.design)
        return result;
    undoStack_.push(new DesignSnapshotCommand(this, text, config_.design, after, mergeKey));
    return result;
}

void DesignDocument::reset(const model::RobotConfig& config, const QString& filePath) {
    undoStack_.clear();
    config_ = config;
    if (filePath_ != filePath) {
        filePath_ = filePath;
        Q_EMIT filePathChanged(filePath_);
    }
    Q_EMIT replaced();
    Q_EMIT designChanged();
    Q_EMIT modifiedChanged(false);
}

bool DesignDocument::open(const QString& path, QString* error, bool untitled) {
    const model::ConfigReadResult r = model::readConfigFile(path);
    if (!r.config) {
        if (error)
            *error = r.errorText();
        return false;
    }
    reset(*r.config, untitled ? QString() : path);
    return true;
}

bool DesignDocument::save(const QString& path, QString* error) {
    if (!model::saveConfigFile(config_, path, error))
        return false;
    if (filePath_ != path) {
        filePath_ = path;
        Q_EMIT filePathChanged(filePath_);
    }
    undoStack_.setClean();
    return true;
}

void DesignDocument::setDesign(const model::RobotDesign& design) {
    config_.design = design;
    Q_EMIT designChanged();
}

QStringList DesignDocument::editSimulation(const model::SimulationSettings& settings) {
    const QStringList problems = model::simulationSettingsProblems(settings);
    if (problems.isEmpty() && !(settings == config_.simulation))
        undoStack_.push(new SimulationSettingsCommand(this, config_.simulation, settings));
    return problems;
}

void DesignDocument::setSimulation(const model::SimulationSettings& settings) {
    config_.simulation = settings;
    Q_EMIT simulationChanged();
}

}  // namespace roombots::widgets
