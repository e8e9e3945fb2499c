// Model "phase" against analysis: phase locking to the biases (pairs and chains), intrinsic
// frequencies of uncoupled oscillators, critically damped amplitude and offset, and its
// stiffness guard (eq. 1.5 of the header): sub-steps where one control step would not do, a
// refusal with the largest value that works where even kMaxSubsteps would not.
#include "core/cpg/phase_oscillator.h"

#include "core/cpg/network.h"
#include "core/util/error.h"
#include "cpg_test_util.h"

#include <QRegularExpression>
#include <QtTest>
#include <functional>

using namespace cpgtest;
using P = roombots::cpg::PhaseOscillatorModel;

Q_DECLARE_METATYPE(std::function<void(roombots::cpg::NetworkSpec&, double)>)

namespace {

// a pair a <-> b at 1 Hz with amplitude R [deg], weight w both ways and biases psi and -psi
NetworkSpec pair(double w, double amplitudeDeg, double psiDeg) {
    NetworkSpec spec;
    spec.globals = params({{"frequency", 1.0}, {"amplitude", amplitudeDeg}});
    NeuronSpec a = neuron(QStringLiteral("a"), {});
    NeuronSpec b = neuron(QStringLiteral("b"), {});
    link(b, QStringLiteral("a"), params({{"weight", w}, {"phase_bias", psiDeg}}));
    link(a, QStringLiteral("b"), params({{"weight", w}, {"phase_bias", -psiDeg}}));
    spec.neurons = {a, b};
    return spec;
}

// how far [deg] the pair's phase difference phi_a - phi_b ends from psi after `seconds` at the
// 10-ms control step, from random phases
double lockError(const NetworkSpec& spec, double psiDeg, double seconds, std::mt19937& rng) {
    Network net(spec);
    randomizePhases(net, rng);
    while (net.time() < seconds)
        net.step(0.01);
    const double diff = net.state(0).values[P::kPhi] - net.state(1).values[P::kPhi];
    return std::abs(wrap(diff - psiDeg * kPi / 180)) * 180 / kPi;
}

// the message of the Error building and stepping spec at dt throws, empty when none
QString refusal(const NetworkSpec& spec, double dt, QString* subject = nullptr) {
    try {
        Network net(spec);
        net.step(dt);
    } catch (const roombots::Error& e) {
        if (subject)
            *subject = e.subject();
        return e.message();
    }
    return QString();
}

}  // namespace

class TestCpgPhaseOscillator : public QObject {
    Q_OBJECT
private Q_SLOTS:
    // two oscillators with biases psi and -psi lock to phi_0 - phi_1 = psi from random starts
    void pairLocksToBias() {
        std::mt19937 rng(7);
        for (double psiDeg : {30.0, 90.0, -120.0, 170.0, 0.0}) {
            for (int trial = 0; trial < 4; ++trial) {
                NetworkSpec spec;
                spec.globals = params({{"frequency", 1.0}, {"amplitude", 30.0}});
                NeuronSpec a = neuron(QStringLiteral("a"), {});
                NeuronSpec b = neuron(QStringLiteral("b"), {});
                link(b, QStringLiteral("a"), params({{"weight", 2.0}, {"phase_bias", psiDeg}}));
                link(a, QStringLiteral("b"), params({{"weight", 2.0}, {"phase_bias", -psiDeg}}));
                spec.neurons = {a, b};
                Network net(spec);
                randomizePhases(net, rng);
                for (int s = 0; s < 4000; ++s)
                    net.step(0.005);
                const double diff = net.state(0).values[P::kPhi] - net.state(1).values[P::kPhi];
                const double psi = psiDeg * kPi / 180.0;
                QVERIFY2(std::abs(wrap(diff - psi)) < 1e-3,
                         qPrintable(QStringLiteral("psi %1 deg: locked at %2 deg")
                                        .arg(psiDeg)
                                        .arg(wrap(diff) * 180 / kPi)));
            }
        }
    }

