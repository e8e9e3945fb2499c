// Checkpoints: for every algorithm, 10 iterations in one go and 5 + save + load + 5 give
// identical logs, also when saved in the middle of a batch; damaged files are rejected.
#include "core/optim/checkpoint.h"
#include "core/util/error.h"
#include "optim_test_util.h"

#include <QTemporaryDir>
#include <QtTest>

using namespace optim_test;
using roombots::Error;

namespace {

// a budget large enough that max_iterations ends each run
SettingsMap tenIterations() {
    return {{"max_iterations", "10"}};
}

}  // namespace

class TestCheckpoint : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void perAlgorithm_data() {
        QTest::addColumn<QString>("algorithm");
        QTest::addColumn<QString>("function");
        for (const QString& a : algorithmNames()) {
            QTest::newRow(qPrintable(a + " rosenbrock")) << a << "rosenbrock";
            QTest::newRow(qPrintable(a + " rastrigin")) << a << "rastrigin";
        }
    }

    void resumeContinuesExactly_data() { perAlgorithm_data(); }
    void resumeContinuesExactly() {
        QFETCH(QString, algorithm);
        QFETCH(QString, function);
        TestFunction f = TestFunction::byName(function, 6);
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("run.checkpoint"));
        // in one go
        auto whole = make(algorithm, f, 11, 100000, tenIterations());
        drive(*whole, f);
        QCOMPARE(whole->iteration(), qint64(10));
        // 5, save, load into a new object, 5 more
        auto first = make(algorithm, f, 11, 100000, tenIterations());
        drive(*first, f, Order::AsAsked, 5);
        QCOMPARE(first->iteration(), qint64(5));
        saveCheckpoint(*first, path);
        // at an iteration boundary, a loaded checkpoint saves to the same bytes
        const QByteArray bytes = serializeOptimizer(*first);
        QCOMPARE(serializeOptimizer(*deserializeOptimizer(bytes)), bytes);
        first.reset();
        std::unique_ptr<Optimizer> resumed = loadCheckpoint(path);
        QCOMPARE(resumed->algorithm(), algorithm);
        QCOMPARE(resumed->iteration(), qint64(5));
        drive(*resumed, f);
        QCOMPARE(firstDifference(whole->log(), resumed->log()), -1);
        QCOMPARE(resumed->evaluations(), whole->evaluations());
        QCOMPARE(resumed->bestParameters(), whole->bestParameters());
    }

    void resumeInTheMiddleOfABatch_data() { perAlgorithm_data(); }
    void resumeInTheMiddleOfABatch() {
        // saved with some results told and some candidates handed out but not told
        QFETCH(QString, algorithm);
        QFETCH(QString, function);
        TestFunction f = TestFunction::byName(function, 6);
        auto whole = make(algorithm, f, 3, 100000, tenIterations());
        drive(*whole, f);

        auto first = make(algorithm, f, 3, 100000, tenIterations());
        drive(*first, f, Order::AsAsked, 4);
        const std::vector<Candidate> batch = first->ask();
        const size_t half = (batch.size() + 1) / 2;
        for (size_t i = 0; i < half && batch.size() > 1; ++i)
            first->tell(batch[i].id, f.evaluate(batch[i].x));
        const QByteArray bytes = serializeOptimizer(*first);
        std::unique_ptr<Optimizer> resumed = deserializeOptimizer(bytes);
        const std::vector<Candidate> untold = first->pending();
        QCOMPARE(resumed->pending().size(), untold.size());
        // a result may come back before the candidate is asked again (a worker that kept going)
        const size_t early = untold.size() > 1 ? 1 : 0;
        if (early)
            QVERIFY(resumed->tell(untold.back().id, f.evaluate(untold.back().x)));
        // the other untold candidates come again, with their ids and points
        const std::vector<Candidate> again = resumed->ask();
        QCOMPARE(again.size(), untold.size() - early);
        for (size_t i = 0; i < again.size(); ++i) {
            QCOMPARE(again[i].id, untold[i].id);
            QCOMPARE(again[i].x, untold[i].x);
        }
        for (const Candidate& c : again)
            resumed->tell(c.id, f.evaluate(c.x));
        drive(*resumed, f);
        QCOMPARE(firstDifference(whole->log(), resumed->log()), -1);
    }

    void damagedCheckpointsAreRejected() {
        TestFunction f(TestFunctionKind::Sphere, 3);
        auto o = make(QStringLiteral("pso"), f, 1, 1000);
        drive(*o, f, Order::AsAsked, 2);
        const QByteArray good = serializeOptimizer(*o);
        auto message = [](const QByteArray& bytes) {
            try {
                deserializeOptimizer(bytes);
            } catch (const Error& e) {
                return e.message();
            }
            return QString();
        };
        QCOMPARE(message(good), QString());
        // truncated anywhere
        for (int n : {0, 3, 8, 20, good.size() / 2, good.size() - 1})
            QVERIFY2(!message(good.left(n)).isEmpty(), qPrintable(QString::number(n)));
        QVERIFY(message(good.left(good.size() - 1)).contains("truncated"));
        // a flipped byte in the payload
        QByteArray corrupt = good;
        corrupt[good.size() / 2] = static_cast<char>(corrupt[good.size() / 2] ^ 0x40);
        QVERIFY(message(corrupt).contains("corrupt"));
        // another format version
        QByteArray version = good;
        version[7] = static_cast<char>(kCheckpointVersion + 1);
        QVERIFY2(message(version).contains(
                     QStringLiteral("version %1 is not supported").arg(kCheckpointVersion + 1)),
                 qPrintable(message(version)));
        // not a checkpoint at all
        QVERIFY(message(QByteArray("<roombot_config/>")).contains("not an optimizer checkpoint"));
    }

    void fileErrorsNameTheFile() {
        QTemporaryDir dir;
        const QString missing = dir.filePath(QStringLiteral("missing.checkpoint"));
        try {
            loadCheckpoint(missing);
            QFAIL("no error");
        } catch (const Error& e) {
            QVERIFY(e.message().startsWith(missing));
        }
        TestFunction f(TestFunctionKind::Sphere, 2);
        auto o = make(QStringLiteral("random"), f, 1, 100);
        QVERIFY_EXCEPTION_THROWN(saveCheckpoint(*o, dir.filePath(QStringLiteral("no/such/dir/x"))),
                                 Error);
        // an atomic write leaves no temporary file behind
        saveCheckpoint(*o, dir.filePath(QStringLiteral("a.checkpoint")));
        QCOMPARE(QDir(dir.path()).entryList(QDir::Files), QStringList{"a.checkpoint"});
    }

    void loadRejectsAnotherOptimizer() {
        // Optimizer::load checks that algorithm, settings, space and seed match
        TestFunction f(TestFunctionKind::Sphere, 3);
        auto a = make(QStringLiteral("cmaes"), f, 1, 1000);
        auto b = make(QStringLiteral("cmaes"), f, 2, 1000);
        QByteArray bytes;
        {
            QDataStream out(&bytes, QIODevice::WriteOnly);
            a->save(out);
        }
        QDataStream in(bytes);
        b->load(in);
        QCOMPARE(in.status(), QDataStream::ReadCorruptData);
        QCOMPARE(b->seed(), quint64(2));
    }
};

QTEST_GUILESS_MAIN(TestCheckpoint)
#include "test_checkpoint.moc"
