#pragma once
// Random search: independent uniform samples of the box, a baseline for the other algorithms.

#include "core/optim/optimizer.h"

namespace roombots::optim {

/// Largest batch_size.
inline constexpr int kMaxBatchSize = 10000;

/// Settings of RandomSearch.
struct RandomSearchSettings {
    /// Points per batch (= per iteration), [1, 10000]; larger batches keep more threads busy.
    int batchSize = 10;

    /// Throws roombots::Error naming the first invalid setting.
    void validate() const;
    /// Reads batch_size.
    void read(SettingsReader& reader);
    /// All settings as text.
    SettingsMap toMap() const;
};

/// Uniform random sampling of the parameter space.
class RandomSearch : public Optimizer {
public:
    /// Throws roombots::Error on invalid settings.
    RandomSearch(const ParameterSpace& space, quint64 seed,
                 const RandomSearchSettings& settings = {}, const OptimizerSettings& common = {});

    QString algorithm() const override { return QStringLiteral("random"); }
    SettingsMap algorithmSettings() const override { return settings_.toMap(); }

protected:
    std::vector<Eigen::VectorXd> propose() override;
    bool absorb(const std::vector<double>& values) override;
    void saveState(QDataStream& out) const override;
    void loadState(QDataStream& in) override;

private:
    RandomSearchSettings settings_;
};

}  // namespace roombots::optim