    // a bidirectional chain locks to phi_0 - phi_k = sum of the biases along the chain
    void chainLocksToSumOfBiases() {
        std::mt19937 rng(11);
        std::uniform_real_distribution<double> biasDeg(-150.0, 150.0);
        const int n = 6;
        for (int trial = 0; trial < 3; ++trial) {
            NetworkSpec spec;
            spec.globals = params({{"frequency", 0.7}, {"amplitude", 25.0}});
            std::vector<double> psi(n, 0.0);
            for (int i = 0; i < n; ++i) {
                NeuronSpec ni = neuron(QStringLiteral("n%1").arg(i), {});
                if (i > 0) {
                    psi[size_t(i)] = biasDeg(rng);
                    link(ni, QStringLiteral("n%1").arg(i - 1),
                         params({{"weight", 2.0}, {"phase_bias", psi[size_t(i)]}}));
                }
                spec.neurons.push_back(ni);
            }
            for (int i = 1; i < n; ++i)
                link(spec.neurons[size_t(i - 1)], QStringLiteral("n%1").arg(i),
                     params({{"weight", 2.0}, {"phase_bias", -psi[size_t(i)]}}));
            Network net(spec);
            randomizePhases(net, rng);
            for (int s = 0; s < 8000; ++s)
                net.step(0.005);
            double sum = 0.0;
            for (int k = 1; k < n; ++k) {
                sum += psi[size_t(k)] * kPi / 180.0;
                const double diff = net.state(0).values[P::kPhi] - net.state(k).values[P::kPhi];
                QVERIFY2(std::abs(wrap(diff - sum)) < 1e-3,
                         qPrintable(QStringLiteral("trial %1 neuron %2: off by %3 rad")
                                        .arg(trial)
                                        .arg(k)
                                        .arg(wrap(diff - sum))));
            }
        }
    }

    // without links each output oscillates at its own frequency
    void uncoupledKeepOwnFrequency() {
        const std::vector<double> freqs = {0.3, 0.8, 1.7};
        NetworkSpec spec;
        for (size_t i = 0; i < freqs.size(); ++i)
            spec.neurons.push_back(
                neuron(QStringLiteral("n%1").arg(i),
                       params({{"frequency", freqs[i]}, {"amplitude", 20.0}, {"offset", -10.0}})));
        Network net(spec);
        std::vector<Crossings> crossings(freqs.size());
        const double dt = 0.001, offset = -10.0 * kPi / 180.0;
        for (int s = 0; s < 30000; ++s) {
            net.step(dt);
            if (net.time() > 2.0)  // amplitude and offset have converged
                for (size_t i = 0; i < freqs.size(); ++i)
                    crossings[i].add(net.time(), net.output(int(i)) - offset);
        }
        for (size_t i = 0; i < freqs.size(); ++i) {
            const std::vector<double>& t = crossings[i].times;
            QVERIFY(t.size() > 5);
            const double period = (t.back() - t.front()) / double(t.size() - 1);
            QVERIFY2(std::abs(period * freqs[i] - 1.0) < 1e-6,
                     qPrintable(QStringLiteral("f %1 Hz: period %2 s").arg(freqs[i]).arg(period)));
        }
    }

    // r and x follow the critically damped solution R (1 - (1 + a t / 2) exp(-a t / 2))
    void amplitudeAndOffsetCriticallyDamped() {
        const double R = 40.0 * kPi / 180.0, X = 10.0 * kPi / 180.0, ar = 20.0, ax = 8.0;
        NetworkSpec spec;
        spec.neurons.push_back(
            neuron(QStringLiteral("n"),
                   params({{"amplitude", 40.0}, {"offset", 10.0}, {"a_r", ar}, {"a_x", ax}})));
        Network net(spec);
        double prevR = 0.0, prevX = 0.0;
        for (int s = 0; s < 2000; ++s) {
            net.step(0.005);
            const double t = net.time();
            const State st = net.state(0);
            const double r = st.values[P::kR], x = st.values[P::kX];
            QVERIFY(std::abs(r - R * (1 - (1 + ar * t / 2) * std::exp(-ar * t / 2))) < 1e-6);
            QVERIFY(std::abs(x - X * (1 - (1 + ax * t / 2) * std::exp(-ax * t / 2))) < 1e-6);
            // monotone, never above the target: no overshoot
            QVERIFY(r >= prevR && r <= R);
            QVERIFY(x >= prevX && x <= X);
            prevR = r;
            prevX = x;
        }
        QVERIFY(std::abs(prevR - R) < 1e-9 && std::abs(prevX - X) < 1e-9);
    }

