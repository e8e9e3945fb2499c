#include "widgets/symmetry_panel.h"

#include "core/util/error.h"

#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QVBoxLayout>

namespace roombots::widgets {

SymmetryPanel::SymmetryPanel(QWidget* parent) : QWidget(parent) {
    auto* layout = new QVBoxLayout(this);
    analyse_ = new QPushButton(tr("A&nalyse structure"), this);
    layout->addWidget(analyse_);
    summary_ = new QLabel(this);
    summary_->setWordWrap(true);
    layout->addWidget(summary_);
    layout->addWidget(new QLabel(tr("Automorphism generators:"), this));
    generators_ = new QListWidget(this);
    layout->addWidget(generators_, 1);
    layout->addWidget(new QLabel(tr("Symmetric pairs:"), this));
    pairs_ = new QListWidget(this);
    layout->addWidget(pairs_, 1);
    apply_ = new QPushButton(tr("Apply most symmetric &posture"), this);
    layout->addWidget(apply_);

    connect(analyse_, &QPushButton::clicked, this, &SymmetryPanel::analyse);
    connect(apply_, &QPushButton::clicked, this, [this] {
        if (analysis_)
            Q_EMIT applyPostureRequested(analysis_->posture.joints);
    });
    connect(pairs_, &QListWidget::currentRowChanged, this, [this](int row) {
        if (!analysis_ || row < 0 || row >= static_cast<int>(analysis_->symmetricPairs.size())) {
            Q_EMIT pairSelected(QString(), QString());
            return;
        }
        const symmetry::PairSymmetry& p = analysis_->symmetricPairs[static_cast<size_t>(row)];
        Q_EMIT pairSelected(design_.modules()[static_cast<size_t>(p.a)].id,
                            design_.modules()[static_cast<size_t>(p.b)].id);
    });
    setDesign(design_);
}

void SymmetryPanel::setDesign(const model::RobotDesign& design) {
    const bool hadResults = analysis_.has_value();
    design_ = design;
    analysis_.reset();
    generators_->clear();
    pairs_->clear();
    apply_->setEnabled(false);
    summary_->setText(
        tr("Analyse to see body and effector modules, symmetries and the most "
           "symmetric posture."));
    if (hadResults)
        Q_EMIT rolesChanged({});
}

bool SymmetryPanel::analyse() {
    const model::RobotDesign design = design_;
    setDesign(design);
    try {
        analysis_ = symmetry::analyzeStructure(design_);
    } catch (const Error& e) {
        summary_->setText(tr("Analysis failed: %1").arg(e.message()));
        return false;
    }
    const symmetry::StructureAnalysis& a = *analysis_;
    auto idOf = [this](int i) { return design_.modules()[static_cast<size_t>(i)].id; };

    // roles
    std::vector<bool> effector;
    QStringList bodies, effectors;
    for (int i = 0; i < design_.moduleCount(); ++i) {
        const bool e = a.tree.role[static_cast<size_t>(i)] == symmetry::Role::Effector;
        effector.push_back(e);
        (e ? effectors : bodies) << idOf(i);
    }
    summary_->setText(
        tr("Root %1. Body: %2. Effectors: %3. Group order %4.")
            .arg(idOf(a.tree.root), bodies.join(QStringLiteral(", ")),
                 effectors.isEmpty() ? tr("none") : effectors.join(QStringLiteral(", ")))
            .arg(a.labelled.size));

    // generators as cycles of module ids
    for (const symmetry::ModulePermutation& g : a.labelled.generators) {
        QStringList cycles;
        for (const std::vector<int>& c : symmetry::cycles(g)) {
            QStringList ids;
            for (int m : c)
                ids << idOf(m);
            cycles << QLatin1Char('(') + ids.join(QLatin1Char(' ')) + QLatin1Char(')');
        }
        generators_->addItem(cycles.join(QString()));
    }
    // truly symmetric pairs at the posture
    for (const symmetry::PairSymmetry& p : a.symmetricPairs)
        pairs_->addItem(QStringLiteral("%1 \u2194 %2  (%3\u00b0)")
                            .arg(idOf(p.a), idOf(p.b))
                            .arg(p.distance, 0, 'f', 2));
    apply_->setEnabled(!a.posture.joints.empty());
    Q_EMIT rolesChanged(effector);
    return true;
}

}  // namespace roombots::widgets
