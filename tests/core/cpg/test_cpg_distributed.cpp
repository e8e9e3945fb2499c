// DistributedNetwork: the report's quadruped CPG split over its seven modules, exchanging
// serialized States over the module tree. With no delay and no loss it is the whole network
// (Coupling::StartOfStep) bit for bit; a delay shifts a link's lock by omega times the age of
// what it reads; loss is seeded, counted and survivable; bad buses are refused, and so are
// neurons too stiff for the step; a neuron that stops being a number is named, not sent.
#include "core/cpg/distributed_network.h"
#include "core/cpg/phase_oscillator.h"
#include "core/util/error.h"
#include "cpg_test_util.h"

#include <QtTest>

using namespace roombots;
using namespace roombots::cpg;
using namespace cpgtest;

namespace {

// the modules of quadrupedSpec() (each neuron's module is named after it), as a tree: the
// thorax between the two hips, two legs on each hip
const QStringList kModules = {"thorax", "hip_front", "hip_hind", "leg_lf",
                              "leg_rf", "leg_lh",    "leg_rh"};
const std::vector<std::pair<int, int>> kTree = {{0, 1}, {0, 2}, {1, 3}, {1, 4}, {2, 5}, {2, 6}};

std::vector<int> nodesOf(const NetworkSpec& spec) {
    std::vector<int> nodes;
    for (const NeuronSpec& n : spec.neurons)
        nodes.push_back(static_cast<int>(kModules.indexOf(n.module)));
    return nodes;
}

// steps the whole network and the split one side by side; every state the same to the bit
void compareWithWhole(const NetworkSpec& spec, const std::vector<std::pair<int, int>>& edges,
                      bool feedback, int steps) {
    const double dt = 0.01;
    Network whole(spec, NetworkSettings{Coupling::StartOfStep});
    DistributedNetwork split(spec, nodesOf(spec), kModules.size(), edges, dt, BusSettings{});
    for (int k = 0; k < steps; ++k) {
        if (feedback)
            for (int i = 0; i < whole.neuronCount(); ++i) {
                const double measured = 0.8 * whole.servoTarget(i);
                whole.setMeasuredServoAngle(i, measured);
                split.setMeasuredServoAngle(i, measured);
            }
        whole.step(dt);
        split.step();
        for (int i = 0; i < whole.neuronCount(); ++i)
            QVERIFY2(split.view().state(i).values == whole.state(i).values,
                     qPrintable(QStringLiteral("step %1, neuron %2").arg(k).arg(i)));
    }
    QCOMPARE(split.view().time(), whole.time());
    QCOMPARE(split.view().servoTargets(), whole.servoTargets());
    QCOMPARE(split.stats().meanLinkAge, 0.0);
}

// a two-neuron chain: parent on node 0, child `hops` nodes further down a line of nodes
NetworkSpec pair(double frequency) {
    NetworkSpec spec;
    spec.globals = params({{"frequency", frequency}});
    NeuronSpec parent = neuron(QStringLiteral("a"), params({{"amplitude", 30.0}}));
    NeuronSpec child = neuron(QStringLiteral("b"), params({{"amplitude", 30.0}}));
    link(child, QStringLiteral("a"), params({{"weight", 2.0}, {"phase_bias", 90}}));
    spec.neurons = {parent, child};
    return spec;
}

// phi_parent - phi_child - bias after `seconds`, in degrees
double lockError(DistributedNetwork& net, double seconds) {
    const int steps = static_cast<int>(std::lround(seconds / 0.01));
    for (int k = 0; k < steps; ++k)
        net.step();
    const Network& v = net.view();
    const double lag = v.state(0).values[PhaseOscillatorModel::kPhi] -
                       v.state(1).values[PhaseOscillatorModel::kPhi] - kPi / 2;
    return wrap(lag) * 180.0 / kPi;
}

}  // namespace