    // a new R mid-run: r follows the critically damped solution from its current state and the
    // output does not jump
    void amplitudeChangeIsSmooth() {
        const double ar = 20.0, dt = 0.002;
        NetworkSpec spec;
        spec.neurons.push_back(
            neuron(QStringLiteral("n"), params({{"amplitude", 30.0}, {"frequency", 1.0}})));
        Network net(spec);
        double maxChange = 0.0, prev = net.output(0);
        for (int s = 0; s < 1500; ++s) {
            net.step(dt);
            if (net.time() > 2.0)
                maxChange = std::max(maxChange, std::abs(net.output(0) - prev));
            prev = net.output(0);
        }
        const State at = net.state(0);
        const double r0 = at.values[P::kR], v0 = at.values[P::kDr], t0 = net.time();
        const double R2 = 50.0 * kPi / 180.0;
        net.setParam(0, QStringLiteral("amplitude"), 50.0);
        QCOMPARE(net.paramValue(0, QStringLiteral("amplitude")), 50.0);
        // first step after the change: an ordinary step
        net.step(dt);
        QVERIFY(std::abs(net.output(0) - prev) <= 1.05 * maxChange);
        // then the analytic transition u = (u0 + (v0 + a/2 u0) tau) exp(-a tau / 2)
        const double u0 = r0 - R2;
        const double omega = 2 * kPi;
        prev = net.output(0);
        for (int s = 0; s < 1000; ++s) {
            net.step(dt);
            const double tau = net.time() - t0;
            const double r = net.state(0).values[P::kR];
            const double expected = R2 + (u0 + (v0 + ar / 2 * u0) * tau) * std::exp(-ar * tau / 2);
            QVERIFY(std::abs(r - expected) < 1e-6);
            QVERIFY(r <= R2);
            // |dTheta/dt| <= |dr/dt| + r omega
            const double bound = (std::abs(R2 - r0) * ar / 2 / std::exp(1.0) + R2 * omega) * dt;
            QVERIFY(std::abs(net.output(0) - prev) <= 1.01 * bound);
            prev = net.output(0);
        }
    }

    // a_r = 600 at the 10-ms step (h a_r / 2 = 3, past RK4's stability at 2.785) grew to 1e10,
    // then NaN; sub-stepped it follows the critically damped solution
    void aStiffFilterIsSubSteppedToTheCriticallyDampedSolution() {
        const double ar = 600.0, R = 30.0 * kPi / 180.0, dt = 0.01;
        NetworkSpec spec;
        spec.neurons.push_back(
            neuron(QStringLiteral("n"), params({{"amplitude", 30.0}, {"a_r", ar}})));
        Network net(spec);
        QCOMPARE(net.substeps(dt), 6);  // 0.01 s * 600/s
        double prev = 0.0;
        for (int s = 0; s < 100; ++s) {
            net.step(dt);
            const double t = net.time(), r = net.state(0).values[P::kR];
            QVERIFY2(std::abs(r - R * (1 - (1 + ar * t / 2) * std::exp(-ar * t / 2))) < 0.01 * R,
                     qPrintable(QStringLiteral("t %1 s: r %2").arg(t).arg(r)));
            QVERIFY(r >= prev && r <= R);  // no overshoot
            prev = r;
        }
        QVERIFY(std::abs(prev - R) < 1e-9);
    }

