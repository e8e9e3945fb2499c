// Model "phase" against analysis: phase locking to the biases (pairs and chains), intrinsic
// frequencies of uncoupled oscillators, critically damped amplitude and offset.
#include "core/cpg/phase_oscillator.h"

#include "core/cpg/network.h"
#include "cpg_test_util.h"

#include <QtTest>

using namespace cpgtest;
using P = roombots::cpg::PhaseOscillatorModel;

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
};

QTEST_GUILESS_MAIN(TestCpgPhaseOscillator)
#include "test_cpg_phase_oscillator.moc"
