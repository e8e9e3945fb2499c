#include "widgets/cpg_editor.h"

#include "core/cpg/gait.h"
#include "core/cpg/model_registry.h"
#include "core/cpg/network.h"
#include "core/model/cpg_edit.h"
#include "core/symmetry/cpg_design.h"
#include "core/util/error.h"
#include "widgets/cpg_layout.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFontMetricsF>
#include <QGraphicsEllipseItem>
#include <QGraphicsPathItem>
#include <QGraphicsScene>
#include <QGraphicsSimpleTextItem>
#include <QGraphicsView>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMouseEvent>
#include <QPushButton>
#include <QStackedWidget>
#include <QStyleOptionGraphicsItem>
#include <QToolButton>
#include <QVBoxLayout>
#include <QWheelEvent>
#include <QtMath>
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

namespace roombots::widgets {

namespace {
// node radius [scene units]
constexpr double kNodeRadius = 28;
// item data keys: a link arrow's child and parent, a node's neuron
constexpr int kChildKey = 0;
constexpr int kFromKey = 1;
constexpr int kNeuronKey = 2;
constexpr int kLabelKey = 3;
constexpr int kFitsKey = 4;    // a label placed where it overlaps nothing
constexpr int kMasterKey = 5;  // the ring of a master neuron
// the form's names of how a neuron drives its servo (NeuronSpec::sign, servoOffset)
const QString kSign = QStringLiteral("sign");
const QString kServoOffset = QStringLiteral("servo_offset");
// the largest magnitude the number boxes accept
constexpr double kBoxRange = 1e4;
// the widest the form beside the graph gets [pixels]
constexpr int kFormWidth = 360;

const QColor kNodeFill(200, 220, 255);
const QColor kMasterFill(170, 200, 250);
const QColor kSelected(Qt::red);

// the graph, scaled to fit its view (never enlarged), then zoomed by the wheel (about the
// mouse; dragged when zoomed in; a double click on the background fits it again)
class GraphView : public QGraphicsView {
public:
    using QGraphicsView::QGraphicsView;

    /// Not the scene's size: the dock decides.
    QSize sizeHint() const override { return {320, 160}; }

    /// How far the user zoomed in from the fitted graph (1: fitted).
    double zoom() const { return zoom_; }

    void fit() {
        const QRectF r = scene()->sceneRect();
        if (r.isEmpty()) {
            resetTransform();
            return;
        }
        // (the point in the middle stays there when zoomed in)
        const QPointF middle = zoom_ > 1 ? mapToScene(viewport()->rect().center()) : r.center();
        fitInView(r, Qt::KeepAspectRatio);
        if (transform().m11() > 1.0)
            resetTransform();
        scale(zoom_, zoom_);
        centerOn(middle);
        setDragMode(zoom_ > 1 ? QGraphicsView::ScrollHandDrag : QGraphicsView::NoDrag);
    }

