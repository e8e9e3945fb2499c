// Model "hopf" against analysis: the limit cycle radius sqrt(mu), the stance and swing durations
// set by omega_stance and omega_swing, the amplitude and period right at the 10-ms control step
// across the parameters' range (sub-stepping), and the quadruped gait patterns of Righetti &
// Ijspeert 2008 produced by the coupling matrices.
#include "core/cpg/hopf_oscillator.h"

#include "core/cpg/gait.h"
#include "core/cpg/network.h"
#include "core/util/error.h"
#include "cpg_test_util.h"

#include <QtTest>
#include <algorithm>

using namespace cpgtest;
using H = roombots::cpg::HopfOscillatorModel;

namespace {

// lag of each leg behind LF in fractions of a period, from the last stance onsets (upward
// zero crossings of y)
std::array<double, 4> measureLags(const std::vector<Crossings>& c) {
    const std::vector<double>& lf = c[0].times;
    const double period = lf[lf.size() - 1] - lf[lf.size() - 2];
    std::array<double, 4> lag{};
    for (int leg = 0; leg < 4; ++leg) {
        const double d = (c[size_t(leg)].times.back() - lf.back()) / period;
        lag[size_t(leg)] = d - std::floor(d);
    }
    return lag;
}

// distance between two lags on the unit circle
double lagDistance(double a, double b) {
    const double d = std::abs(a - b);
    return std::min(d, 1.0 - d);
}

}  // namespace

class TestCpgHopfOscillator : public QObject {
    Q_OBJECT
private Q_SLOTS:
    // from inside and outside, with alpha == beta and alpha != beta, r -> sqrt(mu)
    void radiusConvergesToSqrtMu() {
        for (const auto& [alpha, beta] : {std::pair(50.0, 50.0), std::pair(10.0, 30.0)}) {
            for (double start : {0.05, 3.0}) {
                NetworkSpec spec;
                spec.model = QStringLiteral("hopf");
                spec.neurons.push_back(
                    neuron(QStringLiteral("n"), params({{"mu", 2.25},
                                                        {"alpha", alpha},
                                                        {"beta", beta},
                                                        {"stance_frequency", 0.5},
                                                        {"swing_frequency", 1.5}})));
                Network net(spec);
                State s = net.state(0);
                s.values[H::kX] = start;
                s.values[H::kY] = 0.0;
                net.setState(s);
                for (int k = 0; k < 3000; ++k) {
                    net.step(0.001);
                    if (net.time() > 1.0) {
                        const State st = net.state(0);
                        const double r = std::hypot(st.values[H::kX], st.values[H::kY]);
                        QVERIFY2(std::abs(r / 1.5 - 1.0) < 0.01,
                                 qPrintable(QStringLiteral("alpha %1 beta %2 start %3: r %4")
                                                .arg(alpha)
                                                .arg(beta)
                                                .arg(start)
                                                .arg(r)));
                    }
                }
            }
        }
    }

