// Quality on standard functions in 10-D with a shifted optimum (BBOB-style, see
// core/optim/test_functions.h), over 10 seeds, default settings. Targets and budgets:
//
//   algorithm  function    budget   every seed reaches   median reaches
//   cmaes      sphere        3,000   1e-8
//   cmaes      ellipsoid    10,000   1e-8                 (condition 1e6)
//   cmaes      rosenbrock   20,000   1e-8
//   cmaes      rastrigin   200,000   1e-8                 (IPOP restarts)
//   pso        sphere       20,000   1e-8
//   pso        ellipsoid    30,000   1e-8
//   pso        rosenbrock  100,000   5                    1      (a run may end near the
//                                                               second minimum, f = 3.99)
//   pso        rastrigin   100,000   6                    5
//   powell     sphere        1,000   1e-8
//   powell     ellipsoid     1,000   1e-8
//   powell     rosenbrock   20,000   1e-8
//   powell     rastrigin   100,000   5                    (separable: line searches help)
//   random     sphere       20,000   20                   (expected about 11 at 20,000 samples)
//   random     rastrigin    20,000   85
//
// CMA-ES figures match the published ones (about 1,500 / 6,000 / 6,500 evaluations to 1e-8 on
// sphere / ellipsoid / Rosenbrock in 10-D; IPOP solves Rastrigin with a population of
// 80-160). Constriction PSO (lbest-2 ring, 40 particles) converges linearly on convex
// quadratics but slows down in Rosenbrock's valley and stays in one of Rastrigin's local minima
// (3-5 at 1e5 evaluations, as pagmo's pso_gen with the same settings). A value reaches a target
// when it is <= the target; each run stops at the stricter of its two targets.
#include "core/optim/run.h"
#include "optim_test_util.h"

#include <QtTest>

using namespace optim_test;

class TestQuality : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void reachesTargets_data() {
        QTest::addColumn<QString>("algorithm");
        QTest::addColumn<QString>("function");
        QTest::addColumn<qint64>("budget");
        QTest::addColumn<double>("everySeed");
        QTest::addColumn<double>("median");
        auto row = [](const char* a, const char* f, qint64 budget, double every, double median) {
            QTest::newRow(qPrintable(QStringLiteral("%1 %2").arg(a, f)))
                << QString(a) << QString(f) << budget << every << median;
        };
        row("cmaes", "sphere", 3000, 1e-8, 1e-8);
        row("cmaes", "ellipsoid", 10000, 1e-8, 1e-8);
        row("cmaes", "rosenbrock", 20000, 1e-8, 1e-8);
        row("cmaes", "rastrigin", 200000, 1e-8, 1e-8);
        row("pso", "sphere", 20000, 1e-8, 1e-8);
        row("pso", "ellipsoid", 30000, 1e-8, 1e-8);
        row("pso", "rosenbrock", 100000, 5.0, 1.0);
        row("pso", "rastrigin", 100000, 6.0, 5.0);
        row("powell", "sphere", 1000, 1e-8, 1e-8);
        row("powell", "ellipsoid", 1000, 1e-8, 1e-8);
        row("powell", "rosenbrock", 20000, 1e-8, 1e-8);
        row("powell", "rastrigin", 100000, 5.0, 5.0);
        row("random", "sphere", 20000, 20.0, 20.0);
        row("random", "rastrigin", 20000, 85.0, 85.0);
    }

    void reachesTargets() {
        QFETCH(QString, algorithm);
        QFETCH(QString, function);
        QFETCH(qint64, budget);
        QFETCH(double, everySeed);
        QFETCH(double, median);
        TestFunction f = TestFunction::byName(function, 10);
        std::vector<double> bests;
        QString report;
        for (quint64 seed = 1; seed <= 10; ++seed) {
            // stop at the stricter target: the evaluations are what it takes to get there
            const double target = std::min(everySeed, median);
            auto o =
                make(algorithm, f, seed, budget, {{"target", QString::number(target, 'g', 17)}});
            SerialEvaluator evaluator(f);
            const RunResult r = runOptimization(*o, evaluator);
            bests.push_back(r.bestValue);
            report += QStringLiteral(" %1@%2").arg(r.bestValue, 0, 'g', 3).arg(r.evaluations);
        }
        std::vector<double> sorted = bests;
        std::sort(sorted.begin(), sorted.end());
        const double med = 0.5 * (sorted[4] + sorted[5]);
        qInfo("%s %s:%s", qPrintable(algorithm), qPrintable(function), qPrintable(report));
        QVERIFY2(sorted.back() <= everySeed,
                 qPrintable(QStringLiteral("worst %1 >%2").arg(sorted.back()).arg(report)));
        QVERIFY2(med <= median, qPrintable(QStringLiteral("median %1 >%2").arg(med).arg(report)));
    }
};

QTEST_GUILESS_MAIN(TestQuality)
#include "test_quality.moc"
