// The structural graph, root election and the body/effector classification (report 4.2.1).
#include "core/symmetry/structural_graph.h"
#include "symmetry_test_util.h"

#include <QtTest>
#include <algorithm>
#include <numeric>
#include <random>

using namespace roombots;
using namespace roombots::symmetry;
using model::Face;
using symtest::chain;
using symtest::star;

namespace {

// the height of the tree hanging from every possible root, by brute force
std::vector<int> heights(const StructuralGraph& g) {
    std::vector<int> h;
    for (int r = 0; r < g.moduleCount; ++r)
        h.push_back(rootTree(g, r).height());
    return h;
}

int roleIndex(const RootedTree& t, const StructuralGraph& g, const char* id) {
    const auto it = std::find(g.ids.begin(), g.ids.end(), QString::fromLatin1(id));
    return it == g.ids.end() ? -1 : int(t.role[size_t(it - g.ids.begin())]);
}

}  // namespace

class TestStructuralGraph : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void turnIsAnInvolutionBetweenHalves() {
        // S maps every face to a face of the other half with the same class, twice: back
        for (Face f : model::allFaces()) {
            QCOMPARE(turnedFace(turnedFace(f)), f);
            QVERIFY(model::halfOfFace(turnedFace(f)) != model::halfOfFace(f));
            QCOMPARE(faceClass(turnedFace(f)), faceClass(f));
            // the turn maps face frames onto face frames (README): the normals agree
            const Eigen::Matrix3d s =
                Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
            const Eigen::Isometry3d a = model::faceFrame(f), b = model::faceFrame(turnedFace(f));
            QVERIFY((s * a.translation() - b.translation()).norm() < 1e-12);
            QVERIFY((s * a.linear() - b.linear()).norm() < 1e-12);
        }
    }

    void graphOfTheQuadruped() {
        const auto g = structuralGraph(symtest::config("quadruped").design);
        QCOMPARE(g.moduleCount, 5);
        QCOMPARE(int(g.edges.size()), 4);
        QCOMPARE(g.neighbours[0], (std::vector<int>{1, 2, 3, 4}));
        QVERIFY(!g.isPath());
        QCOMPARE(g.edges[0].faceA, Face::AmX);
        QCOMPARE(g.edges[0].faceB, Face::AmY);
        QCOMPARE(g.edges[0].rotation, 3);
    }

    void rootMinimizesTheHeight() {
        // chains, stars, random trees: the elected root has the smallest height of all roots
        std::vector<model::RobotDesign> designs{chain(1), chain(2), chain(5), chain(6),
                                                star({Face::AmX, Face::BpX, Face::AmY})};
        for (unsigned seed = 1; seed <= 20; ++seed)
            designs.push_back(symtest::randomTree(12, seed));
        for (const auto& d : designs) {
            const auto g = structuralGraph(d);
            const auto h = heights(g);
            const int root = electRoot(g);
            QCOMPARE(h[size_t(root)], *std::min_element(h.begin(), h.end()));
        }
    }

    // two centres: the larger side, then more connections, then the smaller id; never the
    // order of the modules in the file
    void rootTiesFollowTheRuleNotTheFileOrder() {
        // a graph by hand: ids and undirected edges
        auto graph = [](const std::vector<QString>& ids,
                        const std::vector<std::pair<int, int>>& edges) {
            StructuralGraph g;
            g.moduleCount = int(ids.size());
            g.ids = ids;
            g.neighbours.assign(ids.size(), {});
            for (const auto& [a, b] : edges) {
                g.neighbours[size_t(a)].push_back(b);
                g.neighbours[size_t(b)].push_back(a);
            }
            for (auto& n : g.neighbours)
                std::sort(n.begin(), n.end());
            return g;
        };
        // the same graph with its modules listed in another order
        auto permuted = [&graph](const StructuralGraph& g, const std::vector<int>& order) {
            std::vector<int> where(order.size());
            for (size_t i = 0; i < order.size(); ++i)
                where[size_t(order[i])] = int(i);
            std::vector<QString> ids;
            for (int old : order)
                ids.push_back(g.ids[size_t(old)]);
            std::vector<std::pair<int, int>> edges;
            for (int v = 0; v < g.moduleCount; ++v)
                for (int w : g.neighbours[size_t(v)])
                    if (v < w)
                        edges.push_back({where[size_t(v)], where[size_t(w)]});
            return graph(ids, edges);
        };
        // a-b-c-d with e on b: centres b and c, b's side {a, b, e} is larger
        const StructuralGraph sides =
            graph({"a", "b", "c", "d", "e"}, {{0, 1}, {1, 2}, {2, 3}, {1, 4}});
        // z-y: equal sides and connections, the smaller id
        const StructuralGraph ids = graph({"z", "y"}, {{0, 1}});
        QCOMPARE(sides.ids[size_t(electRoot(sides))], QStringLiteral("b"));
        QCOMPARE(ids.ids[size_t(electRoot(ids))], QStringLiteral("y"));
        QCOMPARE(electRoot(permuted(ids, {1, 0})), 0);
        // every order of the modules of these and of random trees elects the same module
        std::mt19937 rng(5);
        std::vector<StructuralGraph> graphs{sides, ids};
        for (unsigned seed = 1; seed <= 20; ++seed)
            graphs.push_back(structuralGraph(symtest::randomTree(12, seed)));
        int ties = 0;
        for (const StructuralGraph& g : graphs) {
            const QString elected = g.ids[size_t(electRoot(g))];
            const auto h = heights(g);
            ties += std::count(h.begin(), h.end(), *std::min_element(h.begin(), h.end())) == 2;
            std::vector<int> order(size_t(g.moduleCount));
            std::iota(order.begin(), order.end(), 0);
            for (int k = 0; k < 10; ++k) {
                std::shuffle(order.begin(), order.end(), rng);
                const StructuralGraph p = permuted(g, order);
                QCOMPARE(p.ids[size_t(electRoot(p))], elected);
            }
        }
        // (the loop met real ties, not only single centres)
        QVERIFY2(ties >= 3, qPrintable(QString::number(ties)));
    }

    void singleModule() {
        const auto g = structuralGraph(chain(1));
        const auto t = rootTree(g, electRoot(g));
        QCOMPARE(t.root, 0);
        QCOMPARE(t.height(), 0);
        QCOMPARE(t.role[0], Role::Effector);  // no children: an effector (Algorithm 1)
        QVERIFY(g.isPath());
    }

    void chainRoles() {
        // a chain of 5 hangs from its middle: two legs of two effectors around one body module
        const auto g = structuralGraph(chain(5));
        const auto t = rootTree(g, electRoot(g));
        QCOMPARE(t.root, 2);
        QCOMPARE(t.height(), 2);
        QCOMPARE(t.role, (std::vector<Role>{Role::Effector, Role::Effector, Role::Body,
                                            Role::Effector, Role::Effector}));
        QCOMPARE(treePath(t, 0, 4), (std::vector<int>{0, 1, 2, 3, 4}));
        QCOMPARE(treePath(t, 4, 3), (std::vector<int>{4, 3}));
    }

    void rootThatIsAnEffector() {
        // a chain of two: the root has one child, an effector, so it is an effector too
        const auto g2 = structuralGraph(chain(2));
        const auto t2 = rootTree(g2, electRoot(g2));
        QCOMPARE(t2.role, (std::vector<Role>{Role::Effector, Role::Effector}));
        // a design rooted at a leg tip: the elected root is the body, the tip an effector
        model::RobotDesign d(QStringLiteral("tip"));
        QVERIFY(d.addModule(QStringLiteral("tip"), Face::AmX, QStringLiteral("body"), Face::AmY, 0)
                    .ok());
        QVERIFY(d.addModule(QStringLiteral("body"), Face::BpX, QStringLiteral("l2"), Face::AmX, 0)
                    .ok());
        QVERIFY(d.addModule(QStringLiteral("body"), Face::BpY, QStringLiteral("l3"), Face::AmX, 0)
                    .ok());
        const auto g = structuralGraph(d);
        const auto t = rootTree(g, electRoot(g));
        QCOMPARE(g.ids[size_t(t.root)], QStringLiteral("body"));
        QCOMPARE(roleIndex(t, g, "tip"), int(Role::Effector));
        QCOMPARE(roleIndex(t, g, "body"), int(Role::Body));
        // rooted at the tip instead, Algorithm 1 would call the whole robot a body chain
        const auto bad = rootTree(g, 0);
        QCOMPARE(bad.role[0], Role::Body);
    }

    void longTail() {
        // three legs on a centre plus a tail of 6 modules: the root moves into the tail
        model::RobotDesign d = star({Face::AmX, Face::AmY, Face::BpY});
        QString prev = QStringLiteral("m0");
        for (int i = 0; i < 6; ++i) {
            const QString id = QStringLiteral("t%1").arg(i);
            QVERIFY(d.addModule(prev, i == 0 ? Face::BpX : Face::BpX, id, Face::AmX, 0).ok());
            prev = id;
        }
        const auto g = structuralGraph(d);
        const auto t = rootTree(g, electRoot(g));
        const auto h = heights(g);
        QCOMPARE(t.height(), *std::min_element(h.begin(), h.end()));
        QCOMPARE(t.height(), 4);  // the longest path leg-m0-t0..t5 has 8 modules
        // the tail's far end is an effector chain, m0 with its three legs is body
        QCOMPARE(roleIndex(t, g, "t5"), int(Role::Effector));
        QCOMPARE(roleIndex(t, g, "m0"), int(Role::Body));
        QCOMPARE(roleIndex(t, g, "m1"), int(Role::Effector));
    }

    void hexapodRoles() {
        const auto g = structuralGraph(symtest::config("hexapod").design);
        const auto t = rootTree(g, electRoot(g));
        QCOMPARE(g.ids[size_t(t.root)], QStringLiteral("b1"));
        for (const char* id : {"b0", "b1", "b2"})
            QCOMPARE(roleIndex(t, g, id), int(Role::Body));
        for (const char* id : {"l1", "l2", "l3", "r1", "r2", "r3"})
            QCOMPARE(roleIndex(t, g, id), int(Role::Effector));
    }
};

QTEST_APPLESS_MAIN(TestStructuralGraph)
#include "test_structural_graph.moc"
