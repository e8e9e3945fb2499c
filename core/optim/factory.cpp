#include "core/optim/factory.h"

#include "core/optim/cmaes.h"
#include "core/optim/powell.h"
#include "core/optim/pso.h"
#include "core/optim/random_search.h"
#include "core/util/error.h"

namespace roombots::optim {

QStringList algorithmNames() {
    return {QStringLiteral("pso"), QStringLiteral("cmaes"), QStringLiteral("powell"),
            QStringLiteral("random")};
}

namespace {

// reads the algorithm's struct and the common one, rejecting anything else
template <typename Settings>
std::pair<Settings, OptimizerSettings> readSettings(const QString& algorithm,
                                                    const SettingsMap& map) {
    SettingsReader reader(map, algorithm);
    Settings s;
    s.read(reader);
    OptimizerSettings common;
    common.read(reader);
    reader.rejectUnknown();
    return {s, common};
}

[[noreturn]] void unknownAlgorithm(const QString& algorithm) {
    throw Error(QStringLiteral("unknown optimization algorithm '%1'; known: %2")
                    .arg(algorithm, algorithmNames().join(QStringLiteral(", "))));
}

}  // namespace

std::unique_ptr<Optimizer> makeOptimizer(const QString& algorithm, const ParameterSpace& space,
                                         const SettingsMap& settings, quint64 seed) {
    if (algorithm == QLatin1String("pso")) {
        const auto [s, common] = readSettings<PsoSettings>(algorithm, settings);
        return std::make_unique<Pso>(space, seed, s, common);
    }
    if (algorithm == QLatin1String("cmaes")) {
        const auto [s, common] = readSettings<CmaesSettings>(algorithm, settings);
        return std::make_unique<Cmaes>(space, seed, s, common);
    }
    if (algorithm == QLatin1String("powell")) {
        const auto [s, common] = readSettings<PowellSettings>(algorithm, settings);
        return std::make_unique<Powell>(space, seed, s, common);
    }
    if (algorithm == QLatin1String("random")) {
        const auto [s, common] = readSettings<RandomSearchSettings>(algorithm, settings);
        return std::make_unique<RandomSearch>(space, seed, s, common);
    }
    unknownAlgorithm(algorithm);
}

SettingsMap defaultSettings(const QString& algorithm) {
    SettingsMap map = OptimizerSettings().toMap();
    SettingsMap own;
    if (algorithm == QLatin1String("pso"))
        own = PsoSettings().toMap();
    else if (algorithm == QLatin1String("cmaes"))
        own = CmaesSettings().toMap();
    else if (algorithm == QLatin1String("powell"))
        own = PowellSettings().toMap();
    else if (algorithm == QLatin1String("random"))
        own = RandomSearchSettings().toMap();
    else
        unknownAlgorithm(algorithm);
    for (auto it = own.constBegin(); it != own.constEnd(); ++it)
        map[it.key()] = it.value();
    return map;
}

}  // namespace roombots::optim
