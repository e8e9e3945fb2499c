// Heuristic CPG design (report section 4.2.3): driven joints, legs, gait phases, sharing.
#include "core/cpg/gait.h"
#include "core/cpg/network.h"
#include "core/model/config_xml.h"
#include "core/model/cpg_edit.h"
#include "core/model/parameters.h"
#include "core/symmetry/cpg_design.h"
#include "core/util/error.h"
#include "symmetry_test_util.h"

#include <QtTest>
#include <set>

using namespace roombots;
using namespace roombots::symmetry;
using model::Face;

namespace {

std::set<std::pair<QString, int>> neuronJoints(const cpg::NetworkSpec& n) {
    std::set<std::pair<QString, int>> s;
    for (const auto& ns : n.neurons)
        s.insert({ns.module, ns.joint});
    return s;
}

// the phase of a neuron from its output after the network has locked: the time of the last
// upward zero crossing of output - offset, as a fraction of the period
std::vector<double> lockedPhases(const cpg::NetworkSpec& spec, const std::vector<QString>& ids,
                                 double frequency) {
    cpg::Network net(spec);
    const double dt = 0.002;
    std::vector<double> last(ids.size(), -1), prev(ids.size(), 0);
    for (int k = 0; k < int(30.0 / dt); ++k) {
        net.step(dt);
        for (size_t i = 0; i < ids.size(); ++i) {
            const double v =
                net.output(ids[i]) -
                net.paramValue(net.neuronIndex(ids[i]), QStringLiteral("offset")) * M_PI / 180;
            if (k > 0 && prev[i] < 0 && v >= 0)
                last[i] = net.time();
            prev[i] = v;
        }
    }
    std::vector<double> phase;
    for (double t : last)
        phase.push_back(std::fmod(t * frequency, 1.0));
    return phase;
}

// circular difference of two phases in periods, in [0, 0.5]
double phaseGap(double a, double b) {
    const double d = std::fmod(std::abs(a - b), 1.0);
    return std::min(d, 1 - d);
}

}  // namespace

