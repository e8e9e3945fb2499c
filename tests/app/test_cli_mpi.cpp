// `mpirun -n N roombots optimize ... --mpi` as a user runs it on one machine: the result equals
// the local run for any N (test functions and a gait), ranks that disagree or fail to start
// end the job with a message, and a job whose rank (or mpirun) is killed mid-run continues
// from its checkpoint with --resume to the result of the uninterrupted run. Without MPI in the
// build, --mpi says so and the MPI tests are skipped.
#include <signal.h>
#include <QDir>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QtTest>

namespace {

constexpr int kSafetyMs = 120000;  // a safety net, never a timed assertion

struct Run {
    int exitCode = -1;
    bool crashed = false;
    QByteArray out;
    QString err;
};

// Open MPI on a CI container: as root, more ranks than cores, shared memory without the
// ptrace-based single copy, no binding (other jobs share the cores)
QProcessEnvironment mpiEnvironment() {
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert(QStringLiteral("OMPI_ALLOW_RUN_AS_ROOT"), QStringLiteral("1"));
    env.insert(QStringLiteral("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM"), QStringLiteral("1"));
    env.insert(QStringLiteral("OMPI_MCA_btl"), QStringLiteral("self,vader"));
    env.insert(QStringLiteral("OMPI_MCA_btl_vader_single_copy_mechanism"), QStringLiteral("none"));
    env.insert(QStringLiteral("OMPI_MCA_hwloc_base_binding_policy"), QStringLiteral("none"));
    env.insert(QStringLiteral("OMPI_MCA_rmaps_base_oversubscribe"), QStringLiteral("1"));
    return env;
}

Run finish(QProcess& p) {
    Run r;
    if (!p.waitForFinished(kSafetyMs)) {
        p.kill();
        p.waitForFinished(kSafetyMs);
    }
    r.exitCode = p.exitCode();
    r.crashed = p.exitStatus() != QProcess::NormalExit;
    r.out = p.readAllStandardOutput();
    r.err = QString::fromUtf8(p.readAllStandardError());
    return r;
}

Run run(const QString& program, const QStringList& args) {
    QProcess p;
    p.setProcessEnvironment(mpiEnvironment());
    p.start(program, args);
    return finish(p);
}

Run optimizeLocally(const QStringList& args) {
    return run(QStringLiteral(ROOMBOTS_CLI), QStringList{QStringLiteral("optimize")} + args);
}

// the helpers of the MPI cases
#ifdef ROOMBOTS_HAVE_MPI

const QString kMpirun = QStringLiteral(ROOMBOTS_MPIEXEC);

// mpirun's arguments for N ranks of roombots optimize ARGS --mpi
QStringList mpirunArgs(int ranks, const QStringList& args) {
    return QStringList{QStringLiteral("--oversubscribe"), QStringLiteral("-n"),
                       QString::number(ranks), QStringLiteral(ROOMBOTS_CLI),
                       QStringLiteral("optimize")} +
           args + QStringList{QStringLiteral("--mpi")};
}

// the JSON result without the wall time
QJsonObject resultOf(const QByteArray& out) {
    QJsonObject o = QJsonDocument::fromJson(out).object();
    o.remove(QStringLiteral("wall_time"));
    return o;
}

// configs/quadruped.xml simulating 2 s instead of 30, written into dir as name
QString shortQuadruped(const QString& dir, const QString& name = QStringLiteral("quadruped.xml"),
                       const QByteArray& duration = "2") {
    QFile in(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml"));
    in.open(QIODevice::ReadOnly);
    QByteArray text = in.readAll();
    const int at = text.indexOf("duration=\"");
    const int end = text.indexOf('"', at + 10);
    text.replace(at, end - at + 1, "duration=\"" + duration + "\"");
    const QString path = QDir(dir).filePath(name);
    QFile out(path);
    out.open(QIODevice::WriteOnly);
    out.write(text);
    return path;
}

// the gait runs of the tests: a small swarm, a few iterations
QStringList gaitArgs(const QString& config, int iterations) {
    return {config,
            QStringLiteral("--set"),
            QStringLiteral("swarm_size=6"),
            QStringLiteral("--iterations"),
            QString::number(iterations),
            QStringLiteral("--seed"),
            QStringLiteral("5"),
            QStringLiteral("--json")};
}

// the direct children of pid (mpirun's ranks on this machine), by their rank
QMap<int, qint64> ranksOf(qint64 pid) {
    QMap<int, qint64> ranks;
    for (const QString& entry : QDir(QStringLiteral("/proc")).entryList(QDir::Dirs)) {
        bool isPid = false;
        const qint64 child = entry.toLongLong(&isPid);
        if (!isPid)
            continue;
        QFile stat(QStringLiteral("/proc/%1/stat").arg(child));
        if (!stat.open(QIODevice::ReadOnly))
            continue;
        // pid (comm) state ppid ...
        const QByteArray text = stat.readAll();
        const QList<QByteArray> fields = text.mid(text.lastIndexOf(')') + 2).split(' ');
        if (fields.size() < 2 || fields[1].toLongLong() != pid)
            continue;
        QFile environ(QStringLiteral("/proc/%1/environ").arg(child));
        if (!environ.open(QIODevice::ReadOnly))
            continue;
        for (const QByteArray& variable : environ.readAll().split('\0'))
            if (variable.startsWith("OMPI_COMM_WORLD_RANK="))
                ranks[variable.mid(21).toInt()] = child;
    }
    return ranks;
}

// whether process pid is gone (or a zombie nobody reaped yet)
bool gone(qint64 pid) {
    QFile stat(QStringLiteral("/proc/%1/stat").arg(pid));
    if (!stat.open(QIODevice::ReadOnly))
        return true;
    const QByteArray text = stat.readAll();
    return text.mid(text.lastIndexOf(')') + 2, 1) == "Z";
}

#endif  // ROOMBOTS_HAVE_MPI

}  // namespace

class TestCliMpi : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void helpListsMpi() {
        const Run r = optimizeLocally({QStringLiteral("--help")});
        QCOMPARE(r.exitCode, 0);
        const QString help = QString::fromUtf8(r.out).simplified();  // whatever the wrapping
        QVERIFY(help.contains(QStringLiteral("--mpi")));
        QVERIFY(help.contains(QStringLiteral("mpirun -n N")));
        // what a dead rank means
        QVERIFY(help.contains(QStringLiteral("A rank that dies ends the whole job")));
    }

