// Golden trajectories (as Box2D's determinism test): the SHA-256 of a fixed simulation's every
// control step (time, every body's pose, every servo's angle, bit for bit). A change of the
// physics, the CPG, the servos or the model that moves any of them changes the hash: the test
// then fails, and the new hash goes in with the change that explains it, after its figures
// (docs/simulation.md) have been measured again.
#include "sim/simulation.h"
#include "tests/support/support.h"

#include <QCryptographicHash>
#include <QtTest>
#include <cstring>
#include <thread>

using namespace roombots;

namespace {

// the hash of seconds of the simulation of the example called name, and its last distance
struct Golden {
    QByteArray hash;
    double distance = 0;
};

Golden trajectory(const char* name, double seconds) {
    const model::RobotConfig config = testing::loadExample(QLatin1String(name));
    sim::Simulation s(config);
    QCryptographicHash hash(QCryptographicHash::Sha256);
    auto add = [&hash](double v) {
        char bytes[sizeof(double)];
        std::memcpy(bytes, &v, sizeof v);
        hash.addData(bytes, sizeof bytes);
    };
    const Eigen::Vector3d start = s.centerOfMass();
    const int steps = static_cast<int>(std::lround(seconds / s.controlStep()));
    for (int k = 0; k < steps; ++k) {
        s.step();
        add(s.time());
        for (const Eigen::Isometry3d& pose : s.bodyPoses())
            for (int i = 0; i < 12; ++i)
                add(pose.matrix().data()[i]);
        for (const sim::ServoState& servo : s.servos())
            add(servo.angle);
    }
    const Eigen::Vector3d end = s.centerOfMass();
    return {hash.result().toHex(), std::hypot(end.x() - start.x(), end.y() - start.y())};
}

}  // namespace

class TestGolden : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void trajectoriesAreTheRecordedOnes_data() {
        QTest::addColumn<QString>("name");
        QTest::addColumn<double>("seconds");
        QTest::addColumn<QByteArray>("hash");
        // idle joints rigid, 1 ms / 40 (the quadruped files' settings)
        QTest::newRow("quadruped-optimized")
            << QStringLiteral("quadruped-optimized.xml") << 5.0
            << QByteArray("eee9160d70df6c0ab6d230daa4b607a8898974646fcaf690017ffc634960290a");
        // idle joints held by servos, 1 ms / 160
        QTest::newRow("hexapod")
            << QStringLiteral("hexapod.xml") << 3.0
            << QByteArray("bdcabddf367bcf4fe6100c25fb9e29293fc5bb999ce59957e0be522ad4dfcbf5");
    }

    void trajectoriesAreTheRecordedOnes() {
        QFETCH(QString, name);
        QFETCH(double, seconds);
        QFETCH(QByteArray, hash);
        const Golden g = trajectory(name.toLatin1().constData(), seconds);
        QVERIFY2(g.hash == hash, qPrintable(QStringLiteral("%1 over %2 s: hash %3 (distance %4 m), "
                                                           "recorded %5")
                                                .arg(name)
                                                .arg(seconds)
                                                .arg(QString::fromLatin1(g.hash))
                                                .arg(g.distance, 0, 'g', 17)
                                                .arg(QString::fromLatin1(hash))));
    }

    // the same trajectory in another thread while this one runs one too (each simulation its
    // own world, the ODE state per thread)
    void theSameInParallelThreads() {
        Golden other;
        std::thread t([&other] { other = trajectory("quadruped-optimized.xml", 2.0); });
        const Golden here = trajectory("quadruped-optimized.xml", 2.0);
        t.join();
        QCOMPARE(other.hash, here.hash);
        QCOMPARE(other.distance, here.distance);
    }
};

QTEST_MAIN(TestGolden)
#include "test_golden.moc"