    // at the control step the limit cycle is right whatever the stiffness: the joint amplitude
    // within 2% of A, the period within 3% of int_0^2pi dtheta / omega(sqrt(mu) sin theta)
    // (on the cycle r^2 = mu the radial terms vanish, for any alpha and beta)
    void limitCycleAtTheControlStepAcrossTheRange() {
        const double dt = 0.01, amplitude = 30.0;
        int cases = 0, worstSubsteps = 0;
        double worstAmplitude = 0, worstPeriod = 0;
        for (const auto& [alpha, beta] :
             {std::pair(5.0, 5.0), std::pair(50.0, 50.0), std::pair(200.0, 200.0),
              std::pair(10.0, 200.0), std::pair(200.0, 10.0)})
            for (double mu : {0.25, 1.0, 4.0, 16.0})
                for (double b : {0.0, 10.0, 50.0, 200.0})
                    for (const auto& [fStance, fSwing] :
                         {std::pair(0.5, 0.5), std::pair(0.4, 1.2), std::pair(2.0, 5.0)}) {
                        NetworkSpec spec;
                        spec.model = QStringLiteral("hopf");
                        spec.neurons.push_back(
                            neuron(QStringLiteral("n"), params({{"alpha", alpha},
                                                                {"beta", beta},
                                                                {"mu", mu},
                                                                {"b", b},
                                                                {"stance_frequency", fStance},
                                                                {"swing_frequency", fSwing},
                                                                {"amplitude", amplitude}})));
                        Network net(spec);
                        worstSubsteps = std::max(worstSubsteps, net.substeps(dt));
                        auto omega = [&](double theta) {
                            const double y = std::sqrt(mu) * std::sin(theta);
                            return 2 * kPi * fStance / (std::exp(-b * y) + 1) +
                                   2 * kPi * fSwing / (std::exp(b * y) + 1);
                        };
                        const int m = 20000;
                        double period = 1 / omega(0) + 1 / omega(2 * kPi);
                        for (int i = 1; i < m; ++i)
                            period += (i % 2 ? 4.0 : 2.0) / omega(2 * kPi * i / m);
                        period *= 2 * kPi / m / 3;
                        // settle (filters and radius), then measure over whole periods
                        Crossings up;
                        double low = 1e9, high = -1e9;
                        const double settle = 3.0 + 2 * period, end = settle + 4 * period;
                        while (net.time() < end) {
                            net.step(dt);
                            const double theta = net.output(0);
                            if (net.time() > settle) {
                                up.add(net.time(), theta);
                                low = std::min(low, theta);
                                high = std::max(high, theta);
                            }
                        }
                        const QString what = QStringLiteral("alpha %1 beta %2 mu %3 b %4 f %5/%6: ")
                                                 .arg(alpha)
                                                 .arg(beta)
                                                 .arg(mu)
                                                 .arg(b)
                                                 .arg(fStance)
                                                 .arg(fSwing);
                        QVERIFY2(up.times.size() >= 3, qPrintable(what + "no oscillation"));
                        const double measured =
                            (up.times.back() - up.times.front()) / double(up.times.size() - 1);
                        const double a = (high - low) / 2 * 180 / kPi;
                        const double amplitudeError = std::abs(a / amplitude - 1);
                        const double periodError = std::abs(measured / period - 1);
                        worstAmplitude = std::max(worstAmplitude, amplitudeError);
                        worstPeriod = std::max(worstPeriod, periodError);
                        QVERIFY2(amplitudeError < 0.02,
                                 qPrintable(what + QStringLiteral("amplitude %1 deg").arg(a)));
                        QVERIFY2(periodError < 0.03,
                                 qPrintable(what + QStringLiteral("period %1 s, expected %2 s")
                                                       .arg(measured)
                                                       .arg(period)));
                        ++cases;
                    }
        qInfo(
            "%d cases; worst amplitude error %.2f%%, period error %.2f%%; at most %d "
            "sub-steps of the 10-ms step",
            cases, 100 * worstAmplitude, 100 * worstPeriod, worstSubsteps);
        QCOMPARE(cases, 240);
    }

    // a neuron too stiff for any reasonable sub-stepping is refused by name
    void tooStiffIsRefusedNamingTheNeuron() {
        NetworkSpec spec;
        spec.model = QStringLiteral("hopf");
        spec.neurons.push_back(
            neuron(QStringLiteral("stiff"), params({{"alpha", 1e7}, {"amplitude", 10.0}})));
        Network net(spec);
        try {
            net.step(0.01);
            QFAIL("stepped");
        } catch (const roombots::Error& e) {
            QCOMPARE(e.subject(), QStringLiteral("stiff"));
            QVERIFY2(e.message().contains(QStringLiteral("too stiff")), qPrintable(e.message()));
        }
    }