    void withoutMpiInTheBuild() {
#ifdef ROOMBOTS_HAVE_MPI
        QSKIP("this build has MPI");
#else
        const Run r = optimizeLocally({"--function", "sphere", "--budget", "100", "--mpi"});
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains(QStringLiteral(
                     "this build has no MPI support (install libopenmpi-dev and rebuild)")),
                 qPrintable(r.err));
        QVERIFY(r.out.isEmpty());
#endif
    }

    void functionGivesTheLocalResult_data() {
        QTest::addColumn<int>("ranks");
        QTest::addColumn<QStringList>("extra");
        QTest::newRow("1 rank") << 1 << QStringList{};
        QTest::newRow("2 ranks") << 2 << QStringList{};
        QTest::newRow("3 ranks") << 3 << QStringList{};
        QTest::newRow("3 ranks, 2 threads each") << 3 << QStringList{"--threads", "2"};
    }

    void functionGivesTheLocalResult() {
#ifndef ROOMBOTS_HAVE_MPI
        QSKIP("this build has no MPI support");
#else
        QFETCH(int, ranks);
        QFETCH(QStringList, extra);
        for (const char* algorithm : {"cmaes", "powell"}) {
            const QStringList args{"--function", "rosenbrock", "--dimension", "5",
                                   "--budget",   "1000",       "--algorithm", algorithm,
                                   "--seed",     "4",          "--json"};
            const Run local = optimizeLocally(args + QStringList{"--threads", "1"});
            QCOMPARE(local.exitCode, 0);
            const Run mpi = run(kMpirun, mpirunArgs(ranks, args + extra));
            QVERIFY2(mpi.exitCode == 0 && !mpi.crashed, qPrintable(mpi.err));
            QCOMPARE(resultOf(mpi.out), resultOf(local.out));
            QCOMPARE(resultOf(mpi.out).value("evaluations").toInt(), 1000);
            // rank 0 says how the job is laid out, then the usual progress
            QVERIFY2(mpi.err.contains(QStringLiteral("MPI job of %1 rank").arg(ranks)),
                     qPrintable(mpi.err));
            QVERIFY(mpi.err.contains(QStringLiteral("iteration ")));
        }
#endif
    }

    void gaitGivesTheLocalResult() {
#ifndef ROOMBOTS_HAVE_MPI
        QSKIP("this build has no MPI support");
#else
        QTemporaryDir dir;
        const QString config = shortQuadruped(dir.path());
        const Run local = optimizeLocally(gaitArgs(config, 3) + QStringList{"--threads", "1"});
        QCOMPARE(local.exitCode, 0);
        QCOMPARE(resultOf(local.out).value("evaluations").toInt(), 18);
        const QString best = dir.filePath(QStringLiteral("best.xml"));
        const QString log = dir.filePath(QStringLiteral("run.csv"));
        const Run mpi =
            run(kMpirun,
                mpirunArgs(3, gaitArgs(config, 3) + QStringList{"--output", best, "--log", log}));
        QVERIFY2(mpi.exitCode == 0 && !mpi.crashed, qPrintable(mpi.err));
        QCOMPARE(resultOf(mpi.out), resultOf(local.out));
        QVERIFY(mpi.err.contains(QStringLiteral("ranks 1-2 evaluate")));
        QVERIFY(mpi.err.contains(QStringLiteral("iteration 3 ")));
        // rank 0 alone writes the files
        QVERIFY(QFile::exists(best));
        QFile f(log);
        QVERIFY(f.open(QIODevice::ReadOnly));
        QCOMPARE(f.readAll().trimmed().split('\n').size(), 1 + 3);
        QVERIFY(!mpi.err.contains(QStringLiteral("rank 1:")));
#endif
    }

    // in MuJoCo: every rank simulates in the engine the command line names
    void mujocoGaitGivesTheLocalResult() {
#ifndef ROOMBOTS_HAVE_MPI
        QSKIP("this build has no MPI support");
#else
        QTemporaryDir dir;
        const QString config = shortQuadruped(dir.path());
        const QStringList engine{"--engine", "mujoco"};
        const Run local =
            optimizeLocally(gaitArgs(config, 2) + engine + QStringList{"--threads", "1"});
        QCOMPARE(local.exitCode, 0);
        const Run ode = optimizeLocally(gaitArgs(config, 2) + QStringList{"--threads", "1"});
        QVERIFY(resultOf(local.out).value("best_objective") !=
                resultOf(ode.out).value("best_objective"));
        const Run mpi = run(kMpirun, mpirunArgs(2, gaitArgs(config, 2) + engine));
        QVERIFY2(mpi.exitCode == 0 && !mpi.crashed, qPrintable(mpi.err));
        QCOMPARE(resultOf(mpi.out), resultOf(local.out));
#endif
    }

    // roombots learn --mpi: every rank makes the robot ready, the others evaluate; the gait
    // learned locally
    void learnGivesTheLocalGait() {
#ifndef ROOMBOTS_HAVE_MPI
        QSKIP("this build has no MPI support");
#else
        QTemporaryDir dir;
        const QStringList args{QStringLiteral(ROOMBOTS_CONFIGS_DIR "/single.xml"),
                               "--budget",
                               "12",
                               "--duration",
                               "2",
                               "--json"};
        const Run local = run(QStringLiteral(ROOMBOTS_CLI),
                              QStringList{"learn"} + args +
                                  QStringList{"--threads", "1", "-o", dir.filePath("a.xml")});
        QCOMPARE(local.exitCode, 0);
        const Run mpi =
            run(kMpirun, QStringList{"--oversubscribe", "-n", "2", ROOMBOTS_CLI, "learn"} + args +
                             QStringList{"-o", dir.filePath("b.xml"), "--mpi"});
        QVERIFY2(mpi.exitCode == 0 && !mpi.crashed, qPrintable(mpi.err));
        QJsonObject a = resultOf(local.out), b = resultOf(mpi.out);
        a.remove(QStringLiteral("output"));
        b.remove(QStringLiteral("output"));
        QCOMPARE(b, a);
        QVERIFY(mpi.err.contains(QStringLiteral("MPI job of 2 ranks")));
        QVERIFY(QFile::exists(dir.filePath("b.xml")));
#endif
    }

    // a rank killed mid-run ends the job (Open MPI aborts it); so does killing mpirun. The
    // checkpoint of rank 0 survives and --resume reaches the uninterrupted result.
    void killedJobResumesFromItsCheckpoint_data() {
        QTest::addColumn<QString>("victim");
        QTest::newRow("worker rank") << "worker";
        QTest::newRow("rank 0") << "rank 0";
        QTest::newRow("mpirun") << "mpirun";
    }

    void killedJobResumesFromItsCheckpoint() {
#ifndef ROOMBOTS_HAVE_MPI
        QSKIP("this build has no MPI support");
#else
        QFETCH(QString, victim);
        constexpr int kIterations = 12;
        QTemporaryDir dir;
        const QString config = shortQuadruped(dir.path());
        const QString checkpoint = dir.filePath(QStringLiteral("run.ckpt"));
        // the uninterrupted result, the same for every row but for the config's path
        static QJsonObject local;
        if (local.isEmpty()) {
            const Run r =
                optimizeLocally(gaitArgs(config, kIterations) + QStringList{"--threads", "1"});
            QCOMPARE(r.exitCode, 0);
            local = resultOf(r.out);
            QCOMPARE(local.value("iterations").toInt(), kIterations);
        }
        local[QStringLiteral("config")] = config;
        // the first job, killed after its first checkpoint
        QProcess job;
        job.setProcessEnvironment(mpiEnvironment());
        job.start(kMpirun, mpirunArgs(3, gaitArgs(config, kIterations) +
                                             QStringList{"--checkpoint", checkpoint}));
        QVERIFY(job.waitForStarted(kSafetyMs));
        QElapsedTimer t;
        t.start();
        QMap<int, qint64> ranks;
        while ((!QFile::exists(checkpoint) || ranks.size() < 3) && t.elapsed() < kSafetyMs &&
               job.state() == QProcess::Running) {
            job.waitForFinished(20);
            ranks = ranksOf(job.processId());
        }
        QVERIFY(QFile::exists(checkpoint));
        QCOMPARE(ranks.size(), 3);
        if (victim == QLatin1String("mpirun"))
            job.kill();
        else
            ::kill(static_cast<pid_t>(ranks.value(victim == QLatin1String("rank 0") ? 0 : 1)),
                   SIGKILL);
        const Run killed = finish(job);
        // not finished, and nothing that looks like a result
        QVERIFY(killed.crashed || killed.exitCode != 0);
        QVERIFY2(resultOf(killed.out).isEmpty(), killed.out.constData());
        if (victim != QLatin1String("mpirun"))
            QVERIFY2(killed.err.contains(QStringLiteral("exited on signal 9")),
                     qPrintable(killed.err));
        // no rank is left behind
        t.restart();
        for (qint64 pid : ranks)
            while (!gone(pid) && t.elapsed() < kSafetyMs)
                QTest::qWait(50);
        for (qint64 pid : ranks)
            QVERIFY2(gone(pid), qPrintable(QStringLiteral("rank process %1 still runs").arg(pid)));
        // the second job goes on from the checkpoint to the uninterrupted result
        const Run resumed =
            run(kMpirun,
                mpirunArgs(3, gaitArgs(config, kIterations) +
                                  QStringList{"--resume", checkpoint, "--checkpoint", checkpoint}));
        QVERIFY2(resumed.exitCode == 0 && !resumed.crashed, qPrintable(resumed.err));
        QCOMPARE(resultOf(resumed.out), local);
        QVERIFY(!resumed.err.contains(QRegularExpression(QStringLiteral("(^|\\n)iteration 1 "))));
#endif
    }

    void ranksThatDisagreeEndTheJob() {
#ifndef ROOMBOTS_HAVE_MPI
        QSKIP("this build has no MPI support");
#else
        // the same relative FILE names different files (or none) in the ranks' directories
        QTemporaryDir dir;
        QDir(dir.path()).mkdir(QStringLiteral("a"));
        QDir(dir.path()).mkdir(QStringLiteral("b"));
        QDir(dir.path()).mkdir(QStringLiteral("empty"));
        shortQuadruped(dir.filePath(QStringLiteral("a")), QStringLiteral("q.xml"), "2");
        shortQuadruped(dir.filePath(QStringLiteral("b")), QStringLiteral("q.xml"), "3");
        const QStringList rank =
            QStringList{QStringLiteral(ROOMBOTS_CLI), QStringLiteral("optimize")} +
            gaitArgs(QStringLiteral("q.xml"), 2) + QStringList{QStringLiteral("--mpi")};
        const auto mpmd = [&](const char* zero, const char* others) {
            return QStringList{"--oversubscribe", "-n", "1", "-wdir", dir.filePath(zero)} + rank +
                   QStringList{":", "-n", "2", "-wdir", dir.filePath(others)} + rank;
        };
        const Run differ = run(kMpirun, mpmd("a", "b"));
        QCOMPARE(differ.exitCode, 1);
        QVERIFY2(differ.err.contains(QStringLiteral("rank 1 read a different problem than rank 0")),
                 qPrintable(differ.err));
        QVERIFY(differ.err.contains(QStringLiteral("every rank must read the same FILE")));
        QVERIFY(differ.out.isEmpty());
        const Run missing = run(kMpirun, mpmd("a", "empty"));
        QCOMPARE(missing.exitCode, 1);
        QVERIFY2(missing.err.contains(QStringLiteral("rank 1 could not start")),
                 qPrintable(missing.err));
        QVERIFY(missing.err.contains(QStringLiteral("rank 2: q.xml")));
        QVERIFY(missing.out.isEmpty());
#endif
    }

    void errorsOnRankZeroStopTheWorkers() {
#ifndef ROOMBOTS_HAVE_MPI
        QSKIP("this build has no MPI support");
#else
        // after the ranks agreed: the workers are told to stop and the job ends
        const Run badCheckpoint =
            run(kMpirun, mpirunArgs(3, {"--function", "sphere", "--resume",
                                        "/nonexistent/run.checkpoint", "--json"}));
        QCOMPARE(badCheckpoint.exitCode, 2);
        QVERIFY2(badCheckpoint.err.contains(QStringLiteral("run.checkpoint: cannot open")),
                 qPrintable(badCheckpoint.err));
        QVERIFY(badCheckpoint.out.isEmpty());
        // a bad argument, said once rather than by every rank
        const Run badArgument = run(kMpirun, mpirunArgs(3, {"--function", "banana"}));
        QCOMPARE(badArgument.exitCode, 2);
        QCOMPARE(badArgument.err.count(QStringLiteral("got 'banana'")), 1);
#endif
    }
};

QTEST_GUILESS_MAIN(TestCliMpi)
#include "test_cli_mpi.moc"
