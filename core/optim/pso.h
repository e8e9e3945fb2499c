#pragma once
// Particle swarm optimization (the report's algorithm), synchronous by generation: a whole
// generation is one batch, so it can be evaluated in parallel.
//
// Velocity update per coordinate, r1 and r2 uniform in [0, 1):
//   constriction (Clerc-Kennedy, default): v <- chi v + c1 r1 (p - x) + c2 r2 (l - x)
//     with chi = 0.7298 and c1 = c2 = 1.49618 (= chi * 2.05: the factor is already in c1, c2);
//   inertia: v <- w v + c1 r1 (p - x) + c2 r2 (l - x), w going linearly from inertia_start to
//     inertia_end over the run (max_iterations, or max_evaluations / swarm_size).
// p is the particle's best point, l the best point among its informants (the topology).
// Then |v| is clamped to max_velocity (a fraction of each range), x <- x + v, and coordinates
// that left the box are confined (absorb, reflect or random). Positions start uniform in the
// box, velocities uniform in [-max_velocity, max_velocity] (as pagmo's pso_gen does).

#include "core/optim/optimizer.h"

#include <Eigen/Core>
#include <vector>

namespace roombots::optim {

/// How the velocity keeps its momentum.
enum class PsoVariant { Constriction, Inertia };
/// Who informs whom: everybody (global); the k ring neighbours on each side, the particle
/// itself excluded (lbest-k); or the particle itself and K random informants, redrawn after
/// every generation that did not improve the best value (adaptive random, SPSO-2011).
enum class PsoTopology { Global, Ring, Adaptive };
/// What happens to a coordinate that leaves [min, max]: clamped with its velocity zeroed
/// (absorb), mirrored with its velocity reversed (reflect), or redrawn uniformly (random).
enum class PsoBoundary { Absorb, Reflect, Random };

/// Largest swarm_size and informants (memory is O(swarm_size * (dimensions + informants))).
inline constexpr int kMaxSwarmSize = 10000;
inline constexpr int kMaxInformants = 100;

/// Settings of Pso; the defaults are the canonical constriction PSO with an lbest-2 ring.
struct PsoSettings {
    int swarmSize = 40;                             ///< particles, [2, 10000] (swarm_size)
    PsoVariant variant = PsoVariant::Constriction;  ///< "constriction" or "inertia"
    double chi = 0.7298;                            ///< constriction factor, in (0, 1)
    double c1 = 1.49618;                            ///< cognitive coefficient, >= 0
    double c2 = 1.49618;                            ///< social coefficient, >= 0
    double inertiaStart = 0.9;                      ///< inertia weight at the start, [0, 1]
    double inertiaEnd = 0.4;                        ///< inertia weight at the end, [0, 1]
    PsoTopology topology = PsoTopology::Ring;       ///< "global", "ring" or "adaptive"
    int ringNeighbours = 2;                         ///< ring: neighbours on each side, >= 1
    int informants = 3;                             ///< adaptive: K informants, [1, 100]
    double maxVelocity = 0.5;                       ///< per coordinate, fraction of range, > 0
    PsoBoundary boundary = PsoBoundary::Absorb;     ///< "absorb", "reflect" or "random"

    /// Throws roombots::Error naming the first invalid setting.
    void validate() const;
    /// Reads swarm_size, variant, chi, c1, c2, inertia_start, inertia_end, topology,
    /// ring_neighbours, informants, max_velocity, boundary.
    void read(SettingsReader& reader);
    /// All settings as text.
    SettingsMap toMap() const;
};

/// Particle swarm optimization.
class Pso : public Optimizer {
public:
    /// Throws roombots::Error on invalid settings.
    Pso(const ParameterSpace& space, quint64 seed, const PsoSettings& settings = {},
        const OptimizerSettings& common = {});

    QString algorithm() const override { return QStringLiteral("pso"); }
    SettingsMap algorithmSettings() const override { return settings_.toMap(); }
    /// The typed settings.
    const PsoSettings& psoSettings() const { return settings_; }

protected:
    std::vector<Eigen::VectorXd> propose() override;
    bool absorb(const std::vector<double>& values) override;
    void saveState(QDataStream& out) const override;
    void loadState(QDataStream& in) override;

private:
    void scatter();
    void drawInformants();
    int bestInformant(int i) const;
    void move();

    PsoSettings settings_;
    // one column per particle, normalized coordinates
    Eigen::MatrixXd x_, v_, p_;
    Eigen::VectorXd pValue_;
    // adaptive topology: informedBy_[i] lists the particles j that inform i (O(s K) memory)
    std::vector<std::vector<int>> informedBy_;
    qint64 generation_ = 0;
    double bestKnown_ = std::numeric_limits<double>::infinity();
};

}  // namespace roombots::optim
