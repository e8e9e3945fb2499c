// The distributed CPG in simulation (cpg="distributed"): every module runs its own neurons and
// hears of the others over the module tree. On a perfect bus the robot's CPG follows the whole
// network (Coupling::StartOfStep) bit for bit; a slow bus loosens the phase locking; runs
// repeat; the file keeps the setting and refuses bus settings without it.
#include "core/cpg/distributed_network.h"
#include "core/cpg/network.h"
#include "core/model/config_xml.h"
#include "sim/gait_evaluation.h"
#include "sim/simulation.h"
#include "tests/support/support.h"

#include <QtTest>

using namespace roombots;

namespace {

model::RobotConfig distributed(double delay, double loss, double duration = 10) {
    model::RobotConfig config = testing::loadExample(QStringLiteral("quadruped-optimized"));
    config.simulation.cpg = model::CpgMode::Distributed;
    config.simulation.busDelay = delay;
    config.simulation.busLoss = loss;
    config.simulation.duration = duration;
    return config;
}

}  // namespace

class TestDistributedCpg : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void aPerfectBusIsTheWholeNetwork() {
        model::RobotConfig config = distributed(0, 0);
        // with feedback, so that the physics enters the CPG too
        cpg::NetworkSpec spec = config.design.network();
        spec.globals[QStringLiteral("feedback_gain")].value = 2.0;
        QVERIFY(config.design.setNetwork(spec).ok());
        sim::Simulation sim(config);
        QVERIFY(sim.distributedNetwork() != nullptr);
        QCOMPARE(sim.distributedNetwork()->nodeCount(), config.design.moduleCount());
        cpg::Network whole(spec, cpg::NetworkSettings{cpg::Coupling::StartOfStep});
        for (int k = 0; k < 1000; ++k) {
            for (size_t j = 0; j < sim.servos().size(); ++j)
                if (sim.neuronOfJoint(static_cast<int>(j)) >= 0)
                    whole.setMeasuredServoAngle(sim.neuronOfJoint(static_cast<int>(j)),
                                                sim.servos()[j].angle);
            whole.step(sim.controlStep());
            sim.step();
            QVERIFY(!sim.instability());
            for (int i = 0; i < whole.neuronCount(); ++i)
                QVERIFY2(sim.network().state(i).values == whole.state(i).values,
                         qPrintable(QStringLiteral("step %1, neuron %2").arg(k).arg(i)));
        }
        QCOMPARE(sim.network().time(), whole.time());
        QVERIFY(sim.distributedNetwork()->stats().messagesSent > 0);
    }

    void aSlowBusLoosensThePhaseLocking() {
        const sim::GaitResult perfect = sim::evaluateGait(distributed(0, 0));
        const sim::GaitResult slow = sim::evaluateGait(distributed(0.05, 0.3));
        const sim::GaitResult again = sim::evaluateGait(distributed(0.05, 0.3));
        QVERIFY2(perfect.ok && slow.ok, qPrintable(perfect.error + slow.error));
        QVERIFY(perfect.phaseErrorRms >= 0);
        QVERIFY2(slow.phaseErrorRms > perfect.phaseErrorRms + 10,
                 qPrintable(QStringLiteral("%1 against %2 deg")
                                .arg(slow.phaseErrorRms)
                                .arg(perfect.phaseErrorRms)));
        // seeded: the same run again
        QCOMPARE(again.distance, slow.distance);
        QCOMPARE(again.phaseErrorRms, slow.phaseErrorRms);
        // the central CPG: no bus
        model::RobotConfig central = distributed(0, 0);
        central.simulation.cpg = model::CpgMode::Central;
        QVERIFY(sim::Simulation(central).distributedNetwork() == nullptr);
    }

    void theFileKeepsTheBus() {
        const model::RobotConfig config = distributed(0.02, 0.1);
        const model::ConfigReadResult back =
            model::parseConfig(model::writeConfig(config), QStringLiteral("bus.xml"));
        QVERIFY2(back.config, qPrintable(back.errorText()));
        QVERIFY(back.config->simulation == config.simulation);
        // central files do not mention the bus
        model::RobotConfig central = config;
        central.simulation = model::SimulationSettings{};
        QVERIFY(!model::writeConfig(central).contains("bus_"));
    }

    void busSettingsWithoutADistributedCpgAreRefused() {
        QByteArray text = model::writeConfig(testing::loadExample(QStringLiteral("single")));
        text.replace("trials=\"1\"", "trials=\"1\" bus_delay=\"0.02\"");
        const model::ConfigReadResult r = model::parseConfig(text, QStringLiteral("bus.xml"));
        QVERIFY(!r.config);
        QVERIFY2(r.errorText().contains(QStringLiteral("apply to cpg=\"distributed\" only")),
                 qPrintable(r.errorText()));
        QVERIFY2(r.errorText().startsWith(QStringLiteral("bus.xml:")), qPrintable(r.errorText()));
        text.replace("bus_delay=\"0.02\"", "cpg=\"distributed\" bus_loss=\"1.5\"");
        const model::ConfigReadResult loss = model::parseConfig(text, QStringLiteral("bus.xml"));
        QVERIFY(!loss.config);
        QVERIFY2(loss.errorText().contains(QStringLiteral("bus_loss")),
                 qPrintable(loss.errorText()));
    }
};

QTEST_GUILESS_MAIN(TestDistributedCpg)
#include "test_distributed_cpg.moc"
