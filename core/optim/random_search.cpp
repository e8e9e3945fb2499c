#include "core/optim/random_search.h"

namespace roombots::optim {

void RandomSearchSettings::validate() const {
    if (batchSize < 1 || batchSize > kMaxBatchSize)
        settingError(
            QStringLiteral("random"), QStringLiteral("batch_size"),
            QStringLiteral("must be in [1, %1], got %2").arg(kMaxBatchSize).arg(batchSize));
}

void RandomSearchSettings::read(SettingsReader& reader) {
    reader.read(QStringLiteral("batch_size"), &batchSize);
}

SettingsMap RandomSearchSettings::toMap() const {
    return {{QStringLiteral("batch_size"), QString::number(batchSize)}};
}

RandomSearch::RandomSearch(const ParameterSpace& space, quint64 seed,
                           const RandomSearchSettings& settings, const OptimizerSettings& common)
    : Optimizer(space, seed, common), settings_(settings) {
    settings_.validate();
}

std::vector<Eigen::VectorXd> RandomSearch::propose() {
    // one uniform point per batch slot, coordinates in order
    std::vector<Eigen::VectorXd> points(static_cast<size_t>(settings_.batchSize));
    for (Eigen::VectorXd& p : points) {
        p.resize(space().size());
        for (Eigen::Index i = 0; i < p.size(); ++i)
            p[i] = random().uniform();
    }
    return points;
}

bool RandomSearch::absorb(const std::vector<double>&) {
    return true;
}

void RandomSearch::saveState(QDataStream&) const {}

void RandomSearch::loadState(QDataStream&) {}

}  // namespace roombots::optim