class TestCpgDistributed : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void zeroDelayIsTheWholeNetwork_data() {
        QTest::addColumn<bool>("hopf");
        QTest::addColumn<bool>("feedback");
        QTest::addColumn<bool>("stiffLeg");
        QTest::newRow("phase") << false << false << false;
        QTest::newRow("phase with feedback") << false << true << false;
        QTest::newRow("hopf") << true << false << false;
        QTest::newRow("hopf with feedback") << true << true << false;
        // one node needs more RK4 sub-steps than the others: all take the whole network's
        QTest::newRow("hopf, one stiff leg") << true << false << true;
    }
    void zeroDelayIsTheWholeNetwork() {
        QFETCH(bool, hopf);
        QFETCH(bool, feedback);
        QFETCH(bool, stiffLeg);
        NetworkSpec spec = quadrupedSpec(hopf);
        if (feedback)
            spec.globals[QStringLiteral("feedback_gain")].value = 5.0;
        if (stiffLeg) {
            spec.neurons[2].params[QStringLiteral("alpha")].value = 400;
            spec.neurons[2].params[QStringLiteral("beta")].value = 400;
            QVERIFY(Network(spec).substeps(0.01) > 1);
        }
        compareWithWhole(spec, kTree, feedback, 1500);
    }

    // a loop in the bus: news is passed on once, the result is the same
    void aLoopInTheBusChangesNothing() {
        std::vector<std::pair<int, int>> loop = kTree;
        loop.push_back({3, 4});
        loop.push_back({4, 6});
        loop.push_back({6, 5});
        compareWithWhole(quadrupedSpec(false), loop, false, 500);
    }

    // the child reads its parent's phase `age` old, so it locks omega * age further behind
    void delayShiftsTheLockByOmegaTimesTheAge_data() {
        QTest::addColumn<double>("delay");
        QTest::addColumn<int>("hops");
        QTest::addColumn<int>("hopSteps");
        QTest::newRow("10 ms, 1 hop") << 0.01 << 1 << 1;
        QTest::newRow("50 ms, 2 hops") << 0.05 << 2 << 5;
        QTest::newRow("15 ms (read at 20 ms), 3 hops") << 0.015 << 3 << 2;
    }
    void delayShiftsTheLockByOmegaTimesTheAge() {
        QFETCH(double, delay);
        QFETCH(int, hops);
        QFETCH(int, hopSteps);
        const NetworkSpec spec = pair(1.0);
        // a line of nodes 0 - 1 - ... - hops; the parent on the first, the child on the last
        std::vector<std::pair<int, int>> line;
        for (int n = 0; n < hops; ++n)
            line.push_back({n, n + 1});
        DistributedNetwork net(spec, {0, hops}, hops + 1, line, 0.01, BusSettings{delay, 0, 1});
        QCOMPARE(net.hopSteps(), hopSteps);
        QCOMPARE(net.hops(0, hops), hops);
        const double age = hops * hopSteps * 0.01;
        // the child lags by omega times the age more (and StartOfStep holds the parent over
        // the step: half a step more on average, as in the whole network)
        const double expected = 360.0 * 1.0 * (age + 0.01 / 2);
        const double error = lockError(net, 30);
        QVERIFY2(std::abs(error - expected) < 0.5,
                 qPrintable(QStringLiteral("locked %1 deg off its bias, expected %2")
                                .arg(error)
                                .arg(expected)));
        QVERIFY(std::abs(net.stats().meanLinkAge - age) < 0.01);
    }

    void lossIsSeededCountedAndSurvivable() {
        const NetworkSpec spec = quadrupedSpec(false);
        auto run = [&](quint32 seed) {
            DistributedNetwork net(spec, nodesOf(spec), kModules.size(), kTree, 0.01,
                                   BusSettings{0.0, 0.3, seed});
            for (int k = 0; k < 3000; ++k)
                net.step();
            return std::make_pair(net.view().states(), net.stats());
        };
        const auto [a, statsA] = run(7);
        const auto [b, statsB] = run(7);
        const auto [c, statsC] = run(8);
        QVERIFY(a == b);
        QCOMPARE(statsA.messagesLost, statsB.messagesLost);
        QVERIFY(!(a == c));
        // about 30% of the hops lost, every hop counted with its bytes
        const double share =
            static_cast<double>(statsA.messagesLost) / static_cast<double>(statsA.messagesSent);
        QVERIFY2(std::abs(share - 0.3) < 0.02, qPrintable(QString::number(share)));
        QVERIFY(statsA.bytesSent > 20 * statsA.messagesSent);
        QVERIFY(statsA.meanLinkAge > 0.0);
        // lost messages age the remote states a little: the legs still trot
        const Network whole = [&] {
            Network w(spec, NetworkSettings{Coupling::StartOfStep});
            for (int k = 0; k < 3000; ++k)
                w.step(0.01);
            return w;
        }();
        DistributedNetwork lossy(spec, nodesOf(spec), kModules.size(), kTree, 0.01,
                                 BusSettings{0.0, 0.3, 7});
        for (int k = 0; k < 3000; ++k)
            lossy.step();
        for (int leg = 1; leg < 4; ++leg) {
            const double want = wrap(whole.state(leg).values[0] - whole.state(0).values[0]);
            const double got =
                wrap(lossy.view().state(leg).values[0] - lossy.view().state(0).values[0]);
            QVERIFY2(std::abs(wrap(got - want)) < 5 * kPi / 180,
                     qPrintable(QStringLiteral("leg %1: %2 rad from the whole network's")
                                    .arg(leg)
                                    .arg(wrap(got - want))));
        }
    }

    // a node cut off by a lossless bus that loses everything keeps its initial picture
    void everythingLostLeavesTheRemoteStatesAtTheStart() {
        const NetworkSpec spec = pair(1.0);
        DistributedNetwork net(spec, {0, 1}, 2, {{0, 1}}, 0.01, BusSettings{0.0, 1.0, 1});
        const State start = net.node(1).state(0);
        for (int k = 0; k < 100; ++k)
            net.step();
        QCOMPARE(net.node(1).state(0).values, start.values);
        QVERIFY(net.view().state(0).values != start.values);
        QCOMPARE(net.stats().messagesLost, net.stats().messagesSent);
    }

    void badBusesAreRefused() {
        const NetworkSpec spec = pair(1.0);
        auto refused = [&](const std::vector<int>& nodes, int count,
                           const std::vector<std::pair<int, int>>& edges, BusSettings bus,
                           const char* expected) {
            try {
                DistributedNetwork(spec, nodes, count, edges, 0.01, bus);
            } catch (const Error& e) {
                return e.message().contains(QLatin1String(expected));
            }
            return false;
        };
        QVERIFY(refused({0, 2}, 2, {{0, 1}}, {}, "outside 0..1"));
        QVERIFY(refused({0}, 2, {{0, 1}}, {}, "1 node indices for 2 neurons"));
        QVERIFY(refused({0, 1}, 2, {{1, 1}}, {}, "no link between nodes 1 and 1"));
        QVERIFY(refused({0, 1}, 2, {{0, 5}}, {}, "no link between nodes 0 and 5"));
        QVERIFY(refused({0, 1}, 2, {{0, 1}}, {-0.1, 0, 1}, "delay must be >= 0"));
        QVERIFY(refused({0, 1}, 2, {{0, 1}}, {0, 1.5, 1}, "loss must be between 0 and 1"));
        QVERIFY(refused({0, 1}, 2, {{0, 1}}, {qQNaN(), 0, 1}, "delay"));
        // two nodes not connected: they never hear of each other
        DistributedNetwork apart(spec, {0, 1}, 2, {}, 0.01, BusSettings{});
        QCOMPARE(apart.hops(0, 1), -1);
    }

    // a neuron too stiff for the control step even in 1000 RK4 sub-steps is refused when the
    // bus is built, naming it
    void aNeuronTooStiffForTheStepIsRefusedNamingIt() {
        NetworkSpec stiff = quadrupedSpec(false);
        stiff.neurons[4].params[QStringLiteral("a_r")].value = 1e6;
        try {
            DistributedNetwork net(stiff, nodesOf(stiff), kModules.size(), kTree, 0.01,
                                   BusSettings{});
            QFAIL("built");
        } catch (const Error& e) {
            QCOMPARE(e.subject(), QStringLiteral("hip_front.j0"));
            QVERIFY2(e.message().contains(QStringLiteral("a_r 1e+06 is too stiff")),
                     qPrintable(e.message()));
        }
    }

    // a neuron whose state is no longer a number stops the step, naming it, before its state
    // goes on the bus
    void aStateThatIsNoLongerANumberIsNamedNotSent() {
        // an amplitude of 1e308 deg overflows the filter's RK4 sums at the first step (in a
        // neuron that is nobody's parent: a parent's would make its children too stiff)
        NetworkSpec runaway = quadrupedSpec(false);
        runaway.neurons[5].params[QStringLiteral("amplitude")].value = 1e308;
        DistributedNetwork net(runaway, nodesOf(runaway), kModules.size(), kTree, 0.01,
                               BusSettings{});
        try {
            net.step();
            QFAIL("stepped");
        } catch (const Error& e) {
            QCOMPARE(e.subject(), QStringLiteral("hip_hind.j0"));
            QVERIFY2(e.message().startsWith(
                         QStringLiteral("neuron 'hip_hind.j0': its state is no longer a finite")),
                     qPrintable(e.message()));
        }
        // what the others heard of it is still its (finite) start
        for (int n = 0; n < net.nodeCount(); ++n)
            for (double v : net.node(n).state(5).values)
                QVERIFY(n == kModules.indexOf(QStringLiteral("hip_hind")) || std::isfinite(v));
        for (double v : net.view().state(5).values)
            QVERIFY(std::isfinite(v));
    }
};

QTEST_GUILESS_MAIN(TestCpgDistributed)
#include "test_cpg_distributed.moc"
