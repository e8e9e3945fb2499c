// Evaluation back-ends and the driver: every candidate gets its result, exceptions and NaN
// become failed evaluations, calculators that are not thread-safe are never run concurrently,
// cancel stops a run, a paused run asks for nothing and then goes on to the same result,
// callbacks and checkpoints come once per iteration.
#include "core/optim/checkpoint.h"
#include "core/optim/run.h"
#include "core/optim/thread_pool_evaluator.h"
#include "optim_test_util.h"

#include <QTemporaryDir>
#include <QtTest>
#include <atomic>
#include <chrono>
#include <set>
#include <stdexcept>
#include <thread>

using namespace optim_test;

namespace {

std::vector<Candidate> candidates(int n) {
    std::vector<Candidate> out;
    for (int i = 0; i < n; ++i)
        out.push_back({quint64(100 + i), Eigen::VectorXd::Constant(2, i)});
    return out;
}

// fails on x[0] == 3 (exception) and x[0] == 4 (NaN), otherwise returns x[0]
class Picky : public OFCalculator {
public:
    Evaluation evaluate(const Eigen::VectorXd& x) override {
        if (x[0] == 3.0)
            throw std::runtime_error("servo model exploded");
        if (x[0] == 4.0)
            return Evaluation::success(std::nan(""));
        return Evaluation::success(x[0]);
    }
    bool threadSafe() const override { return true; }
};

// not thread-safe: counts how many calls overlap
class Exclusive : public OFCalculator {
public:
    explicit Exclusive(bool cloneable) : cloneable_(cloneable) {}
    Evaluation evaluate(const Eigen::VectorXd& x) override {
        const int now = ++running_;
        int seen = maxRunning_.load();
        while (now > seen && !maxRunning_.compare_exchange_weak(seen, now)) {
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        --running_;
        return Evaluation::success(x.sum());
    }
    std::unique_ptr<OFCalculator> clone() const override {
        return cloneable_ ? std::make_unique<Exclusive>(true) : nullptr;
    }
    int maxRunning() const { return maxRunning_; }

private:
    bool cloneable_;
    std::atomic<int> running_{0};
    std::atomic<int> maxRunning_{0};
};

std::vector<EvaluationResult> collectAll(Evaluator& e) {
    std::vector<EvaluationResult> all;
    while (e.outstanding() > 0)
        for (const EvaluationResult& r : e.collect(1000))
            all.push_back(r);
    return all;
}

// an evaluator that counts the candidates submitted to another
class Counting : public Evaluator {
public:
    explicit Counting(Evaluator& inner) : inner_(inner) {}
    void submit(const std::vector<Candidate>& c) override {
        submitted += static_cast<int>(c.size());
        inner_.submit(c);
    }
    std::vector<EvaluationResult> collect(int timeoutMs) override {
        return inner_.collect(timeoutMs);
    }
    int outstanding() const override { return inner_.outstanding(); }
    int cancel() override { return inner_.cancel(); }
    int submitted = 0;

private:
    Evaluator& inner_;
};

}  // namespace

class TestEvaluators : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void everyCandidateGetsItsResult() {
        Picky f;
        SerialEvaluator serial(f);
        ThreadPoolEvaluator pool(f, 3);
        for (Evaluator* e : std::vector<Evaluator*>{&serial, &pool}) {
            e->submit(candidates(20));
            QCOMPARE(e->outstanding(), 20);
            const std::vector<EvaluationResult> results = collectAll(*e);
            QCOMPARE(results.size(), size_t(20));
            std::set<quint64> ids;
            for (const EvaluationResult& r : results) {
                ids.insert(r.id);
                const int i = static_cast<int>(r.id - 100);
                if (i == 3) {
                    QVERIFY(!r.evaluation.ok);
                    QCOMPARE(r.evaluation.error, QStringLiteral("servo model exploded"));
                } else if (i == 4) {
                    QVERIFY(!r.evaluation.ok);
                    QVERIFY(r.evaluation.error.contains(QStringLiteral("NaN")));
                } else {
                    QVERIFY(r.evaluation.ok);
                    QCOMPARE(r.evaluation.value, double(i));
                }
            }
            QCOMPARE(ids.size(), size_t(20));
            QVERIFY(e->collect(0).empty());
        }
    }

    void notThreadSafeCalculatorsAreNotShared() {
        // cloneable: one clone per thread, the original is not called
        Exclusive cloneable(true);
        {
            ThreadPoolEvaluator pool(cloneable, 4);
            pool.submit(candidates(16));
            QCOMPARE(collectAll(pool).size(), size_t(16));
        }
        QCOMPARE(cloneable.maxRunning(), 0);
        // not cloneable: calls are serialized
        Exclusive single(false);
        ThreadPoolEvaluator pool(single, 4);
        pool.submit(candidates(16));
        QCOMPARE(collectAll(pool).size(), size_t(16));
        QCOMPARE(single.maxRunning(), 1);
    }

    void cancelDropsQueuedWork() {
        Exclusive slow(false);
        ThreadPoolEvaluator pool(slow, 2);
        pool.submit(candidates(200));
        const int dropped = pool.cancel();
        QVERIFY(dropped > 150);
        QCOMPARE(static_cast<int>(collectAll(pool).size()), 200 - dropped);
        QCOMPARE(pool.outstanding(), 0);
    }

