// Automorphism groups with bliss, against known groups and brute-force counts.
#include "core/symmetry/automorphisms.h"
#include "symmetry_test_util.h"

#include <QtTest>

using namespace roombots;
using namespace roombots::symmetry;
using model::Face;
using symtest::chain;
using symtest::star;

namespace {

double factorial(int k) {
    double f = 1;
    for (int i = 2; i <= k; ++i)
        f *= i;
    return f;
}

// applies a permutation to an edge list: the image must be the same tree
bool preservesTree(const StructuralGraph& g, const ModulePermutation& p) {
    for (const auto& e : g.edges) {
        const auto& nb = g.neighbours[size_t(p[size_t(e.a)])];
        if (!std::binary_search(nb.begin(), nb.end(), p[size_t(e.b)]))
            return false;
    }
    return true;
}

}  // namespace

class TestAutomorphisms : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void chainHasOrderTwo() {
        for (int n : {2, 3, 5, 8}) {
            const auto g = structuralGraph(chain(n));
            const auto l = labelledAutomorphisms(g);
            QCOMPARE(l.size, 2.0);
            QCOMPARE(plainAutomorphisms(g).size, 2.0);
            // the generator reverses the chain
            QCOMPARE(int(l.generators.size()), 1);
            for (int i = 0; i < n; ++i)
                QCOMPARE(l.generators[0][size_t(i)], n - 1 - i);
        }
    }

    void starOfIdenticalLegs() {
        // k identical legs: the plain group permutes them freely (k!)
        const std::vector<Face> faces{Face::AmX, Face::BpX, Face::AmY, Face::BpY, Face::AmZ,
                                      Face::BmZ, Face::ApY, Face::BmY, Face::ApZ, Face::BpZ};
        for (int k = 2; k <= 10; ++k) {
            const auto d = star(std::vector<Face>(faces.begin(), faces.begin() + k));
            QCOMPARE(d.moduleCount(), k + 1);
            const auto g = structuralGraph(d);
            const auto p = plainAutomorphisms(g);
            QCOMPARE(p.size, factorial(k));
            for (const auto& gen : p.generators)
                QVERIFY(preservesTree(g, gen));
            // labelled: two legs of one face class (A/B pair) can only be exchanged by the
            // centre's turn, which needs every class pair complete: the faces are listed by
            // pairs, so order 2 for even k, 1 for odd k
            QCOMPARE(labelledAutomorphisms(g).size, k % 2 == 0 ? 2.0 : 1.0);
        }
    }

    void quadruped() {
        const auto g = structuralGraph(symtest::config("quadruped").design);
        const auto l = labelledAutomorphisms(g);
        QCOMPARE(l.size, 2.0);
        QCOMPARE(plainAutomorphisms(g).size, 24.0);
        // the body's turn: leg_a <-> leg_d (A-x, B+x), leg_b <-> leg_c (A+y, B-y)
        QCOMPARE(int(l.generators.size()), 1);
        QCOMPARE(cycles(l.generators[0]), (std::vector<std::vector<int>>{{1, 4}, {2, 3}}));
        QCOMPARE(l.turnedInPlace, (std::vector<int>{0}));
        QCOMPARE(orbitPairs(l), (std::vector<std::pair<int, int>>{{0, 0}, {1, 4}, {2, 3}}));
    }

    void asymmetricTree() {
        // a centre with branches of 1, 2 and 3 modules: the smallest asymmetric tree
        model::RobotDesign d(QStringLiteral("c"));
        const std::vector<Face> faces{Face::AmX, Face::AmY, Face::AmZ};
        for (int b = 0; b < 3; ++b) {
            QString prev = QStringLiteral("c");
            for (int i = 0; i <= b; ++i) {
                const QString id = QStringLiteral("b%1_%2").arg(b).arg(i);
                QVERIFY(d.addModule(prev, i == 0 ? faces[size_t(b)] : Face::BpX, id, Face::AmX, 0)
                            .ok());
                prev = id;
            }
        }
        const auto g = structuralGraph(d);
        QCOMPARE(plainAutomorphisms(g).size, 1.0);
        QCOMPARE(labelledAutomorphisms(g).size, 1.0);
        QVERIFY(labelledAutomorphisms(g).generators.empty());
        QVERIFY(orbitPairs(labelledAutomorphisms(g)).empty());
    }

    void singleModule() {
        const auto g = structuralGraph(chain(1));
        QCOMPARE(labelledAutomorphisms(g).size, 1.0);
        QCOMPARE(plainAutomorphisms(g).size, 1.0);
        QVERIFY(orbitPairs(labelledAutomorphisms(g)).empty());
    }

    void randomTreesAgainstBruteForce() {
        // small random trees: bliss group orders equal exhaustive counts, both graphs
        for (unsigned seed = 1; seed <= 40; ++seed) {
            const int n = 2 + int(seed % 5);  // 2..6 modules
            // few face kinds and rotations, so that symmetric trees are common
            const auto d = symtest::randomTree(n, seed, 4, seed % 2 ? 1 : 2);
            const auto g = structuralGraph(d);
            QCOMPARE(plainAutomorphisms(g).size, double(symtest::bruteForcePlainGroup(g)));
            QCOMPARE(labelledAutomorphisms(g).size, double(symtest::bruteForceLabelledGroup(g)));
        }
    }

    void orbitsCoverGeneratorsMovingManyModules() {
        // a star of 3 legs: generators move 2 legs each; the orbit has all 3 pairs
        const auto g = structuralGraph(star({Face::AmX, Face::AmY, Face::AmZ}));
        const auto p = plainAutomorphisms(g);
        QCOMPARE(int(p.orbits.size()), 2);
        QCOMPARE(orbitPairs(p), (std::vector<std::pair<int, int>>{{1, 2}, {1, 3}, {2, 3}}));
        QCOMPARE(cycles({1, 2, 0, 3}), (std::vector<std::vector<int>>{{0, 1, 2}}));
    }
};

QTEST_APPLESS_MAIN(TestAutomorphisms)
#include "test_automorphisms.moc"
