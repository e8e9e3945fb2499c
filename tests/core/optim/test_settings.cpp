// Settings: every algorithm builds from defaults and from text, invalid values and unknown
// names are rejected with a message naming the setting.
#include "core/optim/cmaes.h"
#include "core/optim/factory.h"
#include "core/optim/powell.h"
#include "core/optim/pso.h"
#include "core/optim/random_search.h"
#include "core/util/error.h"

#include <QtTest>

using namespace roombots::optim;
using roombots::Error;

namespace {

QString errorOf(const QString& algorithm, const SettingsMap& settings) {
    try {
        makeOptimizer(algorithm, ParameterSpace::box(3, -1, 1), settings, 1);
    } catch (const Error& e) {
        return e.message();
    }
    return QString();
}

}  // namespace

class TestSettings : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void defaultsBuildEveryAlgorithm() {
        for (const QString& algorithm : algorithmNames()) {
            // the full default map reads back into the same settings
            const SettingsMap defaults = defaultSettings(algorithm);
            auto optimizer = makeOptimizer(algorithm, ParameterSpace::box(4, 0, 1), defaults, 3);
            QCOMPARE(optimizer->algorithm(), algorithm);
            SettingsMap all = optimizer->settings().toMap();
            const SettingsMap own = optimizer->algorithmSettings();
            for (auto it = own.constBegin(); it != own.constEnd(); ++it)
                all[it.key()] = it.value();
            QCOMPARE(all, defaults);
        }
    }

    void publishedDefaults() {
        // Clerc-Kennedy constriction, SPSO-2011 topology, lambda = 4 + floor(3 ln n)
        const PsoSettings pso;
        QCOMPARE(pso.chi, 0.7298);
        QCOMPARE(pso.c1, 1.49618);
        QCOMPARE(pso.c2, 1.49618);
        QCOMPARE(Cmaes::defaultPopulationSize(10), 10);
        QCOMPARE(Cmaes::defaultPopulationSize(2), 6);
        QCOMPARE(Cmaes::defaultPopulationSize(100), 17);
        const Cmaes cmaes(ParameterSpace::box(10, 0, 1), 1);
        QCOMPARE(cmaes.populationSize(), 10);
    }

    void textSettingsAreApplied() {
        auto optimizer = makeOptimizer(QStringLiteral("pso"), ParameterSpace::box(2, 0, 1),
                                       {{"swarm_size", "12"},
                                        {"topology", "ring"},
                                        {"variant", "inertia"},
                                        {"boundary", "reflect"},
                                        {"max_evaluations", "500"},
                                        {"penalty", "1e6"}},
                                       1);
        const auto& pso = static_cast<const Pso&>(*optimizer);
        QCOMPARE(pso.psoSettings().swarmSize, 12);
        QCOMPARE(pso.psoSettings().topology, PsoTopology::Ring);
        QCOMPARE(pso.psoSettings().variant, PsoVariant::Inertia);
        QCOMPARE(pso.psoSettings().boundary, PsoBoundary::Reflect);
        QCOMPARE(pso.settings().maxEvaluations, qint64(500));
        QCOMPARE(pso.settings().penalty, 1e6);
        QCOMPARE(optimizer->ask().size(), size_t(12));
    }

    void invalidSettingsAreRejected_data() {
        QTest::addColumn<QString>("algorithm");
        QTest::addColumn<QString>("name");
        QTest::addColumn<QString>("value");
        const QStringList all = algorithmNames();
        // common settings, for every algorithm
        for (const QString& a : all) {
            QTest::newRow(qPrintable(a + " max_evaluations 0")) << a << "max_evaluations"
                                                                << "0";
            QTest::newRow(qPrintable(a + " max_evaluations text")) << a << "max_evaluations"
                                                                   << "many";
            QTest::newRow(qPrintable(a + " max_iterations -1")) << a << "max_iterations"
                                                                << "-1";
            QTest::newRow(qPrintable(a + " target nan")) << a << "target"
                                                         << "nan";
            QTest::newRow(qPrintable(a + " penalty inf")) << a << "penalty"
                                                          << "inf";
        }
        // each algorithm's own
        QTest::newRow("pso swarm_size 1") << "pso"
                                          << "swarm_size"
                                          << "1";
        QTest::newRow("pso chi 1") << "pso"
                                   << "chi"
                                   << "1";
        QTest::newRow("pso chi 0") << "pso"
                                   << "chi"
                                   << "0";
        QTest::newRow("pso c1 -1") << "pso"
                                   << "c1"
                                   << "-1";
        QTest::newRow("pso c2 nan") << "pso"
                                    << "c2"
                                    << "nan";
        QTest::newRow("pso inertia_start 2") << "pso"
                                             << "inertia_start"
                                             << "2";
        QTest::newRow("pso inertia_end -0.1") << "pso"
                                              << "inertia_end"
                                              << "-0.1";
        QTest::newRow("pso variant") << "pso"
                                     << "variant"
                                     << "turbo";
        QTest::newRow("pso topology") << "pso"
                                      << "topology"
                                      << "star";
        QTest::newRow("pso ring_neighbours 0") << "pso"
                                               << "ring_neighbours"
                                               << "0";
        QTest::newRow("pso ring_neighbours 30") << "pso"
                                                << "ring_neighbours"
                                                << "30";
        QTest::newRow("pso informants 0") << "pso"
                                          << "informants"
                                          << "0";
        QTest::newRow("pso max_velocity 0") << "pso"
                                            << "max_velocity"
                                            << "0";
        QTest::newRow("pso boundary") << "pso"
                                      << "boundary"
                                      << "bounce";
        QTest::newRow("cmaes population_size 1") << "cmaes"
                                                 << "population_size"
                                                 << "1";
        QTest::newRow("cmaes sigma0 0") << "cmaes"
                                        << "sigma0"
                                        << "0";
        QTest::newRow("cmaes sigma0 1.5") << "cmaes"
                                          << "sigma0"
                                          << "1.5";
        QTest::newRow("cmaes restarts -1") << "cmaes"
                                           << "restarts"
                                           << "-1";
        QTest::newRow("cmaes population_increase 0.5") << "cmaes"
                                                       << "population_increase"
                                                       << "0.5";
        QTest::newRow("cmaes tol_fun -1") << "cmaes"
                                          << "tol_fun"
                                          << "-1";
        QTest::newRow("cmaes tol_x inf") << "cmaes"
                                         << "tol_x"
                                         << "inf";
        QTest::newRow("powell tol_f 1") << "powell"
                                        << "tol_f"
                                        << "1";
        QTest::newRow("powell tol_x 0") << "powell"
                                        << "tol_x"
                                        << "0";
        QTest::newRow("powell max_line_evaluations 2") << "powell"
                                                       << "max_line_evaluations"
                                                       << "2";
        QTest::newRow("powell restart maybe") << "powell"
                                              << "restart"
                                              << "maybe";
        QTest::newRow("random batch_size 0") << "random"
                                             << "batch_size"
                                             << "0";
    }

    void invalidSettingsAreRejected() {
        QFETCH(QString, algorithm);
        QFETCH(QString, name);
        QFETCH(QString, value);
        const QString message = errorOf(algorithm, {{name, value}});
        QVERIFY2(!message.isEmpty(), "accepted");
        QVERIFY2(message.contains(QLatin1Char('\'') + name + QLatin1Char('\'')),
                 qPrintable(message));
    }

    void typedSettingsAreValidatedToo() {
        PsoSettings pso;
        pso.swarmSize = 0;
        QVERIFY_EXCEPTION_THROWN(Pso(ParameterSpace::box(2, 0, 1), 1, pso), Error);
        CmaesSettings cmaes;
        cmaes.sigma0 = -1;
        QVERIFY_EXCEPTION_THROWN(Cmaes(ParameterSpace::box(2, 0, 1), 1, cmaes), Error);
        PowellSettings powell;
        powell.tolX = -1;
        QVERIFY_EXCEPTION_THROWN(Powell(ParameterSpace::box(2, 0, 1), 1, powell), Error);
        OptimizerSettings common;
        common.maxEvaluations = -5;
        QVERIFY_EXCEPTION_THROWN(RandomSearch(ParameterSpace::box(2, 0, 1), 1, {}, common), Error);
        QVERIFY_EXCEPTION_THROWN(RandomSearch(ParameterSpace(), 1), Error);
    }

    void unknownNamesAreRejected() {
        for (const QString& algorithm : algorithmNames()) {
            const QString message = errorOf(algorithm, {{"swarm_sise", "10"}});
            QVERIFY2(message.contains("unknown setting 'swarm_sise'"), qPrintable(message));
            // the message lists what is known
            QVERIFY2(message.contains("max_evaluations"), qPrintable(message));
        }
        // a setting of another algorithm is unknown too
        QVERIFY(errorOf("cmaes", {{"swarm_size", "10"}}).contains("unknown setting"));
        const QString message = errorOf("simulated_annealing", {});
        QVERIFY2(message.contains("unknown optimization algorithm 'simulated_annealing'"),
                 qPrintable(message));
        QVERIFY_EXCEPTION_THROWN(defaultSettings("gradient"), Error);
    }
};

QTEST_GUILESS_MAIN(TestSettings)
#include "test_settings.moc"
