// Optimizer (ask/tell) behaviour common to all algorithms: determinism by seed, results told
// in any order or by any number of threads give the same run, the budget is exact, failures
// follow the penalty policy, stale results are ignored.
#include "core/optim/cmaes.h"
#include "core/optim/random_search.h"
#include "core/optim/run.h"
#include "core/optim/thread_pool_evaluator.h"
#include "core/util/error.h"
#include "optim_test_util.h"

#include <QtTest>
#include <cmath>
#include <stdexcept>

using namespace optim_test;

namespace {

// a sphere whose evaluation fails in a deterministic pattern: by exception, NaN or ok=false
class FlakySphere : public OFCalculator {
public:
    explicit FlakySphere(int dimension) : f_(TestFunctionKind::Sphere, dimension) {}
    Evaluation evaluate(const Eigen::VectorXd& x) override {
        // a pattern that depends on x only, so it is the same in every thread
        const int bucket = static_cast<int>(std::floor(std::abs(x[0]) * 1000.0)) % 10;
        if (bucket == 0)
            throw std::runtime_error("simulation diverged");
        if (bucket == 1)
            return Evaluation::success(std::numeric_limits<double>::quiet_NaN());
        if (bucket == 2)
            return Evaluation::failure(QStringLiteral("robot fell apart"));
        return Evaluation::success(f_.value(x));
    }
    bool threadSafe() const override { return true; }

private:
    TestFunction f_;
};

// a minimal algorithm that records the values it is given
class Probe : public Optimizer {
public:
    explicit Probe(const OptimizerSettings& common)
        : Optimizer(ParameterSpace::box(1, 0, 1), 1, common) {}
    QString algorithm() const override { return QStringLiteral("probe"); }
    SettingsMap algorithmSettings() const override { return {}; }
    std::vector<double> received;

protected:
    std::vector<Eigen::VectorXd> propose() override {
        return std::vector<Eigen::VectorXd>(4, Eigen::VectorXd::Constant(1, random().uniform()));
    }
    bool absorb(const std::vector<double>& values) override {
        received = values;
        return true;
    }
    void saveState(QDataStream&) const override {}
    void loadState(QDataStream&) override {}
};

}  // namespace

