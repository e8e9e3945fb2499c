// Servo feedback (report section 3.2.2): with a speed-limited servo (2.618 rad/s) and a trot at
// 0.8 Hz with a large amplitude, the RMS error between neuron output and servo angle is clearly
// lower with feedback than without; a servo that keeps up is hardly disturbed.
#include "core/cpg/network.h"
#include "cpg_test_util.h"

#include <QtTest>

using namespace cpgtest;

namespace {

/// A position servo: first-order P controller with a velocity clamp.
struct Servo {
    double kp = 10.0;         ///< [1/s]
    double maxSpeed = 2.618;  ///< 25 rpm [rad/s]
    double angle = 0.0;       ///< [rad]
    void step(double target, double dt) {
        const double v = std::clamp(kp * (target - angle), -maxSpeed, maxSpeed);
        angle += v * dt;
    }
};

struct Run {
    double rms = 0.0;        ///< RMS of servo target - servo angle over all joints [rad]
    double frequency = 0.0;  ///< mean frequency of the first leg's output [Hz]
};

// the quadruped's four legs with one servo each, at the control rate dt; servos start at
// their offsets, the robot's rest posture
Run simulate(bool hopf, double feedbackGain, double maxSpeed, double amplitudeDeg,
             double kp = 10.0) {
    NetworkSpec spec = quadrupedSpec(hopf, 0.8, amplitudeDeg);
    spec.neurons.resize(4);  // legs only
    spec.globals[QStringLiteral("feedback_gain")].value = feedbackGain;
    Network net(spec);
    std::vector<Servo> servos(4);
    for (int i = 0; i < 4; ++i) {
        servos[size_t(i)].maxSpeed = maxSpeed;
        servos[size_t(i)].kp = kp;
        servos[size_t(i)].angle = net.servoTarget(i);
    }
    const double dt = 0.002;
    double sum = 0.0;
    long count = 0;
    Crossings crossings;
    for (int k = 0; k < 15000; ++k) {
        // measured angles in, one step, targets out
        for (int i = 0; i < 4; ++i)
            net.setMeasuredServoAngle(i, servos[size_t(i)].angle);
        net.step(dt);
        for (int i = 0; i < 4; ++i)
            servos[size_t(i)].step(net.servoTarget(i), dt);
        if (net.time() > 5.0) {
            for (int i = 0; i < 4; ++i) {
                const double e = net.servoTarget(i) - servos[size_t(i)].angle;
                sum += e * e;
                ++count;
            }
            crossings.add(net.time(), net.output(0) - 5.0 * kPi / 180.0);
        }
    }
    Run run;
    run.rms = std::sqrt(sum / double(count));
    const std::vector<double>& t = crossings.times;
    run.frequency = double(t.size() - 1) / (t.back() - t.front());
    return run;
}

}  // namespace

class TestCpgFeedback : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void feedbackReducesTrackingError_data() {
        QTest::addColumn<bool>("hopf");
        QTest::newRow("phase") << false;
        QTest::newRow("hopf") << true;
    }

    // 0.8 Hz, amplitude 60 deg: the neuron asks for up to 2 pi 0.8 1.05 = 5.3 rad/s
    void feedbackReducesTrackingError() {
        QFETCH(bool, hopf);
        const double gain = 10.0;
        const Run open = simulate(hopf, 0.0, 2.618, 60.0);
        const Run closed = simulate(hopf, gain, 2.618, 60.0);
        qInfo(
            "%s model, trot 0.8 Hz, amplitude 60 deg, P servo kp 10/s, max 2.618 rad/s: RMS "
            "tracking error %.4f rad without feedback (%.3f Hz), %.4f rad with feedback_gain "
            "%.0f/s (%.3f Hz)",
            hopf ? "hopf" : "phase", open.rms, open.frequency, closed.rms, gain, closed.frequency);
        QVERIFY(closed.rms < 0.6 * open.rms);
    }

    // a fast servo that keeps up: feedback barely changes the gait (it vanishes when the servo
    // tracks exactly) and the error stays small
    void fastServoHardlyDisturbed() {
        for (bool hopf : {false, true}) {
            const Run open = simulate(hopf, 0.0, 1e9, 10.0, 100.0);
            const Run closed = simulate(hopf, 10.0, 1e9, 10.0, 100.0);
            qInfo(
                "%s model, amplitude 10 deg, kp 100/s, unlimited speed: %.3f Hz / %.4f rad open "
                "loop, "
                "%.3f Hz / %.4f rad with feedback",
                hopf ? "hopf" : "phase", open.frequency, open.rms, closed.frequency, closed.rms);
            QVERIFY(closed.rms <= open.rms);
            QVERIFY(closed.frequency > 0.7 * open.frequency);
        }
    }
};

QTEST_GUILESS_MAIN(TestCpgFeedback)
#include "test_cpg_feedback.moc"
