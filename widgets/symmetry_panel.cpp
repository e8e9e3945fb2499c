#include "widgets/symmetry_panel.h"

#include "core/util/error.h"
#include "widgets/role_colours.h"

#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QTimer>
#include <QVBoxLayout>

namespace roombots::widgets {

namespace {
// item data: the two module ids of a pair
constexpr int kPairA = Qt::UserRole;
constexpr int kPairB = Qt::UserRole + 1;

QString swatch(const QColor& c) {
    return QStringLiteral("<span style=\"color:%1\">&#9632;</span>").arg(c.name());
}
}  // namespace

SymmetryPanel::SymmetryPanel(QWidget* parent) : QWidget(parent) {
    // three columns, for the wide bottom dock: the analysis and its actions, then the
    // labelled graph, then the plain module tree
    analyse_ = new QPushButton(tr("A&nalyse structure"), this);
    summary_ = new QLabel(this);
    summary_->setWordWrap(true);
    summary_->setTextFormat(Qt::RichText);
    summary_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
    apply_ = new QPushButton(tr("Apply most symmetric &posture"), this);
    apply_->setToolTip(tr("Set the body joints to the posture found (one undo step)"));
    feedback_ = new QLabel(this);
    feedback_->setWordWrap(true);
    auto* actions = new QVBoxLayout;
    actions->addWidget(analyse_);
    actions->addWidget(summary_, 1);
    actions->addWidget(apply_);
    actions->addWidget(feedback_);

    auto* graphs = new QGridLayout;
    labelledTitle_ = new QLabel(this);
    labelledTitle_->setWordWrap(true);
    labelledTitle_->setToolTip(
        tr("The structural graph with each connection labelled by how it is made (which faces, "
           "which rotation): its automorphisms are the robot's candidate symmetries"));
    plainTitle_ = new QLabel(this);
    plainTitle_->setWordWrap(true);
    plainTitle_->setToolTip(
        tr("The module tree alone, connections unlabelled: legs that are attached differently "
           "but are the same shape show up here (used to share leg parameters)"));
    generators_ = new QListWidget(this);
    plainGenerators_ = new QListWidget(this);
    pairs_ = new QListWidget(this);
    plainPairs_ = new QListWidget(this);
    for (QListWidget* list : {generators_, plainGenerators_})
        list->setToolTip(tr("Automorphism generators as cycles of modules"));
    for (QListWidget* list : {pairs_, plainPairs_})
        list->setToolTip(
            tr("Module pairs exchanged by an involution at the most symmetric posture, with "
               "the distance of T\u00b2 from the identity; select one to see it in 3D"));
    // per graph: its title over two lists side by side, generators and pairs
    graphs->addWidget(labelledTitle_, 0, 0, 1, 2);
    graphs->addWidget(plainTitle_, 0, 2, 1, 2);
    graphs->addWidget(new QLabel(tr("Generators:"), this), 1, 0);
    graphs->addWidget(new QLabel(tr("Symmetric pairs:"), this), 1, 1);
    graphs->addWidget(new QLabel(tr("Generators:"), this), 1, 2);
    graphs->addWidget(new QLabel(tr("More leg pairs:"), this), 1, 3);
    graphs->addWidget(generators_, 2, 0);
    graphs->addWidget(pairs_, 2, 1);
    graphs->addWidget(plainGenerators_, 2, 2);
    graphs->addWidget(plainPairs_, 2, 3);
    graphs->setRowStretch(2, 1);
    for (QListWidget* list : {generators_, pairs_, plainGenerators_, plainPairs_})
        list->setMinimumHeight(60);
    plainPairs_->setToolTip(plainPairs_->toolTip() +
                            tr(" (pairs of the plain tree that are not already labelled-graph "
                               "pairs)"));
    auto* layout = new QHBoxLayout(this);
    layout->addLayout(actions, 2);
    layout->addLayout(graphs, 5);

    connect(analyse_, &QPushButton::clicked, this, &SymmetryPanel::analyse);
    // once analysed, the results follow the design (a burst of edits is analysed once)
    again_ = new QTimer(this);
    again_->setSingleShot(true);
    again_->setInterval(150);
    connect(again_, &QTimer::timeout, this, [this] { run(); });
    connect(apply_, &QPushButton::clicked, this, [this] {
        if (analysis_)
            Q_EMIT applyPostureRequested(analysis_->posture.joints);
    });
    // one selected pair across both lists
    for (QListWidget* list : {pairs_, plainPairs_}) {
        QListWidget* other = list == pairs_ ? plainPairs_ : pairs_;
        connect(list, &QListWidget::currentItemChanged, this, [this, other](QListWidgetItem* item) {
            if (!item) {
                Q_EMIT pairSelected(QString(), QString());
                return;
            }
            const QSignalBlocker blocker(other);
            other->setCurrentItem(nullptr);
            Q_EMIT pairSelected(item->data(kPairA).toString(), item->data(kPairB).toString());
        });
    }
    setDesign(design_);
}

void SymmetryPanel::setDesign(const model::RobotDesign& design) {
    design_ = design;
    clearResults();
    feedback_->clear();
    if (live_) {
        summary_->setText(tr("Analysing the changed design\u2026"));
        again_->start();
    }
}

void SymmetryPanel::clearResults() {
    analysis_.reset();
    for (QListWidget* list : {generators_, pairs_, plainGenerators_, plainPairs_})
        list->clear();
    apply_->setEnabled(false);
    labelledTitle_->setText(tr("<b>Labelled graph</b>"));
    plainTitle_->setText(tr("<b>Plain module tree</b>"));
    summary_->setText(
        tr("Analyse to see the body and effector modules, the symmetries of the labelled "
           "graph and of the plain module tree, and the most symmetric posture."));
}

bool SymmetryPanel::isAnalysisDue() const {
    return again_->isActive();
}

void SymmetryPanel::showFeedback(const QString& text) {
    feedback_->setText(text);
}

QString SymmetryPanel::rootExplanation() const {
    // the root of the analysis is the centre of the module tree: why, and against the file's
    const symmetry::RootedTree& t = analysis_->tree;
    const QString root = design_.modules()[static_cast<size_t>(t.root)].id;
    const QString fileRoot = design_.modules().front().id;
    QString text =
        tr("Root <b>%1</b>: the centre of the module tree (the middle of its longest "
           "path, so that every module is at most %2 away, as the "
           "classification needs)")
            .arg(root.toHtmlEscaped())
            .arg(t.height() == 1 ? tr("1 connection") : tr("%1 connections").arg(t.height()));
    if (t.root != 0)
        text += tr("; the file's root %1 is off-centre").arg(fileRoot.toHtmlEscaped());
    return text + QLatin1Char('.');
}

bool SymmetryPanel::analyse() {
    feedback_->clear();
    live_ = run();
    return live_;
}

bool SymmetryPanel::run() {
    again_->stop();
    clearResults();
    try {
        analysis_ = symmetry::analyzeStructure(design_);
    } catch (const Error& e) {
        summary_->setText(tr("Analysis failed: %1").arg(e.message().toHtmlEscaped()));
        return false;
    }
    const symmetry::StructureAnalysis& a = *analysis_;
    auto idOf = [this](int i) { return design_.modules()[static_cast<size_t>(i)].id; };

    // roles, in the 3D view's colours
    QStringList bodies, effectors;
    for (int i = 0; i < design_.moduleCount(); ++i)
        (a.tree.role[static_cast<size_t>(i)] == symmetry::Role::Effector ? effectors : bodies)
            << idOf(i).toHtmlEscaped();
    summary_->setText(
        rootExplanation() + QStringLiteral("<br>") +
        tr("%1 Body: %2<br>%3 Effectors (legs): %4")
            .arg(swatch(bodyColour()), bodies.join(QStringLiteral(", ")), swatch(effectorColour()),
                 effectors.isEmpty() ? tr("none") : effectors.join(QStringLiteral(", "))));

    // the two graphs
    labelledTitle_->setText(
        tr("<b>Labelled graph</b>: group of order %1").arg(a.labelled.size, 0, 'g', 12));
    plainTitle_->setText(
        tr("<b>Plain module tree</b>: group of order %1").arg(a.plain.size, 0, 'g', 12));
    fillGenerators(generators_, a.labelled);
    fillGenerators(plainGenerators_, a.plain);
    fillPairs(pairs_, a.symmetricPairs);
    fillPairs(plainPairs_, a.plainSymmetricPairs);
    // (nothing to apply without a candidate pair: the posture is the design's)
    apply_->setEnabled(!a.posture.joints.empty() && !a.candidates.empty());
    return true;
}

void SymmetryPanel::fillGenerators(QListWidget* list, const symmetry::AutomorphismGroup& group) {
    // generators as cycles of module ids
    list->clear();
    for (const symmetry::ModulePermutation& g : group.generators) {
        QStringList cycles;
        for (const std::vector<int>& c : symmetry::cycles(g)) {
            QStringList ids;
            for (int m : c)
                ids << design_.modules()[static_cast<size_t>(m)].id;
            cycles << QLatin1Char('(') + ids.join(QLatin1Char(' ')) + QLatin1Char(')');
        }
        list->addItem(cycles.join(QString()));
    }
    if (group.generators.empty()) {
        list->addItem(tr("none (only the identity)"));
        list->item(0)->setFlags(Qt::NoItemFlags);
    }
}

void SymmetryPanel::fillPairs(QListWidget* list, const std::vector<symmetry::PairSymmetry>& pairs) {
    list->clear();
    for (const symmetry::PairSymmetry& p : pairs) {
        const QString a = design_.modules()[static_cast<size_t>(p.a)].id;
        const QString b = design_.modules()[static_cast<size_t>(p.b)].id;
        auto* item = new QListWidgetItem(QStringLiteral("%1 \u2194 %2  (%3\u00b0)%4")
                                             .arg(a, b)
                                             .arg(p.distance, 0, 'f', 2)
                                             .arg(p.turned ? tr(", turned") : QString()),
                                         list);
        item->setData(kPairA, a);
        item->setData(kPairB, b);
    }
    if (pairs.empty()) {
        list->addItem(tr("none"));
        list->item(0)->setFlags(Qt::NoItemFlags);
    }
}

}  // namespace roombots::widgets