    void defaultThreadCountIsTheCoreCount() {
        Picky f;
        ThreadPoolEvaluator pool(f);
        QCOMPARE(pool.threadCount(),
                 std::max(1, static_cast<int>(std::thread::hardware_concurrency())));
    }

    void driverReportsEachIterationAndCheckpoints() {
        TestFunction f(TestFunctionKind::Sphere, 4);
        auto o = make(QStringLiteral("cmaes"), f, 1, 400);
        ThreadPoolEvaluator pool(f, 2);
        QTemporaryDir dir;
        RunOptions options;
        options.checkpointPath = dir.filePath(QStringLiteral("c.checkpoint"));
        std::vector<LogRow> rows;
        int results = 0;
        RunCallbacks callbacks;
        callbacks.onIteration = [&](const LogRow& row) {
            rows.push_back(row);
            // the checkpoint on disk is already this iteration's
            QCOMPARE(loadCheckpoint(options.checkpointPath)->iteration(), row.iteration);
        };
        callbacks.onResult = [&](const EvaluationResult&) { ++results; };
        const RunResult r = runOptimization(*o, pool, callbacks, options);
        QVERIFY(!r.cancelled);
        QCOMPARE(r.stopReason, QStringLiteral("budget"));
        QCOMPARE(r.evaluations, qint64(400));
        QCOMPARE(results, 400);
        QCOMPARE(firstDifference(rows, o->log()), -1);
        QCOMPARE(r.bestValue, o->bestValue());
    }

    void cancelStopsTheRun() {
        TestFunction f(TestFunctionKind::Sphere, 4);
        auto o = make(QStringLiteral("pso"), f, 1, 100000);
        ThreadPoolEvaluator pool(f, 2);
        std::atomic<bool> cancel{false};
        RunCallbacks callbacks;
        callbacks.onIteration = [&](const LogRow& row) {
            if (row.iteration == 3)
                cancel = true;
        };
        callbacks.cancelRequested = [&] { return cancel.load(); };
        const RunResult r = runOptimization(*o, pool, callbacks);
        QVERIFY(r.cancelled);
        QCOMPARE(r.stopReason, QStringLiteral("cancelled"));
        QCOMPARE(o->iteration(), qint64(3));
        QCOMPARE(pool.outstanding(), 0);
        // the optimizer can go on later from where it stopped
        QVERIFY(!o->finished());
    }

    // paused mid-batch: the batch completes, nothing new is asked for while paused, and the
    // run then goes on to exactly the log of a run that never paused
    void pausedRunGoesOnToTheSameResult() {
        TestFunction f(TestFunctionKind::Sphere, 4);
        auto reference = make(QStringLiteral("pso"), f, 7, 300);
        ThreadPoolEvaluator refPool(f, 2);
        runOptimization(*reference, refPool);

        auto o = make(QStringLiteral("pso"), f, 7, 300);
        ThreadPoolEvaluator pool(f, 2);
        Counting counting(pool);
        RunOptions options;
        options.pollIntervalMs = 2;
        int results = 0, pauses = 0, waits = 0, submittedAtPause = -1;
        bool paused = false, askedWhilePaused = false;
        RunCallbacks callbacks;
        callbacks.onResult = [&](const EvaluationResult&) {
            // twice, in the middle of a batch
            if (++results == 25 || results == 143)
                paused = true;
        };
        callbacks.pauseRequested = [&] {
            if (paused && submittedAtPause >= 0) {
                // nothing handed out while paused; resume after a few polls
                askedWhilePaused = askedWhilePaused || counting.submitted != submittedAtPause;
                if (++waits % 20 == 0) {
                    paused = false;
                    submittedAtPause = -1;
                }
            }
            return paused;
        };
        callbacks.onPaused = [&] {
            ++pauses;
            // the batch in progress is told, and its iteration reported
            QCOMPARE(pool.outstanding(), 0);
            QVERIFY(o->pending().empty());
            QCOMPARE(static_cast<int>(o->evaluations()), results);
            submittedAtPause = counting.submitted;
        };
        const RunResult r = runOptimization(*o, counting, callbacks, options);
        QVERIFY(!r.cancelled);
        QCOMPARE(pauses, 2);
        QCOMPARE(waits, 40);
        QVERIFY(!askedWhilePaused);
        QCOMPARE(firstDifference(o->log(), reference->log()), -1);
        QCOMPARE(r.bestValue, reference->bestValue());
        QCOMPARE(r.evaluations, reference->evaluations());
    }

    void cancelEndsAPausedRun() {
        TestFunction f(TestFunctionKind::Sphere, 4);
        auto o = make(QStringLiteral("pso"), f, 1, 100000);
        ThreadPoolEvaluator pool(f, 2);
        bool paused = false, cancel = false;
        RunOptions options;
        options.pollIntervalMs = 2;
        RunCallbacks callbacks;
        callbacks.onIteration = [&](const LogRow& row) { paused = row.iteration == 2; };
        callbacks.pauseRequested = [&] { return paused; };
        callbacks.onPaused = [&] { cancel = true; };
        callbacks.cancelRequested = [&] { return cancel; };
        const RunResult r = runOptimization(*o, pool, callbacks, options);
        QVERIFY(r.cancelled);
        QCOMPARE(o->iteration(), qint64(2));
        QCOMPARE(pool.outstanding(), 0);
    }
};

QTEST_GUILESS_MAIN(TestEvaluators)
#include "test_evaluators.moc"
