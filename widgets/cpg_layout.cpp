#include "widgets/cpg_layout.h"

#include "core/symmetry/structural_graph.h"

#include <algorithm>
#include <tuple>

namespace roombots::widgets {

namespace {
// neurons per row of the body before it wraps
constexpr int kBodyPerRow = 8;
// the gait templates' names of the legs 0..3
const char* const kLegNames[] = {"LF", "RF", "LH", "RH"};

int legParam(const cpg::NeuronSpec& n) {
    const auto it = n.params.find(QStringLiteral("leg"));
    return it == n.params.end() ? -1 : static_cast<int>(it->second.value);
}
}  // namespace

CpgLayout layoutCpg(const model::RobotDesign& design, double nodeRadius) {
    CpgLayout layout;
    const auto& neurons = design.network().neurons;
    if (neurons.empty())
        return layout;
    const double dx = 2 * nodeRadius + 110;  // room for the link labels between columns
    const double dy = 2 * nodeRadius + 60;

    // the module tree on its elected root, with the roles
    const symmetry::StructuralGraph graph = symmetry::structuralGraph(design);
    const symmetry::RootedTree tree = symmetry::rootTree(graph, symmetry::electRoot(graph));
    std::vector<int> preorderRank(static_cast<size_t>(design.moduleCount()), 0);
    for (size_t k = 0; k < tree.preorder.size(); ++k)
        preorderRank[static_cast<size_t>(tree.preorder[k])] = static_cast<int>(k);
    // a leg is an effector module hanging from the body (or the whole robot when it has no
    // body) with everything below it; its base is that module
    auto baseOf = [&](int m) {
        while (tree.parent[static_cast<size_t>(m)] >= 0 &&
               tree.role[static_cast<size_t>(tree.parent[static_cast<size_t>(m)])] ==
                   symmetry::Role::Effector)
            m = tree.parent[static_cast<size_t>(m)];
        return m;
    };

    // body neurons and legs
    std::vector<const cpg::NeuronSpec*> body;
    std::map<int, std::vector<const cpg::NeuronSpec*>> legs;  // by base module
    for (const cpg::NeuronSpec& n : neurons) {
        const int m = design.indexOf(n.module);
        if (m < 0 || tree.role[static_cast<size_t>(m)] == symmetry::Role::Body)
            body.push_back(&n);
        else
            legs[baseOf(m)].push_back(&n);
    }
    auto treeOrder = [&](const cpg::NeuronSpec* a, const cpg::NeuronSpec* b) {
        const int ma = std::max(0, design.indexOf(a->module));
        const int mb = std::max(0, design.indexOf(b->module));
        return std::make_tuple(tree.depth[static_cast<size_t>(ma)],
                               preorderRank[static_cast<size_t>(ma)], a->joint, a->id) <
               std::make_tuple(tree.depth[static_cast<size_t>(mb)],
                               preorderRank[static_cast<size_t>(mb)], b->joint, b->id);
    };
    std::stable_sort(body.begin(), body.end(), [&](auto* a, auto* b) {
        const int ma = std::max(0, design.indexOf(a->module));
        const int mb = std::max(0, design.indexOf(b->module));
        return std::make_tuple(preorderRank[static_cast<size_t>(ma)], a->joint) <
               std::make_tuple(preorderRank[static_cast<size_t>(mb)], b->joint);
    });

    // the legs in template order (their masters' "leg"), else in the design's order
    struct Leg {
        int base;
        int place;
        std::vector<const cpg::NeuronSpec*> neurons;
    };
    std::vector<Leg> columns;
    for (auto& [base, members] : legs) {
        std::stable_sort(members.begin(), members.end(), treeOrder);
        int place = -1;
        for (const cpg::NeuronSpec* n : members)
            if (legParam(*n) >= 0)
                place = legParam(*n);
        columns.push_back({base, place, members});
    }
    std::stable_sort(columns.begin(), columns.end(), [](const Leg& a, const Leg& b) {
        const int pa = a.place >= 0 ? a.place : 1000 + a.base;
        const int pb = b.place >= 0 ? b.place : 1000 + b.base;
        return pa < pb;
    });

    // the body row(s) on top, centred over the legs; a body neuron linked to legs goes over
    // them (the mean of their columns), the others keep their place in the module tree, so
    // that the links from the body to the legs do not cross
    const int legCount = static_cast<int>(columns.size());
    const double legWidth = (std::max(1, legCount) - 1) * dx;
    std::map<QString, int> columnOf;
    for (int c = 0; c < legCount; ++c)
        for (const cpg::NeuronSpec* n : columns[static_cast<size_t>(c)].neurons)
            columnOf[n->id] = c;
    std::map<QString, std::vector<int>> legsOfBody;
    for (const cpg::NeuronSpec& n : neurons)
        for (const cpg::LinkSpec& l : n.links) {
            if (columnOf.count(n.id) && !columnOf.count(l.from))
                legsOfBody[l.from].push_back(columnOf[n.id]);
            if (columnOf.count(l.from) && !columnOf.count(n.id))
                legsOfBody[n.id].push_back(columnOf[l.from]);
        }
    std::map<QString, double> wanted;
    for (size_t i = 0; i < body.size(); ++i) {
        const auto legsOf = legsOfBody.find(body[i]->id);
        double x = body.size() > 1
                       ? legWidth * static_cast<double>(i) / static_cast<double>(body.size() - 1)
                       : legWidth / 2;
        if (legsOf != legsOfBody.end()) {
            double sum = 0;
            for (int c : legsOf->second)
                sum += c * dx;
            x = sum / static_cast<double>(legsOf->second.size());
        }
        wanted[body[i]->id] = x;
    }
    std::stable_sort(body.begin(), body.end(),
                     [&](auto* a, auto* b) { return wanted[a->id] < wanted[b->id] - 1e-9; });
    const int bodyRows = (static_cast<int>(body.size()) + kBodyPerRow - 1) / kBodyPerRow;
    for (size_t i = 0; i < body.size(); ++i) {
        const int row = static_cast<int>(i) / kBodyPerRow;
        const int inRow =
            std::min<int>(kBodyPerRow, static_cast<int>(body.size()) - row * kBodyPerRow);
        const int col = static_cast<int>(i) % kBodyPerRow;
        const double x = legWidth / 2 + (col - (inRow - 1) / 2.0) * dx;
        layout.centres[body[i]->id] = QPointF(x, row * dy);
    }
    if (!body.empty())
        layout.headings.push_back(
            {QStringLiteral("body"), QPointF(legWidth / 2, -nodeRadius - 18)});

    // the legs below, a column each, the master first
    const double top = bodyRows > 0 ? (bodyRows + 0.4) * dy : 0;
    for (int c = 0; c < legCount; ++c) {
        const Leg& leg = columns[static_cast<size_t>(c)];
        const double x = c * dx;
        for (size_t k = 0; k < leg.neurons.size(); ++k)
            layout.centres[leg.neurons[k]->id] = QPointF(x, top + static_cast<double>(k) * dy);
        layout.masters.insert(leg.neurons.front()->id);
        QString title = design.modules()[static_cast<size_t>(leg.base)].id;
        if (leg.place >= 0 && leg.place < 4)
            title += QStringLiteral(" (%1)").arg(QLatin1String(kLegNames[leg.place]));
        // (under the column: the links from the body arrive from above)
        const double bottom = top + static_cast<double>(leg.neurons.size() - 1) * dy;
        layout.headings.push_back({title, QPointF(x, bottom + nodeRadius + 18)});
    }

    // the bounds of everything drawn
    bool first = true;
    for (const auto& [id, c] : layout.centres) {
        const QRectF r(c.x() - nodeRadius, c.y() - nodeRadius, 2 * nodeRadius, 2 * nodeRadius);
        layout.bounds = first ? r : layout.bounds.united(r);
        first = false;
    }
    for (const CpgLayout::Heading& h : layout.headings)
        layout.bounds = layout.bounds.united(QRectF(h.at.x() - 40, h.at.y() - 10, 80, 20));
    return layout;
}

}  // namespace roombots::widgets
