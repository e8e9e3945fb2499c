#include "core/optim/factory.h"

#include "core/optim/cmaes.h"
#include "core/optim/powell.h"
#include "core/optim/pso.h"
#include "core/optim/random_search.h"
#include "core/util/error.h"

namespace roombots::optim {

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

// one algorithm of the registry: its name, how to make it, check its settings, its defaults
struct Algorithm {
    const char* name;
    std::unique_ptr<Optimizer> (*make)(const QString& name, const ParameterSpace& space,
                                       const SettingsMap& settings, quint64 seed);
    void (*check)(const QString& name, const SettingsMap& settings);
    SettingsMap (*defaults)();
};

template <typename Settings, typename Kind>
std::unique_ptr<Optimizer> make(const QString& name, const ParameterSpace& space,
                                const SettingsMap& settings, quint64 seed) {
    const auto [s, common] = readSettings<Settings>(name, settings);
    return std::make_unique<Kind>(space, seed, s, common);
}

template <typename Settings>
void check(const QString& name, const SettingsMap& settings) {
    const auto [s, common] = readSettings<Settings>(name, settings);
    s.validate();
    common.validate();
}

template <typename Settings>
SettingsMap defaults() {
    return Settings().toMap();
}

// the algorithms, in the order the command line and the studio offer them
const Algorithm kAlgorithms[] = {
    {"pso", &make<PsoSettings, Pso>, &check<PsoSettings>, &defaults<PsoSettings>},
    {"cmaes", &make<CmaesSettings, Cmaes>, &check<CmaesSettings>, &defaults<CmaesSettings>},
    {"powell", &make<PowellSettings, Powell>, &check<PowellSettings>, &defaults<PowellSettings>},
    {"random", &make<RandomSearchSettings, RandomSearch>, &check<RandomSearchSettings>,
     &defaults<RandomSearchSettings>},
};

const Algorithm& find(const QString& algorithm) {
    for (const Algorithm& a : kAlgorithms)
        if (algorithm == QLatin1String(a.name))
            return a;
    throw Error(QStringLiteral("unknown optimization algorithm '%1'; known: %2")
                    .arg(algorithm, algorithmNames().join(QStringLiteral(", "))));
}

}  // namespace

QStringList algorithmNames() {
    QStringList names;
    for (const Algorithm& a : kAlgorithms)
        names << QLatin1String(a.name);
    return names;
}

std::unique_ptr<Optimizer> makeOptimizer(const QString& algorithm, const ParameterSpace& space,
                                         const SettingsMap& settings, quint64 seed) {
    return find(algorithm).make(algorithm, space, settings, seed);
}

void checkSettings(const QString& algorithm, const SettingsMap& settings) {
    find(algorithm).check(algorithm, settings);
}

SettingsMap defaultSettings(const QString& algorithm) {
    SettingsMap map = OptimizerSettings().toMap();
    const SettingsMap own = find(algorithm).defaults();
    for (auto it = own.constBegin(); it != own.constEnd(); ++it)
        map[it.key()] = it.value();
    return map;
}

}  // namespace roombots::optim