    // the sub-steps are (1.5): h <= 1 / max(a_r, a_x, 2 sum |w| R_parent + K, omega); one
    // 10-ms step for the usual settings, so their trajectories stay as they were
    void subStepsFollowTheBound_data() {
        QTest::addColumn<double>("ar");
        QTest::addColumn<double>("ax");
        QTest::addColumn<double>("weight");
        QTest::addColumn<double>("amplitude");  // [deg], both neurons
        QTest::addColumn<double>("gain");       // feedback_gain
        QTest::addColumn<double>("frequency");  // [Hz]
        QTest::addColumn<int>("substeps");
        QTest::newRow("defaults") << 20.0 << 20.0 << 1.0 << 30.0 << 0.0 << 1.0 << 1;
        QTest::newRow("a_r 100: one step") << 100.0 << 20.0 << 1.0 << 30.0 << 0.0 << 1.0 << 1;
        QTest::newRow("a_r 101: two") << 101.0 << 20.0 << 1.0 << 30.0 << 0.0 << 1.0 << 2;
        QTest::newRow("a_x 3000") << 20.0 << 3000.0 << 1.0 << 30.0 << 0.0 << 1.0 << 30;
        // 2 w R = 2 * 300 * 0.5236 = 314.2/s
        QTest::newRow("weight 300") << 20.0 << 20.0 << 300.0 << 30.0 << 0.0 << 1.0 << 4;
        QTest::newRow("weight -300") << 20.0 << 20.0 << -300.0 << 30.0 << 0.0 << 1.0 << 4;
        // the parent's amplitude counts: 2 * 300 * 1.5708 = 942.5/s
        QTest::newRow("weight 300, 90 deg") << 20.0 << 20.0 << 300.0 << 90.0 << 0.0 << 1.0 << 10;
        QTest::newRow("weight 300, 0 deg") << 20.0 << 20.0 << 300.0 << 0.0 << 0.0 << 1.0 << 1;
        // 314.2 + 200 = 514.2/s
        QTest::newRow("and feedback 200") << 20.0 << 20.0 << 300.0 << 30.0 << 200.0 << 1.0 << 6;
        // omega = 2 pi 100 = 628.3/s
        QTest::newRow("100 Hz") << 20.0 << 20.0 << 1.0 << 30.0 << 0.0 << 100.0 << 7;
    }
    void subStepsFollowTheBound() {
        QFETCH(double, ar);
        QFETCH(double, ax);
        QFETCH(double, weight);
        QFETCH(double, amplitude);
        QFETCH(double, gain);
        QFETCH(double, frequency);
        QFETCH(int, substeps);
        NetworkSpec spec = pair(weight, amplitude, 90.0);
        spec.globals = params({{"a_r", ar},
                               {"a_x", ax},
                               {"amplitude", amplitude},
                               {"feedback_gain", gain},
                               {"frequency", frequency}});
        Network net(spec);
        QCOMPARE(net.substeps(0.01), substeps);
        // and what it takes stays finite
        for (int s = 0; s < 100; ++s)
            net.step(0.01);
        for (int i = 0; i < 2; ++i)
            for (double v : net.state(i).values)
                QVERIFY(std::isfinite(v));
    }

    // couplings too stiff for the 10-ms step (2 w R h > 2.785) locked at spurious fixed points
    // of the RK4 map: w = 300 locked the pair 16, 66, 86 and 32 deg off its bias at amplitudes
    // of 30, 45, 60 and 90 deg. Every weight that is accepted locks at its bias, up to the
    // largest, which takes all 1000 sub-steps
    void anAcceptedCouplingLocksAtItsBias() {
        std::mt19937 rng(5);
        const double largest = 95490;  // the refusal's "at most" at 30 deg (see below)
        for (double w : {30.0, 300.0, 3000.0, 30000.0, largest, -300.0})
            for (double amplitude : {30.0, 45.0, 60.0, 90.0}) {
                if (w == largest && amplitude != 30.0)
                    continue;
                for (double psi : {90.0, -45.0}) {
                    const NetworkSpec spec = pair(w, amplitude, psi);
                    // a negative weight repels: it locks half a period away
                    const double error = lockError(spec, w < 0 ? psi + 180 : psi, 3.0, rng);
                    QVERIFY2(error < 0.5,
                             qPrintable(QStringLiteral("w %1, %2 deg, bias %3: %4 deg off")
                                            .arg(w)
                                            .arg(amplitude)
                                            .arg(psi)
                                            .arg(error)));
                }
            }
        QCOMPARE(Network(pair(largest, 30.0, 90.0)).substeps(0.01), 1000);
    }