    void zoomBy(double factor) {
        const double zoom = std::clamp(zoom_ * factor, 1.0, kMaxZoom);
        if (zoom == zoom_)
            return;
        const double step = zoom / zoom_;
        zoom_ = zoom;
        setTransformationAnchor(QGraphicsView::AnchorUnderMouse);
        scale(step, step);
        setTransformationAnchor(QGraphicsView::AnchorViewCenter);
        if (zoom_ == 1.0)
            fit();
        setDragMode(zoom_ > 1 ? QGraphicsView::ScrollHandDrag : QGraphicsView::NoDrag);
    }

protected:
    void resizeEvent(QResizeEvent* event) override {
        QGraphicsView::resizeEvent(event);
        fit();
    }
    void wheelEvent(QWheelEvent* event) override {
        const int delta = event->angleDelta().y();
        if (delta != 0)
            zoomBy(delta > 0 ? 1.25 : 0.8);
        event->accept();
    }
    void mouseDoubleClickEvent(QMouseEvent* event) override {
        if (!itemAt(event->pos())) {
            zoom_ = 1.0;
            fit();
        }
        QGraphicsView::mouseDoubleClickEvent(event);
    }

private:
    static constexpr double kMaxZoom = 8.0;
    double zoom_ = 1.0;
};

// a graphics item drawn without the dashed frame of a selected item: the editor marks the
// selection in red
template <class Item>
class Unframed : public Item {
public:
    void paint(QPainter* painter, const QStyleOptionGraphicsItem* option,
               QWidget* widget) override {
        QStyleOptionGraphicsItem plain(*option);
        plain.state &= ~QStyle::State_Selected;
        Item::paint(painter, &plain, widget);
    }
};

// a model's parameters with the ones in physical units (Hz, deg) first
std::vector<cpg::ParamInfo> unitsFirst(std::vector<cpg::ParamInfo> params) {
    std::stable_sort(params.begin(), params.end(),
                     [](const cpg::ParamInfo& a, const cpg::ParamInfo& b) {
                         return a.unit != cpg::ParamUnit::None && b.unit == cpg::ParamUnit::None;
                     });
    return params;
}

// a link parameter as it acts: its own, else the model's default
cpg::ParamSpec linkParam(const cpg::LinkSpec& link, const cpg::ParamInfo& info) {
    const auto it = link.params.find(info.name);
    if (it != link.params.end())
        return it->second;
    cpg::ParamSpec p;
    p.value = info.defaultValue;
    return p;
}

// the symbol of a value's unit after a number ("°", " Hz")
QString unitSuffix(cpg::ParamUnit unit) {
    switch (unit) {
        case cpg::ParamUnit::Degree:
            return QStringLiteral("\u00b0");
        case cpg::ParamUnit::Hertz:
            return QStringLiteral(" Hz");
        case cpg::ParamUnit::None:
        default:
            return QString();
    }
}

// bounds to offer when a parameter is opened: a range around its value
std::pair<double, double> suggestedBounds(const cpg::ParamInfo& info, double v) {
    double lo, hi;
    if (info.unit == cpg::ParamUnit::Degree) {
        lo = -180;
        hi = 180;
    } else if (info.unit == cpg::ParamUnit::Hertz) {
        lo = v > 0 ? v / 2 : 0.1;
        hi = v > 0 ? v * 2 : 1;
    } else {
        lo = v > 0 ? 0 : v < 0 ? 2 * v : 0;
        hi = v > 0 ? 2 * v : v < 0 ? 0 : 1;
    }
    lo = std::max(lo, info.min);
    hi = std::min(hi, info.max);
    return {std::min(lo, v), std::max(hi, v)};
}

// the legs' names in gait order, for node labels
QString legName(int leg) {
    static const char* names[] = {"LF", "RF", "LH", "RH"};
    return leg >= 0 && leg < 4 ? QString::fromLatin1(names[leg]) : QString();
}

// an arrow from the rim of the node at p to the rim of the node at q, a little to the side
// so that the two directions of a pair do not overlap
QPainterPath arrowPath(const QPointF& p, const QPointF& q, QPointF* middle, QPointF* side) {
    const QLineF line(p, q);
    const QPointF u = (q - p) / line.length();
    *side = QPointF(-u.y(), u.x());
    const QPointF shift = *side * 4;
    const QPointF a = p + u * kNodeRadius + shift, b = q - u * kNodeRadius + shift;
    *middle = (a + b) / 2;
    QPainterPath path(a);
    path.lineTo(b);
    path.moveTo(b);
    path.lineTo(b - u * 10 + *side * 5);
    path.moveTo(b);
    path.lineTo(b - u * 10 - *side * 5);
    return path;
}

// a curved arrow from the rim of the node at p to the rim of the node at q, bulging to the side
// by bend times its length (the two directions of a pair bulge to opposite sides): for the
// couplings between legs drawn side by side, which would otherwise run through the nodes
// between them
QPainterPath curvedArrowPath(const QPointF& p, const QPointF& q, double bend) {
    const QLineF line(p, q);
    const QPointF u = (q - p) / line.length();
    const QPointF side(-u.y(), u.x());
    const QPointF control = (p + q) / 2 + side * (bend * line.length());
    // leave the nodes towards the control point
    const QPointF outOfP = QLineF(p, control).unitVector().p2() - p;
    const QPointF intoQ = q - QLineF(q, control).unitVector().p2();
    const QPointF a = p + outOfP * kNodeRadius, b = q - intoQ * kNodeRadius;
    QPainterPath path(a);
    path.quadTo(control, b);
    const QPointF w(-intoQ.y(), intoQ.x());
    path.moveTo(b);
    path.lineTo(b - intoQ * 10 + w * 5);
    path.moveTo(b);
    path.lineTo(b - intoQ * 10 - w * 5);
    return path;
}

// the first of the candidate boxes (a box moved to each candidate centre) that overlaps none
// of taken, or an empty rectangle when all do
QRectF freePlace(const QRectF& box, const std::vector<QPointF>& candidates,
                 const std::vector<QRectF>& taken) {
    for (const QPointF& c : candidates) {
        QRectF r = box;
        r.moveCenter(c);
        if (std::none_of(taken.begin(), taken.end(),
                         [&r](const QRectF& t) { return t.intersects(r); }))
            return r;
    }
    return QRectF();
}

}  // namespace

CpgEditor::CpgEditor(QWidget* parent) : QWidget(parent) {
    // the graph
    scene_ = new QGraphicsScene(this);
    view_ = new GraphView(scene_, this);
    view_->setRenderHint(QPainter::Antialiasing);
    view_->setMinimumSize(200, 100);
    view_->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    view_->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    view_->setToolTip(
        tr("Click a neuron or a link to edit it. The wheel zooms; zoomed in, drag "
           "to move; a double click on the background fits the whole network."));

    // the row of buttons: model, gait template, generation, add and remove
    model_ = new QComboBox(this);
    model_->addItems(cpg::modelNames());
    model_->setToolTip(tr("The oscillator model of every neuron"));
    gait_ = new QComboBox(this);
    gait_->addItem(tr("none"), QString());
    for (const QString& g : cpg::gaitNames())
        gait_->addItem(g, g);
    gait_->setToolTip(
        tr("Gait template coupling the four leg neurons (neuron parameter 'leg': 0 LF, 1 RF, "
           "2 LH, 3 RH)"));
    generate_ = new QToolButton(this);
    generate_->setText(tr("Generate"));
    generate_->setToolTip(
        tr("Generate from structure: replace the CPG with one designed from the robot's "
           "structure and symmetries (like roombots design-cpg), with the chosen inter-leg gait"));
    generate_->setPopupMode(QToolButton::InstantPopup);
    auto* generateMenu = new QMenu(generate_);
    generateMenu->addSection(tr("From structure, with the gait"));
    for (const QString& g : symmetry::cpgGaitNames()) {
        QAction* a = generateMenu->addAction(
            g == QLatin1String("auto") ? tr("auto (by the number of legs)") : g);
        a->setData(g);
        connect(a, &QAction::triggered, this, [this, g] { Q_EMIT generateRequested(g); });
    }
    generate_->setMenu(generateMenu);
    const auto toolButton = [this](const QString& text, const QString& tip) {
        auto* b = new QToolButton(this);
        b->setText(text);
        b->setToolTip(tip);
        return b;
    };
    addNeuron_ = toolButton(tr("+ Neuron"), tr("Add a neuron on a joint"));
    addLink_ = toolButton(tr("+ Link"), tr("Add a link from one neuron to another"));
    remove_ = toolButton(tr("Remove"), tr("Remove the selected neuron (with its links) or link"));
    auto* toolbar = new QHBoxLayout;
    toolbar->addWidget(new QLabel(tr("Model:"), this));
    toolbar->addWidget(model_);
    toolbar->addWidget(new QLabel(tr("Gait:"), this));
    toolbar->addWidget(gait_);
    toolbar->addWidget(generate_);
    toolbar->addStretch(1);
    toolbar->addWidget(addNeuron_);
    toolbar->addWidget(addLink_);
    toolbar->addWidget(remove_);

    // the edit form: one parameter of the selected neuron or link
    title_ = new QLabel(this);
    param_ = new QComboBox(this);
    param_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    param_->setMinimumContentsLength(10);
    value_ = new QDoubleSpinBox(this);
    open_ = new QCheckBox(tr("open"), this);
    open_->setToolTip(tr("Open for optimization, between min and max"));
    min_ = new QDoubleSpinBox(this);
    min_->setAccessibleName(tr("Lower bound"));
    max_ = new QDoubleSpinBox(this);
    max_->setAccessibleName(tr("Upper bound"));
    share_ = new QLineEdit(this);
    share_->setPlaceholderText(tr("(none)"));
    share_->setToolTip(
        tr("Open parameters with the same share group are one optimization dimension"));
    apply_ = new QPushButton(tr("Apply"), this);
    apply_->setToolTip(tr("Enter in a field applies it too"));
    auto* editPage = new QWidget(this);
    auto* form = new QGridLayout(editPage);
    form->setContentsMargins(0, 0, 0, 0);
    // "[x] open [min] - [max]": open between the bounds
    form->addWidget(title_, 0, 0, 1, 4);
    form->addWidget(param_, 1, 0, 1, 2);
    form->addWidget(value_, 1, 2, 1, 2);
    form->addWidget(open_, 2, 0);
    form->addWidget(min_, 2, 1);
    form->addWidget(new QLabel(QStringLiteral("\u2013"), this), 2, 2, Qt::AlignCenter);
    form->addWidget(max_, 2, 3);
    form->addWidget(new QLabel(tr("Share:"), this), 3, 0);
    form->addWidget(share_, 3, 1, 1, 2);
    form->addWidget(apply_, 3, 3);
    form->setColumnStretch(1, 1);
    form->setColumnStretch(3, 1);
    form->setRowStretch(4, 1);

    // the add-neuron form: a module's joint
    newModule_ = new QComboBox(this);
    newJoint_ = new QComboBox(this);
    newId_ = new QLabel(this);
    createNeuron_ = new QPushButton(tr("Add"), this);
    auto* cancelNeuron = new QPushButton(tr("Cancel"), this);
    auto* neuronPage = new QWidget(this);
    auto* neuronForm = new QGridLayout(neuronPage);
    neuronForm->setContentsMargins(0, 0, 0, 0);
    neuronForm->addWidget(new QLabel(tr("New neuron"), this), 0, 0, 1, 4);
    neuronForm->addWidget(new QLabel(tr("Module:"), this), 1, 0);
    neuronForm->addWidget(newModule_, 1, 1);
    neuronForm->addWidget(new QLabel(tr("Joint:"), this), 1, 2);
    neuronForm->addWidget(newJoint_, 1, 3);
    neuronForm->addWidget(newId_, 2, 0, 1, 4);
    neuronForm->addWidget(createNeuron_, 3, 2);
    neuronForm->addWidget(cancelNeuron, 3, 3);
    neuronForm->setRowStretch(4, 1);
    neuronForm->setColumnStretch(1, 1);
    neuronForm->setColumnStretch(3, 1);

    // the add-link form: from one neuron to another
    newFrom_ = new QComboBox(this);
    newTo_ = new QComboBox(this);
    createLink_ = new QPushButton(tr("Add"), this);
    auto* cancelLink = new QPushButton(tr("Cancel"), this);
    auto* linkPage = new QWidget(this);
    auto* linkForm = new QGridLayout(linkPage);
    linkForm->setContentsMargins(0, 0, 0, 0);
    linkForm->addWidget(new QLabel(tr("New link (default parameters)"), this), 0, 0, 1, 4);
    linkForm->addWidget(new QLabel(tr("From:"), this), 1, 0);
    linkForm->addWidget(newFrom_, 1, 1);
    linkForm->addWidget(new QLabel(tr("To:"), this), 1, 2);
    linkForm->addWidget(newTo_, 1, 3);
    linkForm->addWidget(createLink_, 2, 2);
    linkForm->addWidget(cancelLink, 2, 3);
    linkForm->setRowStretch(3, 1);
    linkForm->setColumnStretch(1, 1);
    linkForm->setColumnStretch(3, 1);

    // long ids do not widen the form
    for (QComboBox* box : {newModule_, newJoint_, newFrom_, newTo_}) {
        box->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
        box->setMinimumContentsLength(6);
    }
    pages_ = new QStackedWidget(this);
    pages_->addWidget(editPage);
    pages_->addWidget(neuronPage);
    pages_->addWidget(linkPage);
    // what the drawing's marks mean (the link labels: the model's, setDesign())
    auto* legend = new QLabel(this);
    legend_ = legend;
    legend->setWordWrap(true);
    legend->setObjectName(QStringLiteral("cpgLegend"));
    QFont small = legend->font();
    small.setPointSizeF(small.pointSizeF() * 0.9);
    legend->setFont(small);
    auto* graph = new QVBoxLayout;
    graph->setContentsMargins(0, 0, 0, 0);
    graph->addWidget(view_, 1);
    graph->addWidget(legend);
    auto* body = new QHBoxLayout;
    body->addLayout(graph, 1);
    body->addWidget(pages_);
    pages_->setMaximumWidth(kFormWidth);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(4, 4, 4, 4);
    layout->setSpacing(4);
    layout->addLayout(toolbar);
    layout->addLayout(body, 1);

    // a click on a node or an arrow selects it, a click beside them selects nothing
    connect(scene_, &QGraphicsScene::selectionChanged, this, [this] {
        const auto items = scene_->selectedItems();
        const QGraphicsItem* item = items.isEmpty() ? nullptr : items.first();
        neuron_ = item ? item->data(kNeuronKey).toString() : QString();
        child_ = item ? item->data(kChildKey).toString() : QString();
        from_ = item ? item->data(kFromKey).toString() : QString();
        pages_->setCurrentIndex(static_cast<int>(Page::Edit));
        highlight();
        showSelected();
    });

    // the edit form asks for the parameter
    connect(param_, &QComboBox::currentTextChanged, this, [this](const QString& name) {
        (neuron_.isEmpty() ? linkParam_ : neuronParam_) = name;
        showSelected();
    });
    connect(open_, &QCheckBox::toggled, this, &CpgEditor::setBoundsEnabled);
    // Apply, or Enter in a field (or leaving it) applies what changed
    connect(apply_, &QPushButton::clicked, this, [this] { applyForm(true); });
    for (QDoubleSpinBox* box : {value_, min_, max_})
        connect(box, &QDoubleSpinBox::editingFinished, this, [this] { applyForm(false); });
    connect(share_, &QLineEdit::editingFinished, this, [this] { applyForm(false); });
    connect(open_, &QCheckBox::clicked, this, [this] { applyForm(false); });

    // the row of buttons asks for model, gait, additions and removals
    connect(model_, &QComboBox::currentTextChanged, this,
            [this](const QString& name) { Q_EMIT modelRequested(name); });
    connect(gait_, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
            [this](int i) { Q_EMIT gaitRequested(gait_->itemData(i).toString()); });
    connect(addNeuron_, &QToolButton::clicked, this, [this] { showPage(Page::AddNeuron); });
    connect(addLink_, &QToolButton::clicked, this, [this] { showPage(Page::AddLink); });
    connect(remove_, &QToolButton::clicked, this, [this] {
        if (!neuron_.isEmpty())
            Q_EMIT removeNeuronRequested(neuron_);
        else if (!child_.isEmpty())
            Q_EMIT removeLinkRequested(child_, from_);
    });
    connect(newModule_, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
            &CpgEditor::pickFreeJoint);
    connect(newJoint_, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
            &CpgEditor::updateJointBox);
    connect(createNeuron_, &QPushButton::clicked, this, [this] {
        if (newModule_->currentIndex() >= 0)
            Q_EMIT addNeuronRequested(newModule_->currentData().toString(),
                                      newJoint_->currentIndex());
    });
    connect(createLink_, &QPushButton::clicked, this, [this] {
        if (newFrom_->currentIndex() >= 0 && newTo_->currentIndex() >= 0)
            Q_EMIT addLinkRequested(newTo_->currentData().toString(),
                                    newFrom_->currentData().toString());
    });
    for (QPushButton* cancel : {cancelNeuron, cancelLink})
        connect(cancel, &QPushButton::clicked, this, [this] { showPage(Page::Edit); });

    setDesign(design_);
}

CpgEditor::~CpgEditor() {
    // the scene goes after the members: its last selection change must not reach them
    disconnect(scene_, nullptr, this, nullptr);
}

namespace {

// how a link parameter is written on the drawing
QString linkSymbol(const QString& name) {
    if (name == QLatin1String("weight"))
        return QStringLiteral("w");
    if (name == QLatin1String("phase_bias"))
        return QStringLiteral("\u03c8");
    return name;
}

}  // namespace

void CpgEditor::setDesign(const model::RobotDesign& design) {
    design_ = design;
    if (!neuron_.isEmpty() && !neuronSpec(neuron_))
        neuron_.clear();
    if (!child_.isEmpty() && !linkSpec(child_, from_)) {
        child_.clear();
        from_.clear();
    }
    rebuild();
    updateToolbar();
    updateAddForms();
    showSelected();
    // the symbols of the model's link parameters, as the links are labelled
    QStringList symbols;
    if (const auto model = cpg::findModel(design_.network().model))
        for (const cpg::ParamInfo& info : model->linkParams())
            symbols << tr("%1 %2").arg(
                linkSymbol(info.name),
                info.name == QLatin1String("k")
                    ? tr("coupling")
                    : QString(info.name).replace(QLatin1Char('_'), QLatin1Char(' ')));
    legend_->setText(
        tr("\u25ce master neuron of a leg (its leg follows its phase) \u2003 \u2192 link, "
           "labelled %1 \u2003 - - gait template coupling")
            .arg(symbols.join(QStringLiteral(", "))));
}

const cpg::NeuronSpec* CpgEditor::neuronSpec(const QString& id) const {
    for (const cpg::NeuronSpec& n : design_.network().neurons)
        if (n.id == id)
            return &n;
    return nullptr;
}

const cpg::LinkSpec* CpgEditor::linkSpec(const QString& child, const QString& from) const {
    if (const cpg::NeuronSpec* n = neuronSpec(child))
        for (const cpg::LinkSpec& l : n->links)
            if (l.from == from)
                return &l;
    return nullptr;
}

void CpgEditor::rebuild() {
    const QSignalBlocker blocker(scene_);
    scene_->clear();
    nodes_ = links_ = gaitLinks_ = 0;
    const cpg::NetworkSpec& network = design_.network();
    const auto& neurons = network.neurons;

    // neurons as the report's figures draw them: the body in a row, a column per leg
    const CpgLayout layout = layoutCpg(design_, kNodeRadius);
    std::map<QString, QPointF> centres = layout.centres;
    std::vector<QRectF> taken;  // node and label boxes, so that labels never overlap
    for (const cpg::NeuronSpec& neuron : neurons) {
        if (!centres.count(neuron.id))
            continue;
        const QPointF c = centres[neuron.id];
        const bool master = layout.masters.contains(neuron.id);
        auto* node = new Unframed<QGraphicsEllipseItem>;
        node->setRect(-kNodeRadius, -kNodeRadius, 2 * kNodeRadius, 2 * kNodeRadius);
        node->setPen(QPen(Qt::darkBlue, 2));
        node->setBrush(master ? kMasterFill : kNodeFill);
        scene_->addItem(node);
        node->setPos(c);
        node->setZValue(1);
        node->setFlag(QGraphicsItem::ItemIsSelectable);
        node->setData(kNeuronKey, neuron.id);
        node->setToolTip(master ? tr("Neuron %1 on joint J%2 of %3: the master of its leg (the "
                                     "leg's other neurons follow its phase)")
                                      .arg(neuron.id)
                                      .arg(neuron.joint)
                                      .arg(neuron.module)
                                : tr("Neuron %1 on joint J%2 of %3")
                                      .arg(neuron.id)
                                      .arg(neuron.joint)
                                      .arg(neuron.module));
        // a master neuron: a second ring
        if (master) {
            auto* ring = new QGraphicsEllipseItem(-kNodeRadius - 4, -kNodeRadius - 4,
                                                  2 * kNodeRadius + 8, 2 * kNodeRadius + 8, node);
            ring->setPen(QPen(Qt::darkBlue, 1.5));
            ring->setData(kMasterKey, true);
        }
        // the label's lines centred in the node
        const QStringList lines = nodeLabel(neuron.id).split(QLatin1Char('\n'));
        const double lineHeight = QFontMetricsF(font()).height();
        for (int k = 0; k < lines.size(); ++k) {
            auto* line = new QGraphicsSimpleTextItem(lines[k], node);
            const QRectF r = line->boundingRect();
            line->setPos(-r.width() / 2, (k - lines.size() / 2.0) * lineHeight);
        }
        taken.push_back(QRectF(c.x() - kNodeRadius - 4, c.y() - kNodeRadius - 4,
                               2 * kNodeRadius + 8, 2 * kNodeRadius + 8));
        ++nodes_;
    }
    // the headings: "body", and each leg's first module
    QFont headingFont = font();
    headingFont.setBold(true);
    for (const CpgLayout::Heading& h : layout.headings) {
        auto* text = scene_->addSimpleText(h.text, headingFont);
        text->setBrush(QColor(90, 90, 110));
        const QRectF r = text->boundingRect();
        text->setPos(h.at - r.center());
        taken.push_back(text->sceneBoundingRect());
    }

    // links as arrows from the parent's rim to the child's rim
    QFont labelFont = font();
    labelFont.setPointSizeF(labelFont.pointSizeF() * 0.85);
    for (const cpg::NeuronSpec& neuron : neurons)
        for (const cpg::LinkSpec& link : neuron.links) {
            if (!centres.count(link.from) || !centres.count(neuron.id))
                continue;
            const QPointF p = centres[link.from], q = centres[neuron.id];
            if (QLineF(p, q).length() < 2 * kNodeRadius)
                continue;
            QPointF middle, side;
            auto* arrow = new Unframed<QGraphicsPathItem>;
            // (between nodes of one row, a curve: a straight line would run through the
            // nodes between them)
            const bool sameRow = std::abs(p.y() - q.y()) < 1e-6;
            arrow->setPath(sameRow ? curvedArrowPath(p, q, 0.18) : arrowPath(p, q, &middle, &side));
            if (sameRow) {
                const QPointF u = (q - p) / QLineF(p, q).length();
                side = QPointF(-u.y(), u.x());
                middle = (p + q) / 2 + side * (0.09 * QLineF(p, q).length());
            }
            arrow->setPen(QPen(Qt::darkGray, 2));
            scene_->addItem(arrow);
            arrow->setFlag(QGraphicsItem::ItemIsSelectable);
            arrow->setData(kChildKey, neuron.id);
            arrow->setData(kFromKey, link.from);
            const QString label = linkLabel(neuron.id, link.from);
            arrow->setToolTip(tr("Link %1 \u2192 %2: %3").arg(link.from, neuron.id, label));
            // the label on a light background beside its arrow, where it overlaps no node and
            // no other label; with no such place it shows only while its link is selected
            auto* text = new QGraphicsSimpleTextItem(label);
            text->setFont(labelFont);
            const QRectF box = text->boundingRect().adjusted(-2, 0, 2, 0);
            const QPointF along = q - p;
            std::vector<QPointF> candidates;
            for (double t : {0.5, 0.38, 0.62, 0.28, 0.72})
                for (double d : {12.0, -12.0, 26.0, -26.0, 40.0, -40.0}) {
                    const QPointF m = sameRow ? middle + along * (t - 0.5) : p + along * t;
                    candidates.push_back(m + side * d);
                }
            const QRectF place = freePlace(box, candidates, taken);
            auto* back = scene_->addRect(box, Qt::NoPen, QColor(255, 255, 255, 220));
            text->setParentItem(back);
            const QPointF where = place.isNull() ? middle + side * 12 : place.center();
            back->setPos(where - box.center());
            back->setZValue(0.5);
            back->setData(kLabelKey, true);
            back->setData(kFitsKey, !place.isNull());
            back->setData(kChildKey, neuron.id);
            back->setData(kFromKey, link.from);
            if (!place.isNull())
                taken.push_back(place);
            ++links_;
        }

    // the gait template's couplings between the legs, as the network builds them
    if (!network.gait.isEmpty()) {
        try {
            const cpg::Network built(network);
            for (const cpg::Link& l : built.links()) {
                const cpg::Neuron& child = built.neuron(l.to);
                const cpg::Neuron& parent = built.neuron(l.from);
                if (child.leg < 0 || parent.leg < 0)
                    continue;
                if (!centres.count(parent.id) || !centres.count(child.id))
                    continue;
                auto* arrow =
                    scene_->addPath(curvedArrowPath(centres[parent.id], centres[child.id], 0.22),
                                    QPen(QColor(120, 160, 120), 1.5, Qt::DashLine));
                arrow->setToolTip(
                    tr("%1 template: %2 \u2192 %3").arg(network.gait, parent.id, child.id));
                ++gaitLinks_;
            }
        } catch (const Error&) {
            // a design that does not build has nothing to draw here
        }
    }
    scene_->setSceneRect(scene_->itemsBoundingRect().adjusted(-8, -8, 8, 8));
    highlight();
    fitGraph();
}

void CpgEditor::fitGraph() {
    static_cast<GraphView*>(view_)->fit();
}

void CpgEditor::highlight() {
    // the selected node or arrow in red, and selected in the scene too
    const QSignalBlocker blocker(scene_);
    for (QGraphicsItem* item : scene_->items()) {
        const QString neuron = item->data(kNeuronKey).toString();
        const QString child = item->data(kChildKey).toString();
        const QString from = item->data(kFromKey).toString();
        if (item->data(kLabelKey).toBool()) {
            // a link's label where it fits; the others while their link is selected
            item->setVisible(item->data(kFitsKey).toBool() || (child == child_ && from == from_));
            continue;
        }
        bool selected = false;
        if (auto* node = qgraphicsitem_cast<QGraphicsEllipseItem*>(item);
            node && !neuron.isEmpty()) {
            selected = neuron == neuron_;
            node->setPen(selected ? QPen(kSelected, 3) : QPen(Qt::darkBlue, 2));
        } else if (auto* arrow = qgraphicsitem_cast<QGraphicsPathItem*>(item);
                   arrow && !child.isEmpty()) {
            selected = child == child_ && from == from_;
            arrow->setPen(selected ? QPen(kSelected, 3) : QPen(Qt::darkGray, 2));
        }
        if (item->flags() & QGraphicsItem::ItemIsSelectable)
            item->setSelected(selected);
    }
}

QString CpgEditor::linkLabel(const QString& child, const QString& from) const {
    const cpg::LinkSpec* link = linkSpec(child, from);
    const auto model = cpg::findModel(design_.network().model);
    if (!link || !model)
        return QString();
    QStringList parts;
    for (const cpg::ParamInfo& info : model->linkParams()) {
        parts << QStringLiteral("%1 %2%3")
                     .arg(linkSymbol(info.name))
                     .arg(linkParam(*link, info).value)
                     .arg(unitSuffix(info.unit));
    }
    return parts.join(QStringLiteral(", "));
}

QString CpgEditor::nodeLabel(const QString& id) const {
    const cpg::NeuronSpec* n = neuronSpec(id);
    if (!n)
        return QString();
    const QString joint = QStringLiteral("J%1").arg(n->joint);
    QString label = n->id == QStringLiteral("%1.j%2").arg(n->module).arg(n->joint)
                        ? QStringLiteral("%1\n%2").arg(n->module, joint)
                        : QStringLiteral("%1\n%2 %3").arg(n->id, n->module, joint);
    const auto leg = n->params.find(QStringLiteral("leg"));
    if (leg != n->params.end() && leg->second.value >= 0)
        label += QLatin1Char(' ') + legName(static_cast<int>(leg->second.value));
    return label;
}

bool CpgEditor::selectLink(const QString& child, const QString& from) {
    const bool exists = linkSpec(child, from) != nullptr;
    neuron_.clear();
    child_ = exists ? child : QString();
    from_ = exists ? from : QString();
    pages_->setCurrentIndex(static_cast<int>(Page::Edit));
    highlight();
    showSelected();
    return exists;
}

bool CpgEditor::selectNeuron(const QString& id) {
    const bool exists = neuronSpec(id) != nullptr;
    child_.clear();
    from_.clear();
    neuron_ = exists ? id : QString();
    pages_->setCurrentIndex(static_cast<int>(Page::Edit));
    highlight();
    showSelected();
    return exists;
}

void CpgEditor::showPage(Page page) {
    if (page == Page::AddNeuron) {
        // on the selected neuron's module, at its first free joint
        if (const cpg::NeuronSpec* n = neuronSpec(neuron_)) {
            const QSignalBlocker blocker(newModule_);
            newModule_->setCurrentIndex(newModule_->findData(n->module));
        }
        pickFreeJoint();
    } else if (page == Page::AddLink) {
        // from the selected neuron
        if (!neuron_.isEmpty())
            newFrom_->setCurrentIndex(newFrom_->findData(neuron_));
        if (newTo_->currentIndex() == newFrom_->currentIndex() && newTo_->count() > 1)
            newTo_->setCurrentIndex((newFrom_->currentIndex() + 1) % newTo_->count());
    }
    if (page != Page::Edit) {
        // nothing selected while adding, so that a click selects again
        neuron_.clear();
        child_.clear();
        from_.clear();
        highlight();
        showSelected();
    }
    pages_->setCurrentIndex(static_cast<int>(page));
}

CpgEditor::Page CpgEditor::page() const {
    return static_cast<Page>(pages_->currentIndex());
}

void CpgEditor::updateToolbar() {
    const QSignalBlocker modelBlocker(model_);
    const QSignalBlocker gaitBlocker(gait_);
    model_->setCurrentIndex(model_->findText(design_.network().model));
    gait_->setCurrentIndex(std::max(0, gait_->findData(design_.network().gait)));
}

void CpgEditor::updateAddForms() {
    // modules and neurons to choose from, keeping the choices that still exist
    const QString module = newModule_->currentData().toString();
    const QString from = newFrom_->currentData().toString();
    const QString to = newTo_->currentData().toString();
    {
        const QSignalBlocker blocker(newModule_);
        newModule_->clear();
        for (const model::Module& m : design_.modules()) {
            newModule_->addItem(m.id, m.id);
            if (!m.name.isEmpty())
                newModule_->setItemData(newModule_->count() - 1, m.name, Qt::ToolTipRole);
        }
        newModule_->setCurrentIndex(std::max(0, newModule_->findData(module)));
    }
    updateJointBox();
    for (QComboBox* box : {newFrom_, newTo_}) {
        const QSignalBlocker blocker(box);
        box->clear();
        for (const cpg::NeuronSpec& n : design_.network().neurons)
            box->addItem(n.id, n.id);
    }
    newFrom_->setCurrentIndex(std::max(0, newFrom_->findData(from)));
    newTo_->setCurrentIndex(std::max(std::min(1, newTo_->count() - 1), newTo_->findData(to)));
    createLink_->setEnabled(newFrom_->count() > 0);
}

void CpgEditor::pickFreeJoint() {
    // the chosen module's first joint without a neuron
    const QString module = newModule_->currentData().toString();
    int joint = 0;
    while (joint + 1 < model::kJointCount && model::neuronOnJoint(design_.network(), module, joint))
        ++joint;
    {
        const QSignalBlocker blocker(newJoint_);
        newJoint_->setCurrentIndex(joint);
    }
    updateJointBox();
}

void CpgEditor::updateJointBox() {
    // the joints of the chosen module, with the neurons that already drive them
    const QString module = newModule_->currentData().toString();
    const int joint = std::max(0, newJoint_->currentIndex());
    {
        const QSignalBlocker blocker(newJoint_);
        newJoint_->clear();
        for (int j = 0; j < model::kJointCount; ++j) {
            const cpg::NeuronSpec* n = model::neuronOnJoint(design_.network(), module, j);
            newJoint_->addItem(n ? tr("J%1 (%2)").arg(j).arg(n->id) : tr("J%1").arg(j), j);
        }
        newJoint_->setCurrentIndex(joint);
    }
    const cpg::NeuronSpec* driven = model::neuronOnJoint(design_.network(), module, joint);
    newId_->setText(driven ? tr("J%1 has neuron %2 already").arg(joint).arg(driven->id)
                           : tr("Id: %1").arg(model::newNeuronId(design_, module, joint)));
    createNeuron_->setEnabled(!module.isEmpty());
}

std::vector<cpg::ParamInfo> CpgEditor::shownParams() const {
    const auto model = cpg::findModel(design_.network().model);
    if (!model)
        return {};
    if (neuron_.isEmpty())
        return unitsFirst(model->linkParams());
    // a neuron's parameters, then how it drives its servo (never open)
    std::vector<cpg::ParamInfo> params = unitsFirst(model->neuronParams());
    cpg::ParamInfo sign;
    sign.name = kSign;
    sign.defaultValue = 1;
    sign.min = -1;
    sign.max = 1;
    sign.integer = true;
    sign.description = tr("servo target = sign \u00d7 output + servo offset: 1 or -1");
    cpg::ParamInfo offset;
    offset.name = kServoOffset;
    offset.unit = cpg::ParamUnit::Degree;
    offset.description = tr("servo target offset [deg]");
    params.push_back(sign);
    params.push_back(offset);
    return params;
}

void CpgEditor::setBoundsEnabled() {
    const bool on = open_->isEnabled() && open_->isChecked();
    for (QWidget* w : std::initializer_list<QWidget*>{min_, max_, share_})
        w->setEnabled(on);
}

cpg::ParamSpec CpgEditor::formSpec() const {
    cpg::ParamSpec spec;
    spec.value = value_->value();
    spec.open = open_->isChecked();
    spec.min = spec.open ? min_->value() : 0.0;
    spec.max = spec.open ? max_->value() : 0.0;
    spec.share = spec.open ? share_->text().trimmed() : QString();
    return spec;
}

void CpgEditor::applyForm(bool always) {
    if (child_.isEmpty() && neuron_.isEmpty())
        return;
    const cpg::ParamSpec spec = formSpec();
    // (leaving a field unchanged edits nothing)
    if (!always && shownSpec_ && spec == *shownSpec_)
        return;
    const QString name = param_->currentText();
    const cpg::NeuronSpec* n = neuronSpec(neuron_);
    if (n && name == kSign)
        Q_EMIT neuronServoRequested(neuron_, spec.value, n->servoOffset);
    else if (n && name == kServoOffset)
        Q_EMIT neuronServoRequested(neuron_, n->sign, spec.value);
    else if (n)
        Q_EMIT neuronParamRequested(neuron_, name, spec);
    else
        Q_EMIT linkParamRequested(child_, from_, name, spec);
}

void CpgEditor::showSelected() {
    // the chosen parameter of the selected neuron or link, or nothing to edit
    const cpg::NeuronSpec* neuron = neuronSpec(neuron_);
    const cpg::LinkSpec* link = linkSpec(child_, from_);
    const bool any = neuron || link;
    remove_->setEnabled(any);
    for (QWidget* w : std::initializer_list<QWidget*>{param_, value_, open_, apply_})
        w->setEnabled(any);
    if (neuron)
        title_->setText(
            tr("Neuron %1 (%2 J%3)").arg(neuron->id).arg(neuron->module).arg(neuron->joint));
    else if (link)
        title_->setText(tr("Link %1 \u2192 %2").arg(from_, child_));
    else
        title_->setText(tr("Select a neuron or a link"));

    // the parameters of the model, keeping the one chosen last
    const std::vector<cpg::ParamInfo> params = shownParams();
    const QString wanted = neuron ? neuronParam_ : linkParam_;
    {
        const QSignalBlocker blocker(param_);
        param_->clear();
        for (const cpg::ParamInfo& info : params) {
            param_->addItem(info.name);
            param_->setItemData(param_->count() - 1, info.description, Qt::ToolTipRole);
        }
        param_->setCurrentIndex(std::max(0, param_->findText(wanted)));
    }
    const auto info = std::find_if(params.begin(), params.end(), [&](const cpg::ParamInfo& p) {
        return p.name == param_->currentText();
    });
    if (!any || info == params.end()) {
        // nothing selected: no values of an earlier selection
        shownSpec_.reset();
        for (QDoubleSpinBox* box : {value_, min_, max_})
            box->setValue(0);
        share_->clear();
        open_->setChecked(false);
        setBoundsEnabled();
        return;
    }

    // its value, open flag, bounds and group, in the parameter's unit
    const bool servo = neuron && (info->name == kSign || info->name == kServoOffset);
    cpg::ParamSpec spec;
    if (servo)
        spec.value = info->name == kSign ? neuron->sign : neuron->servoOffset;
    else
        spec = neuron ? model::neuronParam(design_.network(), *neuron, *info)
                      : linkParam(*link, *info);
    const double lo = std::isfinite(info->min) ? info->min : -kBoxRange;
    const double hi = std::isfinite(info->max) ? info->max : kBoxRange;
    const auto [suggestedMin, suggestedMax] = suggestedBounds(*info, spec.value);
    for (QDoubleSpinBox* box : {value_, min_, max_}) {
        box->setDecimals(info->integer ? 0 : 3);
        box->setRange(lo, hi);
        box->setSuffix(unitSuffix(info->unit));
    }
    // the sign goes from 1 to -1 in one step
    value_->setSingleStep(info->name == kSign ? 2 : 1);
    value_->setToolTip(info->description);
    min_->setToolTip(tr("Lower bound of %1 when open").arg(info->name));
    max_->setToolTip(tr("Upper bound of %1 when open").arg(info->name));
    value_->setValue(spec.value);
    open_->setEnabled(!info->integer && !servo);
    open_->setChecked(spec.open);
    min_->setValue(spec.open ? spec.min : suggestedMin);
    max_->setValue(spec.open ? spec.max : suggestedMax);
    share_->setText(spec.share);
    setBoundsEnabled();
    shownSpec_ = formSpec();
}

}  // namespace roombots::widgets