    // stance (y > 0) lasts int_0^pi dtheta / omega(sqrt(mu) sin theta), about pi / omega_stance;
    // swing the same over (pi, 2 pi), about pi / omega_swing
    void stanceAndSwingDurations() {
        const double fStance = 0.4, fSwing = 1.2, b = 50.0, mu = 1.0;
        NetworkSpec spec;
        spec.model = QStringLiteral("hopf");
        spec.neurons.push_back(neuron(QStringLiteral("n"), params({{"stance_frequency", fStance},
                                                                   {"swing_frequency", fSwing},
                                                                   {"b", b},
                                                                   {"amplitude", 30.0}})));
        Network net(spec);
        // onsets of stance (y up through 0) and of swing (y down through 0)
        Crossings stanceOnsets, swingOnsets;
        double prevTheta = net.output(0);
        bool stanceMovesBack = true;
        for (int k = 0; k < 12000; ++k) {
            net.step(0.001);
            const double y = net.state(0).values[H::kY];
            stanceOnsets.add(net.time(), y);
            swingOnsets.add(net.time(), -y);
            // the joint moves backwards (output decreasing) during stance, after the ramp-up
            const double theta = net.output(0);
            if (net.time() > 1.0 && y > 0.05 && theta > prevTheta)
                stanceMovesBack = false;
            prevTheta = theta;
        }
        QVERIFY(stanceMovesBack);
        QVERIFY(stanceOnsets.times.size() >= 4 && swingOnsets.times.size() >= 4);
        // durations of the last complete stance and swing phases
        const double lastStance = stanceOnsets.times.back();
        const double swingStart =
            *std::lower_bound(swingOnsets.times.begin(), swingOnsets.times.end(),
                              stanceOnsets.times[stanceOnsets.times.size() - 2]);
        const double stance = swingStart - stanceOnsets.times[stanceOnsets.times.size() - 2];
        const double swing = lastStance - swingStart;
        // reduced phase equation on the limit cycle (alpha == beta): dtheta/dt = omega(y)
        auto omega = [&](double theta) {
            const double y = std::sqrt(mu) * std::sin(theta);
            return 2 * kPi * fStance / (std::exp(-b * y) + 1) +
                   2 * kPi * fSwing / (std::exp(b * y) + 1);
        };
        auto simpson = [&](double a, double c) {
            const int m = 20000;
            const double h = (c - a) / m;
            double s = 1 / omega(a) + 1 / omega(c);
            for (int i = 1; i < m; ++i)
                s += (i % 2 ? 4.0 : 2.0) / omega(a + i * h);
            return s * h / 3;
        };
        const double expectedStance = simpson(0.0, kPi), expectedSwing = simpson(kPi, 2 * kPi);
        qInfo(
            "stance %.4f s (quadrature %.4f, 1/(2 f_stance) %.4f); swing %.4f s (quadrature "
            "%.4f, 1/(2 f_swing) %.4f)",
            stance, expectedStance, 0.5 / fStance, swing, expectedSwing, 0.5 / fSwing);
        QVERIFY(std::abs(stance / expectedStance - 1) < 1e-3);
        QVERIFY(std::abs(swing / expectedSwing - 1) < 1e-3);
        QVERIFY(std::abs(stance * 2 * fStance - 1) < 0.05);
        QVERIFY(std::abs(swing * 2 * fSwing - 1) < 0.05);
    }

    void gaitPatterns_data() {
        QTest::addColumn<QString>("gait");
        QTest::addColumn<double>("fStance");
        QTest::addColumn<double>("fSwing");
        for (const QString& g : gaitNames()) {
            QTest::newRow(qPrintable(g + QStringLiteral(" symmetric"))) << g << 1.0 << 1.0;
            QTest::newRow(qPrintable(g + QStringLiteral(" duty 0.75"))) << g << 0.5 << 1.5;
        }
    }

    // trot: diagonal legs in phase, lateral anti-phase; pace: same-side legs in phase; bound:
    // front pair and hind pair; walk: LF, RH, RF, LH a quarter period apart
    void gaitPatterns() {
        QFETCH(QString, gait);
        QFETCH(double, fStance);
        QFETCH(double, fSwing);
        const std::array<double, 4> published = gaitByName(gait).lag;
        std::mt19937 rng(3);
        for (int trial = 0; trial < 3; ++trial) {
            NetworkSpec spec;
            spec.model = QStringLiteral("hopf");
            spec.gait = gait;
            spec.globals = params({{"stance_frequency", fStance}, {"swing_frequency", fSwing}});
            for (int leg = 0; leg < 4; ++leg)
                spec.neurons.push_back(
                    neuron(QStringLiteral("leg%1").arg(leg), params({{"leg", leg}})));
            Network net(spec);
            randomizePhases(net, rng);
            std::vector<Crossings> onsets(4);
            // the walk's quarter lags are reached slowly (weakly stable with alpha = 50)
            for (int k = 0; k < 45000; ++k) {
                net.step(0.001);
                if (net.time() > 40.0)
                    for (int leg = 0; leg < 4; ++leg)
                        onsets[size_t(leg)].add(net.time(), net.state(leg).values[H::kY]);
            }
            const std::array<double, 4> lag = measureLags(onsets);
            for (int leg = 0; leg < 4; ++leg)
                QVERIFY2(lagDistance(lag[size_t(leg)], published[size_t(leg)]) < 0.02,
                         qPrintable(QStringLiteral("%1 trial %2: lags %3 %4 %5 %6")
                                        .arg(gait)
                                        .arg(trial)
                                        .arg(lag[0])
                                        .arg(lag[1])
                                        .arg(lag[2])
                                        .arg(lag[3])));
            if (gait == QLatin1String("walk")) {
                // four-beat order of the stance onsets: LF, RH, RF, LH
                std::array<int, 4> order = {0, 1, 2, 3};
                std::sort(order.begin(), order.end(),
                          [&](int a, int b) { return lag[size_t(a)] < lag[size_t(b)]; });
                QCOMPARE(order, (std::array<int, 4>{int(Leg::LF), int(Leg::RH), int(Leg::RF),
                                                    int(Leg::LH)}));
            }
        }
    }
};

QTEST_GUILESS_MAIN(TestCpgHopfOscillator)
#include "test_cpg_hopf_oscillator.moc"
