#include "widgets/attach_panel.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>

namespace roombots::widgets {

AttachPanel::AttachPanel(QWidget* parent) : QWidget(parent) {
    auto* form = new QFormLayout(this);
    target_ = new QLabel(this);
    target_->setWordWrap(true);
    form->addRow(target_);
    face_ = new QComboBox(this);
    for (model::Face f : model::allFaces())
        face_->addItem(model::faceName(f), static_cast<int>(f));
    form->addRow(tr("New module's &face:"), face_);
    rotation_ = new QComboBox(this);
    for (int r = 0; r < 4; ++r)
        rotation_->addItem(QStringLiteral("%1\u00b0").arg(r * 90), r);
    form->addRow(tr("&Rotation:"), rotation_);
    id_ = new QLineEdit(this);
    form->addRow(tr("&Id:"), id_);
    name_ = new QLineEdit(this);
    form->addRow(tr("Na&me:"), name_);
    note_ = new QLabel(this);
    note_->setWordWrap(true);
    form->addRow(note_);
    auto* buttons = new QDialogButtonBox(this);
    attach_ = buttons->addButton(tr("&Attach"), QDialogButtonBox::AcceptRole);
    cancel_ = buttons->addButton(QDialogButtonBox::Cancel);
    form->addRow(buttons);

    // every choice updates the preview
    connect(face_, qOverload<int>(&QComboBox::currentIndexChanged), this,
            &AttachPanel::previewChanged);
    connect(rotation_, qOverload<int>(&QComboBox::currentIndexChanged), this,
            &AttachPanel::previewChanged);
    connect(id_, &QLineEdit::textChanged, this, &AttachPanel::previewChanged);
    connect(attach_, &QPushButton::clicked, this, &AttachPanel::attachRequested);
    connect(cancel_, &QPushButton::clicked, this, &AttachPanel::cancelled);
    setTarget(model::RobotDesign(), QString(), model::Face::AmX);
}

void AttachPanel::setTarget(const model::RobotDesign& design, const QString& parentId,
                            model::Face face) {
    parent_ = design.module(parentId) ? parentId : QString();
    parentFace_ = face;
    setEnabled(!parent_.isEmpty());
    if (parent_.isEmpty()) {
        target_->setText(tr("Click a free face (yellow) in the 3D view to attach a module."));
        note_->clear();
        return;
    }
    target_->setText(
        tr("Attach a new module to face %1 of %2.").arg(model::faceName(face), parentId));
    const QSignalBlocker block(id_);
    id_->setText(design.uniqueId());
    Q_EMIT previewChanged();
}

model::Face AttachPanel::childFace() const {
    return static_cast<model::Face>(face_->currentData().toInt());
}

int AttachPanel::rotation() const {
    return rotation_->currentData().toInt();
}

QString AttachPanel::newId() const {
    return id_->text().trimmed();
}

QString AttachPanel::newName() const {
    return name_->text();
}

std::optional<model::RobotDesign> AttachPanel::previewDesign(const model::RobotDesign& design,
                                                             QString* reason) const {
    if (parent_.isEmpty())
        return std::nullopt;
    model::RobotDesign preview = design;
    const model::EditResult r =
        preview.addModule(parent_, parentFace_, newId(), childFace(), rotation(), newName());
    if (!r.ok()) {
        if (reason)
            *reason = r.reason();
        return std::nullopt;
    }
    return preview;
}

void AttachPanel::setNote(const QString& text) {
    note_->setText(text);
}

}  // namespace roombots::widgets
