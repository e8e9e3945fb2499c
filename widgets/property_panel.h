#pragma once
// PropertyPanel: the selected module's properties: name, joint positions (a slider and a spin
// box per joint, degrees), its connection (parent, faces) and rotation. It edits nothing
// itself: it asks for edits by signals, and shows the design it is given.

#include "core/model/robot_design.h"

#include <QWidget>

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSlider;

namespace roombots::widgets {

class PropertyPanel : public QWidget {
    Q_OBJECT
public:
    explicit PropertyPanel(QWidget* parent = nullptr);

    /// Shows module id of design (an unknown or empty id clears the panel).
    void showModule(const model::RobotDesign& design, const QString& id);
    /// The module shown, or empty.
    const QString& moduleId() const { return id_; }

    /// The widgets, for tests and keyboard users.
    QLineEdit* nameEdit() const { return name_; }
    QSlider* jointSlider(int joint) const { return sliders_[joint]; }
    QDoubleSpinBox* jointSpinBox(int joint) const { return spins_[joint]; }
    QComboBox* rotationBox() const { return rotation_; }
    QPushButton* deleteButton() const { return delete_; }
    /// Root pose fields: x, y, z [m], roll, pitch, yaw [deg] (enabled for the root only).
    QDoubleSpinBox* poseSpinBox(int i) const { return pose_[i]; }

Q_SIGNALS:
    /// The user renamed the module.
    void renameRequested(const QString& id, const QString& name);
    /// The user moved a joint [deg].
    void jointRequested(const QString& id, int joint, double degrees);
    /// The user chose another rotation (0..3 quarter turns) of the module's connection.
    void rotationRequested(const QString& id, int rotation);
    /// The user changed the root module's pose.
    void rootPoseRequested(const model::RootPose& pose);
    /// The user asked to delete the module and its subtree.
    void removeRequested(const QString& id);

private:
    QString id_;
    QLabel* idLabel_ = nullptr;
    QLineEdit* name_ = nullptr;
    QSlider* sliders_[3] = {};
    QDoubleSpinBox* spins_[3] = {};
    QLabel* connection_ = nullptr;
    QComboBox* rotation_ = nullptr;
    QPushButton* delete_ = nullptr;
    QDoubleSpinBox* pose_[6] = {};
    bool updating_ = false;
};

}  // namespace roombots::widgets
