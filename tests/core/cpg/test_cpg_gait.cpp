// Gait templates: the published matrices by name, consistency of the matrices with the lags,
// the phase model locking to the template, and smooth gait switching while running.
#include "core/cpg/gait.h"

#include "core/cpg/hopf_oscillator.h"
#include "core/cpg/network.h"
#include "core/cpg/phase_oscillator.h"
#include "core/util/error.h"
#include "cpg_test_util.h"

#include <QtTest>

using namespace cpgtest;
using roombots::Error;

namespace {

NetworkSpec legsSpec(const QString& model, const QString& gait, ParamMap globals) {
    NetworkSpec spec;
    spec.model = model;
    spec.gait = gait;
    spec.globals = std::move(globals);
    for (int leg = 0; leg < 4; ++leg)
        spec.neurons.push_back(
            neuron(QStringLiteral("leg%1").arg(leg), params({{"leg", leg}, {"amplitude", 30.0}})));
    return spec;
}

// largest output change over one step, for `steps` steps
double maxStepChange(Network& net, int steps, double dt) {
    double maxChange = 0.0;
    for (int k = 0; k < steps; ++k) {
        const std::vector<double> before = net.outputs();
        net.step(dt);
        for (int i = 0; i < net.neuronCount(); ++i)
            maxChange = std::max(maxChange, std::abs(net.output(i) - before[size_t(i)]));
    }
    return maxChange;
}

}  // namespace

class TestCpgGait : public QObject {
    Q_OBJECT
private Q_SLOTS:
    // Righetti & Ijspeert 2008, leg order LF, RF, LH, RH
    void matricesAsPublished() {
        QCOMPARE(gaitNames(), (QStringList{"walk", "trot", "pace", "bound"}));
        const GaitMatrix trot = {{{0, -1, -1, 1}, {-1, 0, 1, -1}, {-1, 1, 0, -1}, {1, -1, -1, 0}}};
        const GaitMatrix pace = {{{0, -1, 1, -1}, {-1, 0, -1, 1}, {1, -1, 0, -1}, {-1, 1, -1, 0}}};
        const GaitMatrix bound = {{{0, 1, -1, -1}, {1, 0, -1, -1}, {-1, -1, 0, 1}, {-1, -1, 1, 0}}};
        const GaitMatrix walk = {{{0, -1, 1, -1}, {-1, 0, -1, 1}, {-1, 1, 0, -1}, {1, -1, -1, 0}}};
        QCOMPARE(gaitMatrix(QStringLiteral("trot")), trot);
        QCOMPARE(gaitMatrix(QStringLiteral("pace")), pace);
        QCOMPARE(gaitMatrix(QStringLiteral("bound")), bound);
        QCOMPARE(gaitMatrix(QStringLiteral("walk")), walk);
    }

    void unknownGaitRejected() {
        try {
            gaitMatrix(QStringLiteral("gallop"));
            QFAIL("no error");
        } catch (const Error& e) {
            QVERIFY(e.message().contains(QLatin1String("gallop")));
            QVERIFY(e.message().contains(QLatin1String("trot")));
        }
    }

    // symmetric matrices: +1 couples legs that are in phase, -1 legs in anti-phase
    void symmetricMatricesMatchLags() {
        for (const QString name : {"trot", "pace", "bound"}) {
            const Gait& g = gaitByName(name);
            for (int i = 0; i < 4; ++i)
                for (int j = 0; j < 4; ++j) {
                    if (i == j)
                        continue;
                    QCOMPARE(g.coupling[i][j], g.coupling[j][i]);
                    const double d = std::abs(g.lag[i] - g.lag[j]);
                    QCOMPARE(g.coupling[i][j], d == 0.0 ? 1.0 : -1.0);
                }
        }
    }

    // the phase model uses the lags as phase biases and locks to them exactly
    void phaseModelLocksToTemplate() {
        std::mt19937 rng(5);
        for (const QString& name : gaitNames()) {
            Network net(legsSpec(QStringLiteral("phase"), name,
                                 params({{"frequency", 1.0}, {"gait_coupling", 2.0}})));
            QCOMPARE(net.gait(), name);
            randomizePhases(net, rng);
            for (int k = 0; k < 4000; ++k)
                net.step(0.005);
            const Gait& g = gaitByName(name);
            for (int leg = 1; leg < 4; ++leg) {
                const double diff = net.state(0).values[PhaseOscillatorModel::kPhi] -
                                    net.state(leg).values[PhaseOscillatorModel::kPhi];
                QVERIFY2(std::abs(wrap(diff - 2 * kPi * g.lag[leg])) < 1e-3,
                         qPrintable(name + QStringLiteral(" leg %1").arg(leg)));
            }
        }
    }

