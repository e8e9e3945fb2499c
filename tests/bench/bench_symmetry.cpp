// Structure analysis speed (report chapter 4): random 50-module trees, the whole analysis
// (graph, root, roles, both automorphism groups, the symmetric posture search). Prints the
// mean and the largest time per tree; the target is < 100 ms each.
#include "core/symmetry/analysis.h"

#include <QElapsedTimer>
#include <algorithm>
#include <cstdio>
#include <random>

using namespace roombots;

namespace {

// a random tree of n modules; few face kinds and rotations so that symmetries are common
model::RobotDesign randomTree(int n, unsigned seed, int faceKinds, int rotations) {
    std::mt19937 rng(seed);
    model::RobotDesign d(QStringLiteral("m0"));
    int tries = 0;
    while (d.moduleCount() < n && tries++ < 1000 * n) {
        std::uniform_int_distribution<int> parent(0, d.moduleCount() - 1);
        std::uniform_int_distribution<int> face(0, faceKinds - 1), rot(0, rotations - 1);
        const QString p = d.modules()[size_t(parent(rng))].id;
        const model::Face pf = model::allFaces()[size_t(face(rng))];
        if (d.isFaceFree(p, pf))
            d.addModule(p, pf, QStringLiteral("m%1").arg(d.moduleCount()), model::Face::AmX,
                        rot(rng));
    }
    return d;
}

// a root with two copies of one random branch on faces A-x and B+x (exchanged by the root's
// turn): a labelled symmetry of order 2 with about n/2 candidate pairs
model::RobotDesign mirroredTree(int n, unsigned seed) {
    std::mt19937 rng(seed);
    model::RobotDesign d(QStringLiteral("root"));
    d.addModule(QStringLiteral("root"), model::Face::AmX, QStringLiteral("a0"), model::Face::AmX,
                0);
    d.addModule(QStringLiteral("root"), model::Face::BpX, QStringLiteral("b0"), model::Face::AmX,
                0);
    int count = 1, tries = 0;
    while (d.moduleCount() + 2 <= n && tries++ < 1000 * n) {
        std::uniform_int_distribution<int> parent(0, count - 1), face(0, 9), rot(0, 3);
        const int p = parent(rng);
        const model::Face pf = model::allFaces()[size_t(face(rng))];
        const int r = rot(rng);
        const QString pa = QStringLiteral("a%1").arg(p), pb = QStringLiteral("b%1").arg(p);
        const QString na = QStringLiteral("a%1").arg(count), nb = QStringLiteral("b%1").arg(count);
        if (!d.isFaceFree(pa, pf) || !d.addModule(pa, pf, na, model::Face::AmX, r).ok())
            continue;
        if (!d.addModule(pb, pf, nb, model::Face::AmX, r).ok()) {
            d.removeModule(na);
            continue;
        }
        ++count;
    }
    return d;
}

}  // namespace

int main() {
    std::printf("%-34s %6s %8s %9s %9s %8s %10s\n", "trees", "count", "modules", "mean [ms]",
                "max [ms]", "pairs", "variables");
    struct Kind {
        const char* name;
        int faces, rotations;
    };
    for (const Kind k :
         {Kind{"any face, any rotation", 10, 4}, Kind{"4 faces, rotation 0 (symmetric)", 4, 1},
          Kind{"two copies of a random branch", 0, 0}}) {
        const int trees = 20;
        double total = 0, worst = 0, pairs = 0, variables = 0, modules = 0;
        for (int s = 1; s <= trees; ++s) {
            const auto d = k.faces == 0 ? mirroredTree(50, unsigned(s))
                                        : randomTree(50, unsigned(s), k.faces, k.rotations);
            QElapsedTimer t;
            t.start();
            const auto a = symmetry::analyzeStructure(d);
            const double ms = double(t.nsecsElapsed()) / 1e6;
            total += ms;
            worst = std::max(worst, ms);
            pairs += double(a.candidates.size());
            variables += double(a.posture.variables.size());
            modules += d.moduleCount();
        }
        std::printf("%-34s %6d %8.1f %9.2f %9.2f %8.1f %10.1f\n", k.name, trees, modules / trees,
                    total / trees, worst, pairs / trees, variables / trees);
    }
    return 0;
}
