#pragma once
// DesignDocument: the configuration the studio edits, its file and its undo history. Every
// change of the design goes through edit(), which applies it to a copy, refuses what the
// model refuses, and pushes a snapshot command on the undo stack; changes of the simulation
// settings go through editSimulation().

#include "core/model/config.h"

#include <QObject>
#include <QUndoCommand>
#include <QUndoStack>
#include <functional>

namespace roombots::widgets {

class DesignDocument;

/// An undoable design edit: the designs before and after it (exact and simple).
class DesignSnapshotCommand : public QUndoCommand {
public:
    /// A command that sets the document's design to after on redo and to before on undo.
    /// Consecutive commands with the same non-empty mergeKey (e.g. one joint dragged)
    /// merge into one undo step.
    DesignSnapshotCommand(DesignDocument* document, const QString& text,
                          const model::RobotDesign& before, const model::RobotDesign& after,
                          const QString& mergeKey = QString());
    void undo() override;
    void redo() override;
    int id() const override;
    bool mergeWith(const QUndoCommand* other) override;

private:
    DesignDocument* document_;
    QString mergeKey_;
    model::RobotDesign before_;
    model::RobotDesign after_;
};

/// An undoable change of the simulation settings: the settings before and after it.
class SimulationSettingsCommand : public QUndoCommand {
public:
    SimulationSettingsCommand(DesignDocument* document, const model::SimulationSettings& before,
                              const model::SimulationSettings& after);
    void undo() override;
    void redo() override;

private:
    DesignDocument* document_;
    model::SimulationSettings before_;
    model::SimulationSettings after_;
};

/// The edited configuration with its file path and undo stack.
class DesignDocument : public QObject {
    Q_OBJECT
public:
    /// An edit operation on a design copy; returns whether it was done or why not.
    using Edit = std::function<model::EditResult(model::RobotDesign&)>;

    /// A new, unsaved document with one module.
    explicit DesignDocument(QObject* parent = nullptr);

    const model::RobotConfig& config() const { return config_; }
    const model::RobotDesign& design() const { return config_.design; }
    QUndoStack* undoStack() { return &undoStack_; }
    /// The file the document was read from or last saved to; empty for a new document.
    const QString& filePath() const { return filePath_; }
    /// Whether the design changed since it was opened or saved.
    bool isModified() const { return !undoStack_.isClean(); }

    /// Applies edit to a copy of the design; when it succeeds and changes something, pushes
    /// an undoable command called text. Refused edits leave everything as it was.
    /// Consecutive edits with the same non-empty mergeKey make one undo step.
    model::EditResult edit(const QString& text, const Edit& edit,
                           const QString& mergeKey = QString());

    /// Replaces the whole document (New, Open): clears the undo history, marks it unmodified.
    void reset(const model::RobotConfig& config, const QString& filePath);
    /// Reads path; on success replaces the document (untitled: as a copy with no file, which
    /// Save asks where to write), otherwise leaves it untouched and returns the errors as
    /// "file:line:column: message" lines.
    bool open(const QString& path, QString* error, bool untitled = false);
    /// Saves atomically to path; on success it becomes the document's file and is clean.
    bool save(const QString& path, QString* error);

    /// Sets the design without recording an undo step (used by the undo commands).
    void setDesign(const model::RobotDesign& design);

    /// Pushes an undoable command that sets the simulation settings to settings, when they
    /// differ from the document's and break none of the file's rules
    /// (model::simulationSettingsProblems); returns those problems, empty when done.
    QStringList editSimulation(const model::SimulationSettings& settings);
    /// Sets the simulation settings without recording an undo step (used by the command).
    void setSimulation(const model::SimulationSettings& settings);

Q_SIGNALS:
    /// Another document takes this one's place (reset(), a file opened); designChanged()
    /// follows.
    void replaced();
    /// The design changed (an edit, undo, redo, or a new document).
    void designChanged();
    /// The simulation settings changed (an edit, undo or redo; a new document emits
    /// designChanged).
    void simulationChanged();
    /// The file path changed.
    void filePathChanged(const QString& path);
    /// The modified state changed.
    void modifiedChanged(bool modified);

private:
    model::RobotConfig config_;
    QString filePath_;
    QUndoStack undoStack_;
};

}  // namespace roombots::widgets
