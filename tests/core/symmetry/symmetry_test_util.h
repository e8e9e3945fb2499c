#pragma once
// Robots with known structure for the symmetry tests, and brute-force references.

#include "core/model/config_xml.h"
#include "core/model/robot_design.h"
#include "core/symmetry/structural_graph.h"

#include <QString>
#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

namespace symtest {

using roombots::model::Face;
using roombots::model::RobotDesign;

inline QString mid(int i) {
    return QStringLiteral("m%1").arg(i);
}

// n modules end to end, B+x against A-x
inline RobotDesign chain(int n) {
    RobotDesign d(mid(0));
    for (int i = 1; i < n; ++i)
        d.addModule(mid(i - 1), Face::BpX, mid(i), Face::AmX, 0);
    return d;
}

// a centre module with one leg (attached by its A-x, rotation 0) on each of the faces
inline RobotDesign star(const std::vector<Face>& faces) {
    RobotDesign d(mid(0));
    for (size_t i = 0; i < faces.size(); ++i)
        d.addModule(mid(0), faces[i], mid(static_cast<int>(i) + 1), Face::AmX, 0);
    return d;
}

inline roombots::model::RobotConfig config(const char* name) {
    auto r = roombots::model::readConfigFile(
        QStringLiteral(ROOMBOTS_CONFIGS_DIR "/%1.xml").arg(QString::fromLatin1(name)));
    return *r.config;
}

// a random tree of n modules; faces drawn from the first faceKinds faces, rotations from
// the first rotations; modules that would overlap are drawn again
inline RobotDesign randomTree(int n, unsigned seed, int faceKinds = 10, int rotations = 4) {
    std::mt19937 rng(seed);
    RobotDesign d(mid(0));
    int tries = 0;
    while (d.moduleCount() < n && tries++ < 100 * n) {
        std::uniform_int_distribution<int> parent(0, d.moduleCount() - 1);
        std::uniform_int_distribution<int> face(0, faceKinds - 1), rot(0, rotations - 1);
        const QString p = d.modules()[static_cast<size_t>(parent(rng))].id;
        const Face pf = roombots::model::allFaces()[static_cast<size_t>(face(rng))];
        if (!d.isFaceFree(p, pf))
            continue;
        d.addModule(p, pf, mid(d.moduleCount()), Face::AmX, rot(rng));
    }
    return d;
}

// brute force: the number of module permutations preserving the plain tree
inline int bruteForcePlainGroup(const roombots::symmetry::StructuralGraph& g) {
    std::vector<int> p(static_cast<size_t>(g.moduleCount));
    std::iota(p.begin(), p.end(), 0);
    int count = 0;
    do {
        bool ok = true;
        for (const auto& e : g.edges) {
            const auto& nb = g.neighbours[static_cast<size_t>(p[static_cast<size_t>(e.a)])];
            ok = ok && std::binary_search(nb.begin(), nb.end(), p[static_cast<size_t>(e.b)]);
        }
        count += ok;
    } while (std::next_permutation(p.begin(), p.end()));
    return count;
}

// brute force: module permutations for which some choice of turns (S or not, per module)
// maps every connection onto a connection with the same faces (after the turns) and rotation
inline int bruteForceLabelledGroup(const roombots::symmetry::StructuralGraph& g) {
    using roombots::symmetry::turnedFace;
    const int n = g.moduleCount;
    std::vector<int> p(static_cast<size_t>(n));
    std::iota(p.begin(), p.end(), 0);
    int count = 0;
    do {
        bool any = false;
        for (int turns = 0; turns < (1 << n) && !any; ++turns) {
            const auto image = [&](int m, Face f) { return (turns >> m) & 1 ? turnedFace(f) : f; };
            bool ok = true;
            for (const auto& e : g.edges) {
                const int a = p[static_cast<size_t>(e.a)], b = p[static_cast<size_t>(e.b)];
                const Face fa = image(e.a, e.faceA), fb = image(e.b, e.faceB);
                bool found = false;
                for (const auto& f : g.edges)
                    found = found || (f.rotation == e.rotation &&
                                      ((f.a == a && f.b == b && f.faceA == fa && f.faceB == fb) ||
                                       (f.a == b && f.b == a && f.faceA == fb && f.faceB == fa)));
                ok = ok && found;
            }
            any = ok;
        }
        count += any;
    } while (std::next_permutation(p.begin(), p.end()));
    return count;
}

}  // namespace symtest
