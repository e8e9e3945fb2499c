// The analytic physics cases (sim/physics_checks.h) in ODE and MuJoCo side by side, against
// what they should be by hand: docs/simulation.md, "Analytic cases". Run from anywhere:
//   build/tests/bench/bench_physics [--quick]
#include "core/model/config_xml.h"
#include "sim/physics_checks.h"

#include <QCoreApplication>
#include <QDir>
#include <QElapsedTimer>
#include <cstdio>
#include <cstdlib>

using namespace roombots;

namespace {

const model::Engine kEngines[] = {model::Engine::Ode, model::Engine::Mujoco};

model::RobotConfig example(const char* name) {
    const model::ConfigReadResult r =
        model::readConfigFile(QDir(QStringLiteral(ROOMBOTS_CONFIGS_DIR))
                                  .filePath(QStringLiteral("%1.xml").arg(QLatin1String(name))));
    if (!r.config) {
        std::fprintf(stderr, "%s\n", qPrintable(r.errorText()));
        std::exit(1);
    }
    return *r.config;
}

void row(const char* what, const double (&v)[2], const char* unit, const char* goal) {
    std::printf("| %s | %.4g %s | %.4g %s | %s |\n", what, v[0], unit, v[1], unit, goal);
}

}  // namespace

int main(int argc, char** argv) {
    QCoreApplication app(argc, argv);
    const bool quick = app.arguments().contains(QStringLiteral("--quick"));
    QElapsedTimer clock;
    clock.start();
    std::printf("| case | ODE | MuJoCo | goal |\n|---|---|---|---|\n");

    double drift[2], restSpeed[2];
    for (int e = 0; e < 2; ++e) {
        const sim::RestCase r = sim::restCase(kEngines[e], quick ? 5 : 30);
        drift[e] = r.drift * 1000;
        restSpeed[e] = r.maxSpeed * 1000;
    }
    row(quick ? "lone module at rest 5 s: drift" : "lone module at rest 30 s: drift", drift, "mm",
        "< 1 mm");
    row("  fastest body in the last second", restSpeed, "mm/s", "");

    double peak[2], sink[2], rest[2];
    for (int e = 0; e < 2; ++e) {
        const sim::DropCase d = sim::dropCase(kEngines[e]);
        peak[e] = d.peakPenetration * 1000;
        sink[e] = d.restPenetration * 1000;
        rest[e] = d.restTime * 1000;
    }
    row("flat drop from 30 cm: peak penetration", peak, "mm", "< 2 mm");
    row("  penetration at rest", sink, "mm", "");
    row("  at rest after impact", rest, "ms", "< 100 ms");

    double lo[2], hi[2], expected = 0;
    for (int e = 0; e < 2; ++e) {
        lo[e] = 1e9;
        hi[e] = 0;
        for (int k = 0; k < 8; ++k) {
            const sim::SlideCase s = sim::slideCase(kEngines[e], 45.0 * k + 10.0);
            lo[e] = std::min(lo[e], s.distance);
            hi[e] = std::max(hi[e], s.distance);
            expected = s.expected;
        }
    }
    const double loMm[2] = {lo[0] * 1000, lo[1] * 1000}, hiMm[2] = {hi[0] * 1000, hi[1] * 1000};
    std::printf("| slide at 1 m/s, mu 0.3, 8 headings (Coulomb: %.1f mm) | | | |\n",
                expected * 1000);
    row("  shortest", loMm, "mm", "within 3% of Coulomb");
    row("  longest", hiMm, "mm", "within 2% of the shortest");

    double creep[2], creepExpected[2], creepContacts[2];
    for (int e = 0; e < 2; ++e) {
        const sim::CreepCase c = sim::creepCase(kEngines[e]);
        creep[e] = c.speed * 1000;
        creepExpected[e] = c.expected * 1000;
        creepContacts[e] = c.contacts;
    }
    row("module pulled by half its sliding force: creep", creep, "mm/s", "friction_creep F / 6");
    row("  friction_creep F / 6 (6 rim points)", creepExpected, "mm/s", "");
    row("  contacts reported", creepContacts, "", "");

    const model::RobotConfig car = example("car");
    double speed[2], ideal[2], side[2];
    for (int e = 0; e < 2; ++e) {
        const sim::RollCase r = sim::rollCase(car, kEngines[e], quick ? 5 : 20);
        speed[e] = r.speed * 1000;
        ideal[e] = r.expected * 1000;
        side[e] = r.distance > 0 ? 100 * r.sideways / r.distance : 0;
    }
    row("car, wheels at the servo limit: speed", speed, "mm/s", "within 3% of omega r");
    row("  omega r", ideal, "mm/s", "");
    row("  sideways drift", side, "% of the distance", "< 2%");

    for (const char* name : {"quadruped-optimized", "quadruped-frequency-optimized", "snake",
                             "hexapod", "car", "single"}) {
        model::RobotConfig c = example(name);
        double fastest[2], share[2];
        for (int e = 0; e < 2; ++e) {
            c.simulation.engine = kEngines[e];
            const sim::ServoSpeedCase s = sim::servoSpeedCase(c, quick ? 3 : 10);
            fastest[e] = 100 * (s.fastest / s.limit - 1);
            share[e] = 100 * s.overLimit;
        }
        std::printf(
            "| %s: fastest joint over the limit | %+.1f%% (%.1f%% of samples > 2%%) | "
            "%+.1f%% (%.1f%% of samples > 2%%) | <= +2%% |\n",
            name, fastest[0], share[0], fastest[1], share[1]);
    }
    std::printf("\n(%.1f s)\n", clock.elapsed() / 1000.0);
    return 0;
}