    // past what 1000 sub-steps of the 10-ms step integrate a neuron is refused, naming it, the
    // setting and the largest value that works; that value integrates and stays finite
    void tooStiffIsRefusedWithTheLargestValueThatWorks_data() {
        using Set = std::function<void(NetworkSpec&, double)>;
        QTest::addColumn<Set>("set");
        QTest::addColumn<double>("value");
        QTest::addColumn<QString>("says");
        QTest::addColumn<double>("largest");
        // 1000 / 0.01 s
        QTest::newRow("a_r") << Set([](NetworkSpec& s, double v) {
            s.neurons[1].params[QStringLiteral("a_r")].value = v;
        }) << 1e6 << "neuron 'b': a_r 1e+06 is too stiff for the CPG step of 0.01 s"
                             << 100000.0;
        QTest::newRow("a_x") << Set([](NetworkSpec& s, double v) {
            s.neurons[1].params[QStringLiteral("a_x")].value = v;
        }) << 4e5 << "neuron 'b': a_x 400000 is too stiff for the CPG step of 0.01 s"
                             << 100000.0;
        // 1e5 / (2 pi) Hz
        QTest::newRow("frequency") << Set([](NetworkSpec& s, double v) {
            s.neurons[1].params[QStringLiteral("frequency")].value = v;
        }) << 3e4 << "neuron 'b': frequency 30000 Hz is too fast for the CPG step of 0.01 s"
                                   << 15910.0;
        // 1e5 / (2 * 0.5236 rad)
        QTest::newRow("weight") << Set([](NetworkSpec& s, double v) {
            s.neurons[1].links[0].params[QStringLiteral("weight")].value = v;
        }) << 1e6 << "neuron 'b': weight 1e+06 of the link from 'a' is too stiff for the CPG step"
                                << 95490.0;
        QTest::newRow("negative weight") << Set([](NetworkSpec& s, double v) {
            s.neurons[1].links[0].params[QStringLiteral("weight")].value = -v;
        }) << 1e6 << "neuron 'b': weight -1e+06 of the link from 'a' is too stiff"
                                         << 95490.0;
        // 1e5 - 2 * 1 * 0.5236
        QTest::newRow("feedback_gain") << Set([](NetworkSpec& s, double v) {
            s.neurons[1].params[QStringLiteral("feedback_gain")].value = v;
        }) << 1e6 << "neuron 'b': feedback_gain 1e+06 is too stiff for the CPG step"
                                       << 99990.0;
    }
    void tooStiffIsRefusedWithTheLargestValueThatWorks() {
        QFETCH(std::function<void(NetworkSpec&, double)>, set);
        QFETCH(double, value);
        QFETCH(QString, says);
        QFETCH(double, largest);
        const double dt = 0.01;
        NetworkSpec spec = pair(1.0, 30.0, 90.0);
        set(spec, value);
        QString subject;
        const QString message = refusal(spec, dt, &subject);
        QVERIFY2(message.startsWith(says), qPrintable(message));
        QCOMPARE(subject, QStringLiteral("b"));
        QVERIFY2(message.contains(QStringLiteral("more than 1000")), qPrintable(message));
        const QRegularExpressionMatch m =
            QRegularExpression(QStringLiteral("at (most|least) (-?[0-9.e+]+)( Hz)?$"))
                .match(message);
        QVERIFY2(m.hasMatch(), qPrintable(message));
        const double said = std::abs(m.captured(2).toDouble());
        QCOMPARE(said, largest);
        // the value said: accepted, at (about) 1000 sub-steps, and finite after 1 s
        set(spec, value < 0 ? -said : said);
        Network net(spec);
        QVERIFY2(net.substeps(dt) > 990 && net.substeps(dt) <= 1000,
                 qPrintable(QString::number(net.substeps(dt))));
        for (int s = 0; s < 100; ++s)
            net.step(dt);
        for (int i = 0; i < 2; ++i)
            for (double v : net.state(i).values)
                QVERIFY2(std::isfinite(v), qPrintable(message));
        // a little more is refused
        set(spec, 1.01 * (value < 0 ? -said : said));
        QVERIFY(!refusal(spec, dt).isEmpty());
    }

    // a setting refused at one step is taken at a finer one: the bound is 1000 sub-steps of
    // the step, and it says so
    void theBoundScalesWithTheStep() {
        NetworkSpec spec = pair(1.0, 30.0, 90.0);
        spec.neurons[0].params[QStringLiteral("a_r")].value = 5e5;
        QVERIFY(!refusal(spec, 0.01).isEmpty());
        QVERIFY2(refusal(spec, 0.001).isEmpty(), qPrintable(refusal(spec, 0.001)));
        QVERIFY(refusal(spec, 0.01).contains(QStringLiteral("at most 100000")));
        const QString coarse = refusal(spec, 0.1);
        QVERIFY2(coarse.contains(QStringLiteral("step of 0.1 s")) &&
                     coarse.contains(QStringLiteral("at most 10000")),
                 qPrintable(coarse));
    }
};

QTEST_GUILESS_MAIN(TestCpgPhaseOscillator)
#include "test_cpg_phase_oscillator.moc"