    void gaitSwitchIsSmooth_data() {
        QTest::addColumn<QString>("model");
        QTest::addColumn<QString>("from");
        QTest::addColumn<QString>("to");
        QTest::addColumn<double>("transition");  // [s]
        QTest::newRow("hopf trot -> pace") << "hopf"
                                           << "trot"
                                           << "pace" << 0.0;
        QTest::newRow("hopf walk -> bound") << "hopf"
                                            << "walk"
                                            << "bound" << 0.0;
        QTest::newRow("hopf bound -> walk, 1 s") << "hopf"
                                                 << "bound"
                                                 << "walk" << 1.0;
        QTest::newRow("phase walk -> trot, 1 s") << "phase"
                                                 << "walk"
                                                 << "trot" << 1.0;
        QTest::newRow("phase trot -> bound, 1 s") << "phase"
                                                  << "trot"
                                                  << "bound" << 1.0;
    }

    // switching the matrix keeps the state: the step at the switch is an ordinary step, and
    // the network then settles into the new gait. The phase model's new biases change the
    // phase velocity at once (a slope step of up to w r / omega), hence its 1 s transition.
    void gaitSwitchIsSmooth() {
        QFETCH(QString, model);
        QFETCH(QString, from);
        QFETCH(QString, to);
        QFETCH(double, transition);
        const bool hopf = model == QLatin1String("hopf");
        const ParamMap globals = hopf
                                     ? params({{"stance_frequency", 1.0}, {"swing_frequency", 1.0}})
                                     : params({{"frequency", 1.0}, {"gait_coupling", 1.0}});
        Network net(legsSpec(model, from, globals));
        const double dt = 0.002;
        maxStepChange(net, 5000, dt);  // settle into `from`
        const double ordinary = maxStepChange(net, 1000, dt);
        const std::vector<State> before = net.states();
        net.setGait(to, transition);
        QCOMPARE(net.gait(), to);
        QCOMPARE(net.inGaitTransition(), transition > 0.0);
        QCOMPARE(net.states(), before);  // state kept
        const double atSwitch = maxStepChange(net, 1, dt);
        qInfo("%s: largest step change %.5f rad before, %.5f rad at the switch", qPrintable(model),
              ordinary, atSwitch);
        QVERIFY(atSwitch <= ordinary);
        // and right after it, no step larger than the ordinary ones either (small margin for
        // the transient)
        QVERIFY(maxStepChange(net, 100, dt) <= 1.1 * ordinary);
        // settles into the new pattern
        maxStepChange(net, 25000, dt);  // 50 s: the Hopf walk settles slowly
        QVERIFY(!net.inGaitTransition());
        const Gait& g = gaitByName(to);
        for (int leg = 1; leg < 4; ++leg) {
            const State a = net.state(0), b = net.state(leg);
            const double phase0 = hopf ? std::atan2(a.values[1], a.values[0]) : a.values[0];
            const double phase = hopf ? std::atan2(b.values[1], b.values[0]) : b.values[0];
            QVERIFY2(std::abs(wrap(phase0 - phase - 2 * kPi * g.lag[leg])) < 0.1,
                     qPrintable(to + QStringLiteral(" leg %1").arg(leg)));
        }
    }

    void gaitNeedsFourLegs() {
        NetworkSpec spec = legsSpec(QStringLiteral("hopf"), QStringLiteral("trot"), {});
        spec.neurons.pop_back();
        try {
            Network net(spec);
            QFAIL("no error");
        } catch (const Error& e) {
            QVERIFY2(e.message().contains(QLatin1String("RH")), qPrintable(e.message()));
        }
        // no gait in the spec: building works, applying one later does not
        spec.gait.clear();
        Network net(spec);
        QVERIFY_EXCEPTION_THROWN(net.setGait(QStringLiteral("trot")), Error);
    }

    void explicitLinkBetweenLegsRejected() {
        NetworkSpec spec = legsSpec(QStringLiteral("hopf"), QStringLiteral("trot"), {});
        link(spec.neurons[1], QStringLiteral("leg0"), params({{"k", 1.0}}));
        try {
            Network net(spec);
            QFAIL("no error");
        } catch (const Error& e) {
            QVERIFY2(e.message().contains(QLatin1String("leg1")), qPrintable(e.message()));
            QVERIFY2(e.message().contains(QLatin1String("leg0")), qPrintable(e.message()));
        }
    }

    // other links of leg neurons survive a gait change; links between legs are the template's
    void gaitKeepsOtherLinks() {
        NetworkSpec spec = legsSpec(QStringLiteral("hopf"), QStringLiteral("trot"), {});
        spec.neurons.push_back(neuron(QStringLiteral("hip"), {}));
        link(spec.neurons[0], QStringLiteral("hip"), params({{"k", 0.25}}));
        Network net(spec);
        net.setGait(QStringLiteral("bound"));
        const std::vector<Link>& links = net.neuron(0).links;
        QCOMPARE(int(links.size()), 4);
        int fromHip = 0;
        for (const Link& l : links) {
            if (l.from == 4) {
                ++fromHip;
                QCOMPARE(l.values[HopfOscillatorModel::kK], 0.25);
            } else {
                QCOMPARE(l.values[HopfOscillatorModel::kK], gaitMatrix("bound")[0][size_t(l.from)]);
            }
        }
        QCOMPARE(fromHip, 1);
    }
};

QTEST_GUILESS_MAIN(TestCpgGait)
#include "test_cpg_gait.moc"