class TestOptimizer : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void perAlgorithm_data() {
        QTest::addColumn<QString>("algorithm");
        for (const QString& a : algorithmNames())
            QTest::newRow(qPrintable(a)) << a;
    }

    void sameSeedSameLog_data() { perAlgorithm_data(); }
    void sameSeedSameLog() {
        QFETCH(QString, algorithm);
        TestFunction f(TestFunctionKind::Rosenbrock, 5);
        auto a = make(algorithm, f, 17, 1500);
        auto b = make(algorithm, f, 17, 1500);
        auto c = make(algorithm, f, 18, 1500);
        drive(*a, f);
        drive(*b, f);
        drive(*c, f);
        QVERIFY(a->log().size() > 5);
        QCOMPARE(firstDifference(a->log(), b->log()), -1);
        QCOMPARE(a->bestValue(), b->bestValue());
        QVERIFY(firstDifference(a->log(), c->log()) != -1);
    }

    void toldInAnyOrderSameRun_data() { perAlgorithm_data(); }
    void toldInAnyOrderSameRun() {
        QFETCH(QString, algorithm);
        TestFunction f(TestFunctionKind::Rastrigin, 6);
        auto inOrder = make(algorithm, f, 5, 2000);
        auto reversed = make(algorithm, f, 5, 2000);
        auto shuffled = make(algorithm, f, 5, 2000);
        drive(*inOrder, f, Order::AsAsked);
        drive(*reversed, f, Order::Reversed);
        drive(*shuffled, f, Order::Shuffled);
        QCOMPARE(firstDifference(inOrder->log(), reversed->log()), -1);
        QCOMPARE(firstDifference(inOrder->log(), shuffled->log()), -1);
    }

    void oneThreadOrFourSameLog_data() { perAlgorithm_data(); }
    void oneThreadOrFourSameLog() {
        QFETCH(QString, algorithm);
        TestFunction f(TestFunctionKind::Ellipsoid, 8);
        auto serial = make(algorithm, f, 9, 3000);
        auto one = make(algorithm, f, 9, 3000);
        auto four = make(algorithm, f, 9, 3000);
        SerialEvaluator serialEvaluator(f);
        ThreadPoolEvaluator oneThread(f, 1);
        ThreadPoolEvaluator fourThreads(f, 4);
        QCOMPARE(fourThreads.threadCount(), 4);
        runOptimization(*serial, serialEvaluator);
        runOptimization(*one, oneThread);
        runOptimization(*four, fourThreads);
        QCOMPARE(four->evaluations(), qint64(3000));
        QCOMPARE(firstDifference(serial->log(), one->log()), -1);
        QCOMPARE(firstDifference(one->log(), four->log()), -1);
    }

    void budgetIsExact_data() { perAlgorithm_data(); }
    void budgetIsExact() {
        // 997 is no multiple of any batch size: the last batch is cut
        QFETCH(QString, algorithm);
        TestFunction f(TestFunctionKind::Sphere, 4);
        auto o = make(algorithm, f, 1, 997, {{"target", "-1"}});
        drive(*o, f);
        QVERIFY(o->finished());
        QCOMPARE(o->evaluations(), qint64(997));
        QCOMPARE(o->stopReason(), QStringLiteral("budget"));
        QCOMPARE(o->log().back().evaluations, qint64(997));
        QVERIFY(o->ask().empty());
    }

    void candidatesStayInBounds_data() { perAlgorithm_data(); }
    void candidatesStayInBounds() {
        // the optimum sits in a corner, so the algorithms push against the bounds
        QFETCH(QString, algorithm);
        const ParameterSpace space(
            {{"a", 2.0, 3.0, {}}, {"b", -10.0, -9.0, {}}, {"c", 0, 1e-3, {}}});
        FunctionCalculator f([](const Eigen::VectorXd& x) {
            return (x - Eigen::Vector3d(1.0, -11.0, 1.0)).squaredNorm();
        });
        auto o = makeOptimizer(algorithm, space, {{"max_evaluations", "1500"}}, 4);
        while (!o->finished()) {
            for (const Candidate& c : o->ask()) {
                QVERIFY((c.x.array() >= space.lower().array()).all());
                QVERIFY((c.x.array() <= space.upper().array()).all());
                o->tell(c.id, evaluateSafely(f, c.x));
            }
        }
        // (a random search only comes close)
        const double tolerance = algorithm == QLatin1String("random") ? 0.5 : 1e-3;
        QVERIFY((o->bestParameters() - Eigen::Vector3d(2.0, -10.0, 1e-3)).norm() < tolerance);
    }

    void failuresFollowThePenaltyPolicy_data() { perAlgorithm_data(); }
    void failuresFollowThePenaltyPolicy() {
        QFETCH(QString, algorithm);
        FlakySphere f(5);
        auto o = make(algorithm, TestFunction(TestFunctionKind::Sphere, 5), 2, 2000);
        auto again = make(algorithm, TestFunction(TestFunctionKind::Sphere, 5), 2, 2000);
        ThreadPoolEvaluator pool(f, 3);
        const RunResult r = runOptimization(*o, pool);
        SerialEvaluator serial(f);
        runOptimization(*again, serial);
        // the run finished, failures were counted and never became the best
        QCOMPARE(r.stopReason, QStringLiteral("budget"));
        qint64 failures = 0;
        for (const LogRow& row : o->log()) {
            failures += row.failures;
            QVERIFY(std::isfinite(row.best));
        }
        QVERIFY2(failures > 100, qPrintable(QString::number(failures)));
        QVERIFY(std::isfinite(o->bestValue()));
        QVERIFY(std::abs(f.evaluate(o->bestParameters()).value - o->bestValue()) < 1e-12);
        QCOMPARE(firstDifference(o->log(), again->log()), -1);
    }

    void automaticAndFixedPenalty() {
        // the values an algorithm receives for failed points
        for (const bool automatic : {true, false}) {
            OptimizerSettings common;
            common.penalty = automatic ? std::nan("") : 1234.0;
            Probe o(common);
            // first batch: nothing succeeded yet
            std::vector<Candidate> batch = o.ask();
            QCOMPARE(batch.size(), size_t(4));
            for (const Candidate& c : batch)
                o.tell(c.id, Evaluation::failure(QStringLiteral("no")));
            const double none = automatic ? 1e30 : 1234.0;
            QCOMPARE(o.received, (std::vector<double>{none, none, none, none}));
            QCOMPARE(o.log().back().failures, qint64(4));
            QVERIFY(std::isnan(o.log().back().mean));
            QVERIFY(std::isinf(o.bestValue()));
            // second batch, told out of order: 3, failure, 7, infinity (a failure too)
            batch = o.ask();
            o.tell(batch[3].id, Evaluation::success(std::numeric_limits<double>::infinity()));
            o.tell(batch[1].id, Evaluation::failure(QStringLiteral("no")));
            o.tell(batch[2].id, Evaluation::success(7.0));
            o.tell(batch[0].id, Evaluation::success(3.0));
            const double worst = automatic ? 7.0 + 7.0 : 1234.0;  // worst + max(1, |worst|)
            QCOMPARE(o.received, (std::vector<double>{3.0, worst, 7.0, worst}));
            const LogRow& row = o.log().back();
            QCOMPARE(row.failures, qint64(2));
            QCOMPARE(row.best, 3.0);
            QCOMPARE(row.mean, 5.0);
            QCOMPARE(row.spread, 2.0);
            QCOMPARE(row.bestX, batch[0].x);
            QCOMPARE(o.evaluations(), qint64(8));
        }
    }

    void staleAndUnknownResultsAreIgnored() {
        TestFunction f(TestFunctionKind::Sphere, 3);
        auto o = make(QStringLiteral("cmaes"), f, 1, 1000);
        const std::vector<Candidate> batch = o->ask();
        QVERIFY(o->ask().empty());  // all handed out: wait for tell()
        QCOMPARE(o->pending().size(), batch.size());
        QVERIFY(!o->tell(batch.back().id + 100, Evaluation::success(1.0)));
        QVERIFY(o->tell(batch[0].id, Evaluation::success(1.0)));
        QVERIFY(!o->tell(batch[0].id, Evaluation::success(0.0)));  // told twice
        QCOMPARE(o->pending().size(), batch.size() - 1);
        for (size_t i = 1; i < batch.size(); ++i)
            QVERIFY(o->tell(batch[i].id, Evaluation::success(2.0)));
        QCOMPARE(o->evaluations(), qint64(batch.size()));
        QVERIFY(!o->tell(batch[1].id, Evaluation::success(0.0)));  // from an older batch
        // ids never repeat
        const std::vector<Candidate> next = o->ask();
        QVERIFY(next.front().id > batch.back().id);
    }

    void stopsAtTargetAndIterations() {
        TestFunction f(TestFunctionKind::Sphere, 3);
        auto o = make(QStringLiteral("cmaes"), f, 1, 100000, {{"target", "1e-3"}});
        drive(*o, f);
        QCOMPARE(o->stopReason(), QStringLiteral("target"));
        QVERIFY(o->bestValue() <= 1e-3);
        auto p = make(QStringLiteral("pso"), f, 1, 100000, {{"max_iterations", "7"}});
        drive(*p, f);
        QCOMPARE(p->stopReason(), QStringLiteral("iterations"));
        QCOMPARE(p->iteration(), qint64(7));
        QCOMPARE(p->evaluations(), qint64(7 * 40));
    }

    void algorithmsOwnStops() {
        // without restarts, CMA-ES and Powell stop by themselves once converged
        TestFunction f(TestFunctionKind::Sphere, 3);
        auto c = make(QStringLiteral("cmaes"), f, 1, 100000, {{"restarts", "0"}});
        drive(*c, f);
        QVERIFY2(c->stopReason().startsWith(QStringLiteral("converged")),
                 qPrintable(c->stopReason()));
        QVERIFY(c->bestValue() < 1e-15);
        auto p = make(QStringLiteral("powell"), f, 1, 100000, {{"restart", "false"}});
        drive(*p, f);
        QCOMPARE(p->stopReason(), QStringLiteral("converged"));
        QVERIFY(p->evaluations() < 1000);
        QVERIFY(p->bestValue() < 1e-15);
    }

    void algorithmVariantsRun_data() {
        QTest::addColumn<QString>("algorithm");
        QTest::addColumn<QString>("name");
        QTest::addColumn<QString>("value");
        QTest::newRow("pso global") << "pso"
                                    << "topology"
                                    << "global";
        QTest::newRow("pso ring") << "pso"
                                  << "topology"
                                  << "ring";
        QTest::newRow("pso inertia") << "pso"
                                     << "variant"
                                     << "inertia";
        QTest::newRow("pso reflect") << "pso"
                                     << "boundary"
                                     << "reflect";
        QTest::newRow("pso random") << "pso"
                                    << "boundary"
                                    << "random";
        QTest::newRow("cmaes lambda 30") << "cmaes"
                                         << "population_size"
                                         << "30";
        QTest::newRow("random batch 1") << "random"
                                        << "batch_size"
                                        << "1";
    }

    void algorithmVariantsRun() {
        // every variant makes progress on a sphere
        QFETCH(QString, algorithm);
        QFETCH(QString, name);
        QFETCH(QString, value);
        TestFunction f(TestFunctionKind::Sphere, 5);
        auto o = make(algorithm, f, 3, 4000, {{name, value}});
        drive(*o, f);
        QVERIFY(o->finished());
        QVERIFY2(o->log().back().best < o->log().front().best, qPrintable(algorithm));
        QVERIFY(o->bestValue() < (algorithm == QLatin1String("random") ? 30.0 : 1e-2));
    }

    void powellAsksOnePointAtATime() {
        TestFunction f(TestFunctionKind::Rosenbrock, 4);
        auto o = make(QStringLiteral("powell"), f, 1, 300);
        while (!o->finished()) {
            const std::vector<Candidate> batch = o->ask();
            QCOMPARE(batch.size(), size_t(1));
            o->tell(batch[0].id, f.evaluate(batch[0].x));
        }
    }

    void cmaesRestartsGrowThePopulation() {
        TestFunction f(TestFunctionKind::Rastrigin, 4);
        auto o = make(QStringLiteral("cmaes"), f, 1, 20000, {{"target", "-1"}});
        drive(*o, f);
        const auto& cmaes = static_cast<const Cmaes&>(*o);
        QVERIFY(cmaes.restartCount() >= 1);
        QVERIFY(cmaes.populationSize() >= 2 * Cmaes::defaultPopulationSize(4));
    }
};

QTEST_GUILESS_MAIN(TestOptimizer)
#include "test_optimizer.moc"