class TestCpgDesign : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void quadrupedNeuronsAreTheSeeds() {
        // the rules of Fig. 4.3 pick exactly the joints of the hand-made CPG (report Fig. 3.2):
        // hips and thorax of the body, J0 of each leg (attached by its P0 face A-y)
        const auto config = symtest::config("quadruped");
        const auto d = designCpg(config.design);
        QCOMPARE(neuronJoints(d.design.network()), neuronJoints(config.design.network()));
        QCOMPARE(int(d.legs.size()), 4);
        QCOMPARE(d.gait, QStringLiteral("trot"));
        QVERIFY(d.openParameterCount <= 10);
        QCOMPARE(d.openParameterCount, int(model::openParameters(d.design).size()));
        // body offsets fixed at the symmetric posture
        for (const auto& n : d.design.network().neurons)
            if (n.module == QLatin1String("body")) {
                QCOMPARE(n.servoOffset, config.design.modules()[0].joints[size_t(n.joint)]);
                QVERIFY(!n.params.at(QStringLiteral("offset")).open);
            }
    }

    void symmetricLegsShare() {
        // the four legs are equivalent in the plain module graph (order 24) and have the same
        // shape: one group, as the report's hand design shares them; 6 open parameters
        const auto d = designCpg(symtest::config("quadruped").design);
        QCOMPARE(int(d.legGroups.size()), 1);
        QCOMPARE(int(d.legGroups.front().size()), 4);
        std::set<QString> amplitude, offset;
        for (const auto& n : d.design.network().neurons)
            if (n.module.startsWith(QLatin1String("leg"))) {
                amplitude.insert(n.params.at(QStringLiteral("amplitude")).share);
                offset.insert(n.params.at(QStringLiteral("offset")).share);
            }
        QCOMPARE(int(amplitude.size()), 1);
        QCOMPARE(int(offset.size()), 1);
        QVERIFY(d.openParameterCount <= 6);
        QCOMPARE(d.openParameterCount, 6);
        // the same driven joints as the hand design: the body's three, J0 of each leg
        const model::RobotConfig hand = symtest::config("quadruped");
        std::set<std::pair<QString, int>> generated, byHand;
        for (const auto& n : d.design.network().neurons)
            generated.insert({n.module, n.joint});
        for (const auto& n : hand.design.network().neurons)
            byHand.insert({n.module, n.joint});
        QVERIFY(generated == byHand);
    }

    void trotLocksDiagonalsInPhase() {
        // run the generated network alone: in a trot, legs whose positions are diagonal
        // (their midpoint nearest the centre of the four) move together, the others opposite
        const auto d = designCpg(symtest::config("quadruped").design);
        const auto poses = model::forwardKinematics(d.design);
        std::vector<QString> masters;
        std::vector<Eigen::Vector3d> pos;
        for (const auto& leg : d.legs) {
            masters.push_back(d.analysis.graph.ids[size_t(leg[0])] + QStringLiteral(".j0"));
            const auto c = model::cubeCentres(poses[size_t(leg[0])]);
            pos.push_back((c[0] + c[1]) / 2);
        }
        const Eigen::Vector3d centre = (pos[0] + pos[1] + pos[2] + pos[3]) / 4;
        const auto phase = lockedPhases(d.design.network(), masters, 0.5);
        for (int i = 0; i < 4; ++i)
            for (int j = i + 1; j < 4; ++j) {
                double nearest = 1e9;
                int partner = -1;
                for (int k = 0; k < 4; ++k)
                    if (k != i &&
                        ((pos[size_t(i)] + pos[size_t(k)]) / 2 - centre).norm() < nearest) {
                        nearest = ((pos[size_t(i)] + pos[size_t(k)]) / 2 - centre).norm();
                        partner = k;
                    }
                const double gap = phaseGap(phase[size_t(i)], phase[size_t(j)]);
                QVERIFY2(std::abs(gap - (j == partner ? 0.0 : 0.5)) < 0.02,
                         qPrintable(QStringLiteral("legs %1 %2 gap %3").arg(i).arg(j).arg(gap)));
            }
    }

    // the four masters carry their gait-template place (leg 0..3 = LF, RF, LH, RH: front to
    // hind, left first), so a template applies to the generated CPG, and the shipped
    // quadruped's leg neurons carry the same places
    void quadrupedMastersCarryTheirLegForTemplates() {
        const auto config = symtest::config("quadruped");
        const auto d = designCpg(config.design);
        std::map<QString, int> legOf;
        for (const auto& n : d.design.network().neurons) {
            const auto it = n.params.find(QStringLiteral("leg"));
            if (it != n.params.end()) {
                QVERIFY(!it->second.open);
                legOf[n.id] = int(it->second.value);
            }
        }
        QCOMPARE(int(legOf.size()), 4);
        std::set<int> places;
        for (const auto& [id, leg] : legOf)
            places.insert(leg);
        QCOMPARE(places, (std::set<int>{0, 1, 2, 3}));
        // LF and RH (0, 3), RF and LH (1, 2) are diagonals: of the legs paired with each, their
        // midpoint is nearest the centre of the four
        const auto poses = model::forwardKinematics(d.design);
        std::map<int, Eigen::Vector3d> at;
        for (const auto& [id, leg] : legOf) {
            const auto c = model::cubeCentres(
                poses[size_t(d.design.indexOf(id.section(QLatin1Char('.'), 0, 0)))]);
            at[leg] = (c[0] + c[1]) / 2;
        }
        const Eigen::Vector3d centre = (at[0] + at[1] + at[2] + at[3]) / 4;
        const auto diagonal = [&](int i) {
            int best = -1;
            for (int k = 0; k < 4; ++k)
                if (k != i && (best < 0 || ((at[i] + at[k]) / 2 - centre).norm() <
                                               ((at[i] + at[best]) / 2 - centre).norm()))
                    best = k;
            return best;
        };
        QCOMPARE(diagonal(0), 3);
        QCOMPARE(diagonal(1), 2);
        // every template applies to it
        for (const QString& g : cpg::gaitNames()) {
            model::RobotDesign templated = d.design;
            const auto r = model::setCpgGait(templated, g);
            QVERIFY2(r.ok(), qPrintable(g + QStringLiteral(": ") + r.reason()));
            cpg::Network built(templated.network());
            QVERIFY(!built.links().empty());
        }
        // the shipped quadruped: the same places on its leg neurons, and the templates apply
        for (const auto& n : config.design.network().neurons)
            if (legOf.count(n.id))
                QCOMPARE(int(n.params.at(QStringLiteral("leg")).value), legOf[n.id]);
        model::RobotDesign shipped = config.design;
        QVERIFY(model::setCpgGait(shipped, QStringLiteral("trot")).ok());
    }

    void gaitsNeedTheirLegs() {
        const auto hexapod = symtest::config("hexapod").design;
        for (const char* g : {"walk", "trot", "pace", "bound"}) {
            CpgDesignSettings s;
            s.gait = QString::fromLatin1(g);
            QVERIFY_EXCEPTION_THROWN(designCpg(hexapod, s), roombots::Error);
            QCOMPARE(designCpg(symtest::config("quadruped").design, s).gait, s.gait);
        }
        CpgDesignSettings tripod;
        tripod.gait = QStringLiteral("tripod");
        QCOMPARE(designCpg(hexapod, tripod).gait, QStringLiteral("tripod"));
        CpgDesignSettings unknown;
        unknown.gait = QStringLiteral("gallop");
        QVERIFY_EXCEPTION_THROWN(designCpg(hexapod, unknown), roombots::Error);
    }

    void tripodAlternates() {
        // hexapod: six legs, the tripods {l1, r2, l3} and {r1, l2, r3} half a period apart
        const auto d = designCpg(symtest::config("hexapod").design);
        QCOMPARE(d.gait, QStringLiteral("tripod"));
        QCOMPARE(int(d.legs.size()), 6);
        const std::vector<QString> ids{QStringLiteral("l1.j0"), QStringLiteral("r2.j0"),
                                       QStringLiteral("l3.j0"), QStringLiteral("r1.j0"),
                                       QStringLiteral("l2.j0"), QStringLiteral("r3.j0")};
        const auto phase = lockedPhases(d.design.network(), ids, 0.5);
        for (int i = 0; i < 6; ++i)
            for (int j = i + 1; j < 6; ++j) {
                const double want = (i < 3) == (j < 3) ? 0.0 : 0.5;
                QVERIFY(std::abs(phaseGap(phase[size_t(i)], phase[size_t(j)]) - want) < 0.02);
            }
        QVERIFY(d.openParameterCount <= 12);
    }

    void snakeIsOneWave() {
        // a chain: one travelling wave over the joints of Fig. 4.3 (3 per inner module,
        // the outer joint at each end), amplitude, frequency and wave phase shared
        const auto d = designCpg(symtest::config("snake").design);
        QVERIFY(d.chain);
        QCOMPARE(int(d.design.network().neurons.size()), 3 * 3 + 2);
        QCOMPARE(d.openParameterCount, 4);
        // consecutive neurons linked in a chain
        const auto& n = d.design.network().neurons;
        for (size_t k = 1; k < n.size(); ++k) {
            QCOMPARE(int(n[k].links.size()), 1);
            QCOMPARE(n[k].links[0].from, n[k - 1].id);
        }
    }

    void drivenJointRules() {
        // a leaf attached by a P1 or P2 face has no extremal part connected: no neuron
        model::RobotDesign d(QStringLiteral("c"));
        QVERIFY(
            d.addModule(QStringLiteral("c"), Face::AmX, QStringLiteral("p0"), Face::AmY, 0).ok());
        QVERIFY(
            d.addModule(QStringLiteral("c"), Face::BpX, QStringLiteral("p3"), Face::BpY, 0).ok());
        QVERIFY(
            d.addModule(QStringLiteral("c"), Face::ApZ, QStringLiteral("p1"), Face::ApZ, 0).ok());
        const auto g = structuralGraph(d);
        const auto t = rootTree(g, electRoot(g));
        QCOMPARE(drivenJoints(g, t, 1), (std::vector<int>{0}));
        QCOMPARE(drivenJoints(g, t, 2), (std::vector<int>{2}));
        QCOMPARE(drivenJoints(g, t, 3), (std::vector<int>{}));
        // the centre: connections on P0 (A-x), P1 (A+z), P3 (B+x): every joint is flanked
        QCOMPARE(drivenJoints(g, t, 0), (std::vector<int>{0, 1, 2}));
        // a lone module drives all three
        const auto g1 = structuralGraph(symtest::chain(1));
        QCOMPARE(drivenJoints(g1, rootTree(g1, 0), 0), (std::vector<int>{0, 1, 2}));
    }

    void writtenConfigReadsBack() {
        for (const char* name : {"quadruped", "snake", "hexapod", "car", "single"}) {
            const auto c = withDesignedCpg(symtest::config(name));
            const auto r = model::parseConfig(model::writeConfig(c), QStringLiteral("x.xml"));
            QVERIFY2(r.config, qPrintable(r.errorText()));
            const auto& a = r.config->design.network().neurons;
            const auto& b = c.design.network().neurons;
            QCOMPARE(a.size(), b.size());
            for (size_t i = 0; i < a.size(); ++i) {
                QCOMPARE(a[i].id, b[i].id);
                QCOMPARE(a[i].params, b[i].params);
                QCOMPARE(a[i].links, b[i].links);
                QCOMPARE(a[i].servoOffset, b[i].servoOffset);
                QCOMPARE(a[i].sign, b[i].sign);
            }
            QCOMPARE(r.config->design.network().globals, c.design.network().globals);
            QVERIFY(c.design.check().ok());
            cpg::Network net(c.design.network());  // builds without error
            QVERIFY(net.neuronCount() > 0);
        }
    }

    // what symmetry cannot tie is reduced until at most 10 parameters are open (the report's
    // runs), on random robots of 5 to 11 modules; without the limit many open more
    void atMostTenOpenParametersForAnyRobot() {
        int unreduced = 0, beyondTen = 0, reduced = 0, robots = 0;
        for (unsigned seed = 1; seed <= 40; ++seed) {
            const model::RobotDesign d = symtest::randomTree(5 + static_cast<int>(seed % 7), seed);
            CpgDesignSettings unlimited;
            unlimited.maxOpenParameters = 0;
            CpgDesign full;
            try {
                full = designCpg(d, unlimited);
            } catch (const Error&) {
                continue;  // (no joint qualifies: nothing to reduce)
            }
            ++robots;
            unreduced = std::max(unreduced, full.openParameterCount);
            QCOMPARE(full.reduction, 0);
            const CpgDesign limited = designCpg(d);
            QVERIFY2(
                limited.openParameterCount <= 10 && limited.openParameterCount >= 1,
                qPrintable(
                    QStringLiteral("seed %1: %2 open").arg(seed).arg(limited.openParameterCount)));
            QVERIFY(limited.design.check().ok());
            // the same neurons, only fewer of their parameters open
            QCOMPARE(neuronJoints(limited.design.network()), neuronJoints(full.design.network()));
            if (full.openParameterCount > 10) {
                ++beyondTen;
                QVERIFY(limited.reduction > 0);
                ++reduced;
            } else {
                QCOMPARE(limited.reduction, 0);
                QCOMPARE(limited.openParameterCount, full.openParameterCount);
            }
            // the tightest limit goes through every step
            CpgDesignSettings three;
            three.maxOpenParameters = 3;
            const CpgDesign smallest = designCpg(d, three);
            QVERIFY(smallest.openParameterCount <= 4);
        }
        QVERIFY(robots >= 30);
        QVERIFY2(beyondTen >= 5, qPrintable(QString::number(beyondTen)));
        QVERIFY(unreduced > 10);
        QCOMPARE(reduced, beyondTen);
        // the report's robots keep their sharing by symmetry alone
        for (const char* name : {"quadruped", "hexapod", "snake"}) {
            CpgDesign design;
            withDesignedCpg(symtest::config(name), {}, &design);
            QCOMPARE(design.reduction, 0);
        }
    }

    // designing again replaces the note on the CPG it replaces; the file's own text stays
    void theDescriptionSaysItOnce() {
        model::RobotConfig c = symtest::config("hexapod");
        c.description = QStringLiteral("Six legs.");
        const model::RobotConfig once = withDesignedCpg(c);
        QVERIFY(once.description.startsWith(QStringLiteral("Generated CPG")));
        QVERIFY(once.description.endsWith(QStringLiteral(". Six legs.")));
        CpgDesignSettings few;
        few.maxOpenParameters = 3;  // (a note with its reductions in parentheses)
        const model::RobotConfig twice = withDesignedCpg(withDesignedCpg(once, few));
        QCOMPARE(twice.description, once.description);
        QCOMPARE(twice.description.count(QStringLiteral("Generated CPG")), 1);
    }

    void deterministic() {
        const auto c = symtest::config("hexapod");
        QCOMPARE(model::writeConfig(withDesignedCpg(c)), model::writeConfig(withDesignedCpg(c)));
    }
};

QTEST_APPLESS_MAIN(TestCpgDesign)
#include "test_cpg_design.moc"
