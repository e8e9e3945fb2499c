#include "widgets/cpg_editor.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QGraphicsEllipseItem>
#include <QGraphicsPathItem>
#include <QGraphicsScene>
#include <QGraphicsSimpleTextItem>
#include <QGraphicsView>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QVBoxLayout>
#include <QtMath>
#include <map>

namespace roombots::widgets {

namespace {
// node radius and layout circle radius [scene units]
constexpr double kNodeRadius = 28;
constexpr double kCircleRadius = 170;
// item data keys of a link arrow
constexpr int kChildKey = 0;
constexpr int kFromKey = 1;

// a link parameter's value, or a default when it is missing
double paramValue(const cpg::ParamMap& params, const char* name, double fallback) {
    const auto it = params.find(QLatin1String(name));
    return it == params.end() ? fallback : it->second.value;
}
}  // namespace

CpgEditor::CpgEditor(QWidget* parent) : QWidget(parent) {
    // the graph
    scene_ = new QGraphicsScene(this);
    view_ = new QGraphicsView(scene_, this);
    view_->setRenderHint(QPainter::Antialiasing);
    view_->setMinimumSize(200, 100);

    // the selected link's phase bias
    title_ = new QLabel(tr("Select a link"), this);
    param_ = new QComboBox(this);
    param_->addItems({QStringLiteral("phase_bias"), QStringLiteral("weight")});
    value_ = new QDoubleSpinBox(this);
    value_->setRange(-360, 360);
    value_->setDecimals(3);
    open_ = new QCheckBox(tr("open for optimization"), this);
    min_ = new QDoubleSpinBox(this);
    min_->setRange(-360, 360);
    max_ = new QDoubleSpinBox(this);
    max_->setRange(-360, 360);
    share_ = new QLineEdit(this);
    share_->setPlaceholderText(tr("share group (empty: own parameter)"));
    apply_ = new QPushButton(tr("Apply"), this);
    auto* form = new QGridLayout;
    form->addWidget(title_, 0, 0, 1, 4);
    form->addWidget(param_, 1, 0);
    form->addWidget(value_, 1, 1);
    form->addWidget(open_, 1, 2, 1, 2);
    form->addWidget(new QLabel(tr("Min:"), this), 2, 0);
    form->addWidget(min_, 2, 1);
    form->addWidget(new QLabel(tr("Max:"), this), 2, 2);
    form->addWidget(max_, 2, 3);
    form->addWidget(new QLabel(tr("Share:"), this), 3, 0);
    form->addWidget(share_, 3, 1, 1, 3);
    form->addWidget(apply_, 4, 3);
    auto* side = new QVBoxLayout;
    side->addLayout(form);
    side->addStretch(1);
    auto* layout = new QHBoxLayout(this);
    layout->addWidget(view_, 1);
    layout->addLayout(side);

    // a click on an arrow selects its link
    connect(scene_, &QGraphicsScene::selectionChanged, this, [this] {
        const auto items = scene_->selectedItems();
        if (items.isEmpty())
            return;
        child_ = items.first()->data(kChildKey).toString();
        from_ = items.first()->data(kFromKey).toString();
        showSelected();
    });
    connect(apply_, &QPushButton::clicked, this, [this] {
        if (child_.isEmpty())
            return;
        cpg::ParamSpec spec;
        spec.value = value_->value();
        spec.open = open_->isChecked();
        spec.min = spec.open ? min_->value() : 0.0;
        spec.max = spec.open ? max_->value() : 0.0;
        spec.share = spec.open ? share_->text().trimmed() : QString();
        Q_EMIT linkParamRequested(child_, from_, param_->currentText(), spec);
    });
    connect(param_, &QComboBox::currentTextChanged, this, &CpgEditor::showSelected);
    showSelected();
}

void CpgEditor::setDesign(const model::RobotDesign& design) {
    design_ = design;
    rebuild();
    if (!selectLink(child_, from_))
        selectLink(QString(), QString());
}

void CpgEditor::rebuild() {
    const QSignalBlocker blocker(scene_);
    scene_->clear();
    nodes_ = links_ = 0;
    const auto& neurons = design_.network().neurons;

    // neurons on a circle, in file order
    std::map<QString, QPointF> centres;
    const int n = static_cast<int>(neurons.size());
    for (int i = 0; i < n; ++i) {
        const cpg::NeuronSpec& neuron = neurons[static_cast<size_t>(i)];
        const double a = 2 * M_PI * i / std::max(1, n) - M_PI / 2;
        const QPointF c(kCircleRadius * std::cos(a), kCircleRadius * std::sin(a));
        centres[neuron.id] = c;
        auto* node = scene_->addEllipse(c.x() - kNodeRadius, c.y() - kNodeRadius, 2 * kNodeRadius,
                                        2 * kNodeRadius, QPen(Qt::darkBlue, 2),
                                        QBrush(QColor(200, 220, 255)));
        node->setZValue(1);
        auto* label = scene_->addSimpleText(
            QStringLiteral("%1\n%2 J%3").arg(neuron.id, neuron.module).arg(neuron.joint));
        label->setZValue(2);
        label->setPos(c - label->boundingRect().center());
        ++nodes_;
    }

    // links as arrows from the parent's rim to the child's rim
    for (const cpg::NeuronSpec& neuron : neurons)
        for (const cpg::LinkSpec& link : neuron.links) {
            if (!centres.count(link.from))
                continue;
            const QPointF p = centres[link.from], q = centres[neuron.id];
            const QLineF line(p, q);
            if (line.length() < 2 * kNodeRadius)
                continue;
            const QPointF u = (q - p) / line.length();
            const QPointF a = p + u * kNodeRadius, b = q - u * kNodeRadius;
            const QPointF side(-u.y(), u.x());
            // a little to the side, so the two directions of a pair do not overlap
            const QPointF shift = side * 4;
            QPainterPath path(a + shift);
            path.lineTo(b + shift);
            path.moveTo(b + shift);
            path.lineTo(b + shift - u * 10 + side * 5);
            path.moveTo(b + shift);
            path.lineTo(b + shift - u * 10 - side * 5);
            auto* arrow = scene_->addPath(path, QPen(Qt::darkGray, 2));
            arrow->setFlag(QGraphicsItem::ItemIsSelectable);
            arrow->setData(kChildKey, neuron.id);
            arrow->setData(kFromKey, link.from);
            const bool selected = neuron.id == child_ && link.from == from_;
            if (selected)
                arrow->setPen(QPen(Qt::red, 3));
            auto* text = scene_->addSimpleText(linkLabel(neuron.id, link.from));
            text->setPos((a + b) / 2 + side * 14 - text->boundingRect().center());
            ++links_;
        }
}

QString CpgEditor::linkLabel(const QString& child, const QString& from) const {
    for (const cpg::NeuronSpec& neuron : design_.network().neurons)
        if (neuron.id == child)
            for (const cpg::LinkSpec& link : neuron.links)
                if (link.from == from)
                    return QStringLiteral("w %1, \u03c8 %2\u00b0")
                        .arg(paramValue(link.params, "weight", 1.0))
                        .arg(paramValue(link.params, "phase_bias", 0.0));
    return QString();
}

bool CpgEditor::selectLink(const QString& child, const QString& from) {
    const bool exists = !linkLabel(child, from).isEmpty();
    child_ = exists ? child : QString();
    from_ = exists ? from : QString();
    rebuild();
    showSelected();
    return exists;
}

void CpgEditor::showSelected() {
    // the chosen parameter of the selected link, or nothing to edit
    const bool any = !child_.isEmpty();
    const QString name = param_->currentText();
    const bool angle = name == QLatin1String("phase_bias");
    value_->setSuffix(angle ? QStringLiteral("\u00b0") : QString());
    for (QWidget* w :
         std::initializer_list<QWidget*>{param_, value_, open_, min_, max_, share_, apply_})
        w->setEnabled(any);
    if (!any) {
        title_->setText(tr("Select a link"));
        return;
    }
    title_->setText(tr("Link %1 \u2192 %2").arg(from_, child_));
    for (const cpg::NeuronSpec& neuron : design_.network().neurons)
        if (neuron.id == child_)
            for (const cpg::LinkSpec& link : neuron.links)
                if (link.from == from_) {
                    const auto it = link.params.find(name);
                    cpg::ParamSpec spec = it == link.params.end() ? cpg::ParamSpec() : it->second;
                    if (it == link.params.end() && !angle)
                        spec.value = 1.0;
                    value_->setValue(spec.value);
                    open_->setChecked(spec.open);
                    min_->setValue(spec.open ? spec.min : angle ? -180 : 0);
                    max_->setValue(spec.open ? spec.max : angle ? 180 : 2);
                    share_->setText(spec.share);
                }
}

}  // namespace roombots::widgets
