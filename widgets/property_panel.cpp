#include "widgets/property_panel.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSlider>
#include <cmath>

namespace roombots::widgets {

PropertyPanel::PropertyPanel(QWidget* parent) : QWidget(parent) {
    auto* form = new QFormLayout(this);
    idLabel_ = new QLabel(this);
    form->addRow(tr("Module:"), idLabel_);
    name_ = new QLineEdit(this);
    form->addRow(tr("&Name:"), name_);
    connect(name_, &QLineEdit::editingFinished, this, [this] {
        if (!updating_ && !id_.isEmpty())
            Q_EMIT renameRequested(id_, name_->text());
    });

    // one slider and one spin box per joint, kept in step
    for (int j = 0; j < model::kJointCount; ++j) {
        auto* row = new QHBoxLayout();
        sliders_[j] = new QSlider(Qt::Horizontal, this);
        sliders_[j]->setRange(-180, 180);
        sliders_[j]->setPageStep(30);
        spins_[j] = new QDoubleSpinBox(this);
        spins_[j]->setRange(-360, 360);
        spins_[j]->setDecimals(1);
        spins_[j]->setSuffix(QStringLiteral("\u00b0"));
        spins_[j]->setKeyboardTracking(false);
        row->addWidget(sliders_[j], 1);
        row->addWidget(spins_[j]);
        form->addRow(tr("Joint J%1:").arg(j), row);
        connect(sliders_[j], &QSlider::valueChanged, this, [this, j](int value) {
            if (!updating_ && !id_.isEmpty())
                Q_EMIT jointRequested(id_, j, value);
        });
        connect(spins_[j], qOverload<double>(&QDoubleSpinBox::valueChanged), this,
                [this, j](double value) {
                    if (!updating_ && !id_.isEmpty())
                        Q_EMIT jointRequested(id_, j, value);
                });
    }

    // the connection to the parent
    connection_ = new QLabel(this);
    connection_->setWordWrap(true);
    form->addRow(tr("Connection:"), connection_);
    rotation_ = new QComboBox(this);
    for (int r = 0; r < 4; ++r)
        rotation_->addItem(QStringLiteral("%1\u00b0").arg(r * 90), r);
    form->addRow(tr("&Rotation:"), rotation_);
    connect(rotation_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int r) {
        if (!updating_ && !id_.isEmpty() && r >= 0)
            Q_EMIT rotationRequested(id_, r);
    });
    // the root's pose in the world
    const QString poseNames[6] = {tr("x:"),    tr("y:"),     tr("z:"),
                                  tr("Roll:"), tr("Pitch:"), tr("Yaw:")};
    for (int i = 0; i < 6; ++i) {
        pose_[i] = new QDoubleSpinBox(this);
        pose_[i]->setKeyboardTracking(false);
        if (i < 3) {
            pose_[i]->setRange(-100, 100);
            pose_[i]->setDecimals(3);
            pose_[i]->setSingleStep(0.01);
            pose_[i]->setSuffix(QStringLiteral(" m"));
        } else {
            pose_[i]->setRange(-360, 360);
            pose_[i]->setDecimals(4);
            pose_[i]->setSuffix(QStringLiteral("\u00b0"));
        }
        form->addRow(tr("Root %1").arg(poseNames[i]), pose_[i]);
        connect(pose_[i], qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] {
            if (updating_ || id_.isEmpty())
                return;
            model::RootPose p;
            p.x = pose_[0]->value();
            p.y = pose_[1]->value();
            p.z = pose_[2]->value();
            p.roll = pose_[3]->value();
            p.pitch = pose_[4]->value();
            p.yaw = pose_[5]->value();
            Q_EMIT rootPoseRequested(p);
        });
    }
    delete_ = new QPushButton(tr("&Delete module"), this);
    form->addRow(QString(), delete_);
    connect(delete_, &QPushButton::clicked, this, [this] {
        if (!id_.isEmpty())
            Q_EMIT removeRequested(id_);
    });
    showModule(model::RobotDesign(), QString());
}

void PropertyPanel::showModule(const model::RobotDesign& design, const QString& id) {
    updating_ = true;
    const model::Module* m = design.module(id);
    id_ = m ? id : QString();
    setEnabled(m != nullptr);
    idLabel_->setText(m ? m->id : tr("(none selected)"));
    name_->setText(m ? m->name : QString());
    for (int j = 0; j < model::kJointCount; ++j) {
        const double value = m ? m->joints[static_cast<size_t>(j)] : 0.0;
        sliders_[j]->setValue(static_cast<int>(std::lround(value)));
        spins_[j]->setValue(value);
    }
    if (m && m->connection) {
        const model::Connection& c = *m->connection;
        connection_->setText(
            tr("face %1 on %2 of %3")
                .arg(model::faceName(c.childFace), model::faceName(c.parentFace), c.parent));
        rotation_->setCurrentIndex(c.rotation);
    } else {
        connection_->setText(m ? tr("root module") : QString());
        rotation_->setCurrentIndex(0);
    }
    rotation_->setEnabled(m && m->connection);
    const model::RootPose& p = design.rootPose();
    const double pose[6] = {p.x, p.y, p.z, p.roll, p.pitch, p.yaw};
    for (int i = 0; i < 6; ++i) {
        pose_[i]->setValue(m && !m->connection ? pose[i] : 0.0);
        pose_[i]->setEnabled(m && !m->connection);
    }
    // (the root too: asked, the editor says why it stays)
    delete_->setEnabled(m != nullptr);
    updating_ = false;
}

}  // namespace roombots::widgets
