#include "core/symmetry/automorphisms.h"

#include <bliss/graph.hh>

#include <algorithm>
#include <array>
#include <numeric>

namespace roombots::symmetry {

namespace {

// vertex colours of the labelled encoding
constexpr unsigned kModuleColour = 0;
constexpr unsigned kHalfColour = 1;
constexpr unsigned kFaceColour = 2;                                   // + face class (0..4)
constexpr unsigned kConnectorColour = kFaceColour + kFaceClassCount;  // + rotation (0..3)

struct Collector {
    int modules = 0;
    std::vector<ModulePermutation> generators;
    std::vector<std::array<unsigned, 2>> halves;  // half vertices by module (labelled only)
    std::vector<bool> turnedInPlace;
};

// bliss hook: keep the generator's action on the module vertices 0..modules-1
void collect(void* user, unsigned int, const unsigned int* aut) {
    auto* c = static_cast<Collector*>(user);
    ModulePermutation p(static_cast<size_t>(c->modules));
    bool identity = true;
    for (int i = 0; i < c->modules; ++i) {
        p[static_cast<size_t>(i)] = static_cast<int>(aut[i]);
        identity = identity && aut[i] == static_cast<unsigned>(i);
    }
    if (identity)
        return;
    // a module left in place whose halves are exchanged is turned by S
    for (size_t i = 0; i < c->halves.size(); ++i) {
        const auto& h = c->halves[i];
        if (p[i] == static_cast<int>(i) && h[0] != h[1] && aut[h[0]] == h[1])
            c->turnedInPlace[i] = true;
    }
    c->generators.push_back(std::move(p));
}

// union-find root
int findRoot(std::vector<int>& up, int i) {
    while (up[static_cast<size_t>(i)] != i) {
        up[static_cast<size_t>(i)] = up[static_cast<size_t>(up[static_cast<size_t>(i)])];
        i = up[static_cast<size_t>(i)];
    }
    return i;
}

AutomorphismGroup solve(bliss::Graph& g, int modules,
                        const std::vector<std::array<unsigned, 2>>& halves = {}) {
    Collector c;
    c.modules = modules;
    c.halves = halves;
    c.turnedInPlace.assign(halves.size(), false);
    // component recursion off: bliss 0.73 leaks its component buffers (Partition::cr_init),
    // and trees of a few hundred vertices do not need it
    g.set_component_recursion(false);
    bliss::Stats stats;
    g.find_automorphisms(stats, &collect, &c);
    AutomorphismGroup group;
    group.generators = std::move(c.generators);
    group.size = static_cast<double>(stats.get_group_size_approx());
    // orbits: modules joined by every generator
    std::vector<int> up(static_cast<size_t>(modules));
    std::iota(up.begin(), up.end(), 0);
    for (const ModulePermutation& p : group.generators)
        for (int i = 0; i < modules; ++i) {
            const int a = findRoot(up, i), b = findRoot(up, p[static_cast<size_t>(i)]);
            up[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
        }
    std::vector<std::vector<int>> byRoot(static_cast<size_t>(modules));
    for (int i = 0; i < modules; ++i)
        byRoot[static_cast<size_t>(findRoot(up, i))].push_back(i);
    for (auto& o : byRoot)
        if (!o.empty())
            group.orbits.push_back(std::move(o));
    for (size_t i = 0; i < c.turnedInPlace.size(); ++i)
        if (c.turnedInPlace[i])
            group.turnedInPlace.push_back(static_cast<int>(i));
    return group;
}

}  // namespace

AutomorphismGroup labelledAutomorphisms(const StructuralGraph& graph) {
    const int n = graph.moduleCount;
    bliss::Graph g(0);
    // module vertices first, so that indices 0..n-1 are the modules
    for (int i = 0; i < n; ++i)
        g.add_vertex(kModuleColour);
    // each connected module has two half vertices; swapping them is the module's turn S
    std::vector<std::array<unsigned, 2>> halves(static_cast<size_t>(n), {{0, 0}});
    for (int i = 0; i < n; ++i) {
        if (graph.neighbours[static_cast<size_t>(i)].empty())
            continue;  // a lone module: its turn moves no module, leave it out of the group
        for (int h = 0; h < 2; ++h) {
            halves[static_cast<size_t>(i)][static_cast<size_t>(h)] = g.add_vertex(kHalfColour);
            g.add_edge(static_cast<unsigned>(i),
                       halves[static_cast<size_t>(i)][static_cast<size_t>(h)]);
        }
    }
    // a connection: face vertex (on its half) - connector vertex - face vertex
    for (const StructuralEdge& e : graph.edges) {
        const auto face = [&](int module, model::Face f) {
            const unsigned v = g.add_vertex(kFaceColour + static_cast<unsigned>(faceClass(f)));
            g.add_edge(
                halves[static_cast<size_t>(module)][static_cast<size_t>(model::halfOfFace(f))], v);
            return v;
        };
        const unsigned fa = face(e.a, e.faceA);
        const unsigned fb = face(e.b, e.faceB);
        const unsigned c = g.add_vertex(kConnectorColour + static_cast<unsigned>(e.rotation));
        g.add_edge(fa, c);
        g.add_edge(c, fb);
    }
    return solve(g, n, halves);
}

AutomorphismGroup plainAutomorphisms(const StructuralGraph& graph) {
    bliss::Graph g(0);
    for (int i = 0; i < graph.moduleCount; ++i)
        g.add_vertex(kModuleColour);
    for (const StructuralEdge& e : graph.edges)
        g.add_edge(static_cast<unsigned>(e.a), static_cast<unsigned>(e.b));
    return solve(g, graph.moduleCount);
}

std::vector<std::pair<int, int>> orbitPairs(const AutomorphismGroup& group) {
    std::vector<std::pair<int, int>> pairs;
    for (const auto& o : group.orbits)
        for (size_t i = 0; i < o.size(); ++i)
            for (size_t j = i + 1; j < o.size(); ++j)
                pairs.emplace_back(o[i], o[j]);
    for (int m : group.turnedInPlace)
        pairs.emplace_back(m, m);
    std::sort(pairs.begin(), pairs.end());
    return pairs;
}

std::vector<std::vector<int>> cycles(const ModulePermutation& permutation) {
    std::vector<std::vector<int>> result;
    std::vector<bool> seen(permutation.size(), false);
    for (size_t i = 0; i < permutation.size(); ++i) {
        if (seen[i] || permutation[i] == static_cast<int>(i))
            continue;
        std::vector<int> c;
        for (int j = static_cast<int>(i); !seen[static_cast<size_t>(j)];
             j = permutation[static_cast<size_t>(j)]) {
            seen[static_cast<size_t>(j)] = true;
            c.push_back(j);
        }
        result.push_back(std::move(c));
    }
    return result;
}

}  // namespace roombots::symmetry
