#include "core/symmetry/structural_graph.h"

#include <algorithm>
#include <deque>

namespace roombots::symmetry {

using model::Face;

Face turnedFace(Face face) {
    switch (face) {
        case Face::AmX:
            return Face::BpX;
        case Face::AmY:
            return Face::BpY;
        case Face::AmZ:
            return Face::BmZ;
        case Face::ApY:
            return Face::BmY;
        case Face::ApZ:
            return Face::BpZ;
        case Face::BmY:
            return Face::ApY;
        case Face::BpZ:
            return Face::ApZ;
        case Face::BpX:
            return Face::AmX;
        case Face::BpY:
            return Face::AmY;
        case Face::BmZ:
            return Face::AmZ;
    }
    return face;
}

int faceClass(Face face) {
    // the class is named by the face of half A
    const Face a = model::halfOfFace(face) == 0 ? face : turnedFace(face);
    switch (a) {
        case Face::AmX:
            return 0;
        case Face::AmY:
            return 1;
        case Face::AmZ:
            return 2;
        case Face::ApY:
            return 3;
        case Face::ApZ:
            return 4;
        default:
            return 0;
    }
}

bool StructuralGraph::isPath() const {
    for (const auto& n : neighbours)
        if (n.size() > 2)
            return false;
    return true;
}

StructuralGraph structuralGraph(const model::RobotDesign& design) {
    StructuralGraph g;
    g.moduleCount = design.moduleCount();
    g.neighbours.resize(static_cast<size_t>(g.moduleCount));
    for (const model::Module& m : design.modules())
        g.ids.push_back(m.id);
    // one labelled edge per connection
    for (int i = 0; i < g.moduleCount; ++i) {
        const model::Module& m = design.modules()[static_cast<size_t>(i)];
        if (!m.connection)
            continue;
        const int p = design.indexOf(m.connection->parent);
        g.edges.push_back(
            {p, i, m.connection->parentFace, m.connection->childFace, m.connection->rotation});
        g.neighbours[static_cast<size_t>(p)].push_back(i);
        g.neighbours[static_cast<size_t>(i)].push_back(p);
    }
    for (auto& n : g.neighbours)
        std::sort(n.begin(), n.end());
    return g;
}

QString roleName(Role role) {
    return role == Role::Body ? QStringLiteral("body") : QStringLiteral("effector");
}

int RootedTree::height() const {
    return depth.empty() ? 0 : *std::max_element(depth.begin(), depth.end());
}

namespace {

// breadth-first distances and predecessors from start
void bfs(const StructuralGraph& g, int start, std::vector<int>& dist, std::vector<int>& pred) {
    dist.assign(static_cast<size_t>(g.moduleCount), -1);
    pred.assign(static_cast<size_t>(g.moduleCount), -1);
    std::deque<int> queue{start};
    dist[static_cast<size_t>(start)] = 0;
    while (!queue.empty()) {
        const int v = queue.front();
        queue.pop_front();
        for (int w : g.neighbours[static_cast<size_t>(v)])
            if (dist[static_cast<size_t>(w)] < 0) {
                dist[static_cast<size_t>(w)] = dist[static_cast<size_t>(v)] + 1;
                pred[static_cast<size_t>(w)] = v;
                queue.push_back(w);
            }
    }
}

// the farthest vertex (smallest index among the farthest)
int farthest(const std::vector<int>& dist) {
    int best = 0;
    for (size_t i = 0; i < dist.size(); ++i)
        if (dist[i] > dist[static_cast<size_t>(best)])
            best = static_cast<int>(i);
    return best;
}

}  // namespace

int electRoot(const StructuralGraph& graph) {
    if (graph.moduleCount <= 1)
        return 0;
    // a longest path u..v (double sweep), its middle vertex or vertices are the centres
    std::vector<int> dist, pred;
    bfs(graph, 0, dist, pred);
    const int u = farthest(dist);
    bfs(graph, u, dist, pred);
    const int v = farthest(dist);
    std::vector<int> path;
    for (int w = v; w >= 0; w = pred[static_cast<size_t>(w)])
        path.push_back(w);
    const size_t n = path.size();
    if (n % 2 == 1)
        return path[n / 2];
    // two centres, a and b, joined by an edge: the one whose side of that edge has more
    // modules, then the one with more connections, then the smaller module id (never the
    // order the file lists the modules in)
    const int a = path[n / 2 - 1], b = path[n / 2];
    auto side = [&graph](int from, int other) {
        std::vector<bool> seen(static_cast<size_t>(graph.moduleCount), false);
        seen[static_cast<size_t>(from)] = seen[static_cast<size_t>(other)] = true;
        std::vector<int> stack{from};
        int count = 0;
        while (!stack.empty()) {
            const int m = stack.back();
            stack.pop_back();
            ++count;
            for (int w : graph.neighbours[static_cast<size_t>(m)])
                if (!seen[static_cast<size_t>(w)]) {
                    seen[static_cast<size_t>(w)] = true;
                    stack.push_back(w);
                }
        }
        return count;
    };
    const int sideA = side(a, b), sideB = side(b, a);
    if (sideA != sideB)
        return sideA > sideB ? a : b;
    const size_t degreeA = graph.neighbours[static_cast<size_t>(a)].size();
    const size_t degreeB = graph.neighbours[static_cast<size_t>(b)].size();
    if (degreeA != degreeB)
        return degreeA > degreeB ? a : b;
    return graph.ids[static_cast<size_t>(a)] < graph.ids[static_cast<size_t>(b)] ? a : b;
}

RootedTree rootTree(const StructuralGraph& graph, int root) {
    RootedTree t;
    const size_t n = static_cast<size_t>(graph.moduleCount);
    t.root = root;
    t.parent.assign(n, -1);
    t.depth.assign(n, 0);
    t.children.assign(n, {});
    t.role.assign(n, Role::Body);
    // depth-first preorder with an explicit stack (deep trees must not overflow the stack)
    std::vector<int> stack{root};
    std::vector<bool> seen(n, false);
    seen[static_cast<size_t>(root)] = true;
    while (!stack.empty()) {
        const int v = stack.back();
        stack.pop_back();
        t.preorder.push_back(v);
        const auto& nb = graph.neighbours[static_cast<size_t>(v)];
        for (auto it = nb.rbegin(); it != nb.rend(); ++it) {
            if (seen[static_cast<size_t>(*it)])
                continue;
            seen[static_cast<size_t>(*it)] = true;
            t.parent[static_cast<size_t>(*it)] = v;
            t.depth[static_cast<size_t>(*it)] = t.depth[static_cast<size_t>(v)] + 1;
            stack.push_back(*it);
        }
    }
    for (int v : t.preorder)
        if (t.parent[static_cast<size_t>(v)] >= 0)
            t.children[static_cast<size_t>(t.parent[static_cast<size_t>(v)])].push_back(v);
    for (auto& c : t.children)
        std::sort(c.begin(), c.end());
    // Algorithm 1: post-order (reverse preorder visits children before parents)
    for (auto it = t.preorder.rbegin(); it != t.preorder.rend(); ++it) {
        const auto& c = t.children[static_cast<size_t>(*it)];
        const bool effector =
            c.empty() || (c.size() == 1 && t.role[static_cast<size_t>(c[0])] == Role::Effector);
        t.role[static_cast<size_t>(*it)] = effector ? Role::Effector : Role::Body;
    }
    return t;
}

std::vector<int> treePath(const RootedTree& tree, int a, int b) {
    // climb from the deeper end until both meet
    std::vector<int> fromA, fromB;
    while (a != b) {
        if (tree.depth[static_cast<size_t>(a)] >= tree.depth[static_cast<size_t>(b)]) {
            fromA.push_back(a);
            a = tree.parent[static_cast<size_t>(a)];
        } else {
            fromB.push_back(b);
            b = tree.parent[static_cast<size_t>(b)];
        }
    }
    fromA.push_back(a);
    fromA.insert(fromA.end(), fromB.rbegin(), fromB.rend());
    return fromA;
}

std::vector<Role> moduleRoles(const model::RobotDesign& design) {
    const StructuralGraph graph = structuralGraph(design);
    return rootTree(graph, electRoot(graph)).role;
}

}  // namespace roombots::symmetry
