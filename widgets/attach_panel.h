#pragma once
// AttachPanel: attaching a new module at the selected free face. The user picks the new
// module's face and rotation (and its id and name), sees a preview in the 3D view, and
// confirms. The panel only asks: the main window turns its signals into edits.

#include "core/model/robot_design.h"

#include <QWidget>
#include <optional>

class QComboBox;
class QLabel;
class QLineEdit;
class QPushButton;

namespace roombots::widgets {

class AttachPanel : public QWidget {
    Q_OBJECT
public:
    explicit AttachPanel(QWidget* parent = nullptr);

    /// Targets face of module parentId in design (a fresh id is proposed); an empty
    /// parentId disables the panel.
    void setTarget(const model::RobotDesign& design, const QString& parentId, model::Face face);
    /// Whether a face is targeted.
    bool hasTarget() const { return !parent_.isEmpty(); }
    const QString& parentModule() const { return parent_; }
    model::Face parentFace() const { return parentFace_; }

    /// The choices made.
    model::Face childFace() const;
    int rotation() const;
    QString newId() const;
    QString newName() const;
    /// The design after the attach as chosen now, or the refusal reason in *reason.
    std::optional<model::RobotDesign> previewDesign(const model::RobotDesign& design,
                                                    QString* reason) const;
    /// Shows a note below the choices (e.g. why the preview is refused).
    void setNote(const QString& text);

    /// The widgets, for tests and keyboard users.
    QComboBox* faceBox() const { return face_; }
    QComboBox* rotationBox() const { return rotation_; }
    QLineEdit* idEdit() const { return id_; }
    QLineEdit* nameEdit() const { return name_; }
    QPushButton* attachButton() const { return attach_; }
    QPushButton* cancelButton() const { return cancel_; }
    QLabel* noteLabel() const { return note_; }

Q_SIGNALS:
    /// A choice changed: the preview must follow.
    void previewChanged();
    /// The user confirmed the attach.
    void attachRequested();
    /// The user gave up.
    void cancelled();

private:
    QString parent_;
    model::Face parentFace_ = model::Face::AmX;
    QLabel* target_ = nullptr;
    QComboBox* face_ = nullptr;
    QComboBox* rotation_ = nullptr;
    QLineEdit* id_ = nullptr;
    QLineEdit* name_ = nullptr;
    QLabel* note_ = nullptr;
    QPushButton* attach_ = nullptr;
    QPushButton* cancel_ = nullptr;
};

}  // namespace roombots::widgets
