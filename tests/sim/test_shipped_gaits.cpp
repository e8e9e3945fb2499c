// Every shipped gait keeps the phase relations its CPG declares, in simulation: after a whole
// run, each link of the phase model whose parent oscillates (eq. 1.1 weighs a link by its
// parent's amplitude) holds phi_parent - phi_child at its phase bias. The quadruped's legs
// trot whatever the amplitudes: legs a and c together, b and d half a period later, also with
// the hips still.
#include "core/cpg/network.h"
#include "core/cpg/phase_locking.h"
#include "core/cpg/phase_oscillator.h"
#include "core/model/config_xml.h"
#include "sim/simulation.h"
#include "tests/support/support.h"

#include <QtTest>
#include <algorithm>
#include <cmath>

using namespace roombots;
using Phase = cpg::PhaseOscillatorModel;

namespace {

double wrapDegrees(double radians) {
    double d = std::fmod(radians * 180.0 / cpg::kPi + 180.0, 360.0);
    if (d < 0)
        d += 360.0;
    return d - 180.0;
}

// every effective link's error [deg] after a whole run of config (weak couplings, such as a
// thorax of 1 deg amplitude driving a hip, take tens of seconds to lock): (child, parent,
// error)
struct LinkError {
    QString child, parent;
    double degrees = 0;
};

std::vector<LinkError> linkErrors(const model::RobotConfig& config) {
    sim::Simulation sim(config);
    const int steps = static_cast<int>(std::lround(config.simulation.duration / sim.controlStep()));
    for (int k = 0; k < steps && !sim.instability(); ++k)
        sim.step();
    std::vector<LinkError> out;
    const cpg::Network& net = sim.network();
    for (const cpg::LinkPhaseError& e : cpg::linkPhaseErrors(net))
        out.push_back(
            {net.neuron(e.child).id, net.neuron(e.parent).id, e.radians * 180 / cpg::kPi});
    return out;
}

}  // namespace

class TestShippedGaits : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void declaredPhasesHold_data() {
        QTest::addColumn<QString>("name");
        for (const QString& name : testing::exampleNames())
            QTest::newRow(qPrintable(name)) << name;
    }
    void declaredPhasesHold() {
        QFETCH(QString, name);
        const model::RobotConfig config = testing::loadExample(name);
        if (config.design.network().model != QLatin1String("phase"))
            QSKIP("not a phase-oscillator CPG");
        int links = 0;
        for (const LinkError& e : linkErrors(config)) {
            QVERIFY2(std::abs(e.degrees) < 10.0,
                     qPrintable(QStringLiteral("%1 <- %2: %3 deg off its phase bias")
                                    .arg(e.child, e.parent)
                                    .arg(e.degrees, 0, 'f', 1)));
            ++links;
        }
        if (config.design.network().neurons.size() > 1)
            QVERIFY(links > 0);
    }

    // the report's quadruped with its hips still (hip amplitude 0, what the optimizer found in
    // the first experiment): the legs still trot
    void theQuadrupedTrotsWithItsHipsStill() {
        model::RobotConfig config = testing::loadExample(QStringLiteral("quadruped"));
        cpg::NetworkSpec network = config.design.network();
        for (cpg::NeuronSpec& n : network.neurons)
            if (n.id.startsWith(QLatin1String("hip")))
                n.params[QStringLiteral("amplitude")].value = 0;
        QVERIFY(config.design.setNetwork(network).ok());
        sim::Simulation sim(config);
        for (int k = 0; k < 3000; ++k)
            sim.step();
        const cpg::Network& net = sim.network();
        auto phase = [&net](const char* id) {
            return net.state(net.indexOf(QString::fromLatin1(id))).values[Phase::kPhi];
        };
        QVERIFY(std::abs(wrapDegrees(phase("leg_a.j0") - phase("leg_c.j0"))) < 5);
        QVERIFY(std::abs(wrapDegrees(phase("leg_b.j0") - phase("leg_d.j0"))) < 5);
        QVERIFY(std::abs(std::abs(wrapDegrees(phase("leg_a.j0") - phase("leg_b.j0"))) - 180) < 5);
    }
};

QTEST_GUILESS_MAIN(TestShippedGaits)
#include "test_shipped_gaits.moc"
