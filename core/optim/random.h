#pragma once
// A portable random generator: std::mt19937_64 (whose output the C++ standard fixes) with
// distributions written here, because std:: distributions differ between standard libraries.
// The same seed gives the same numbers with any compiler; the state goes into checkpoints.

#include <QDataStream>
#include <QtGlobal>
#include <random>

namespace roombots::optim {

/// Seeded random numbers for the optimizers. Uniform variates are bit-identical everywhere;
/// normal variates (Marsaglia's polar method) use only std::sqrt and std::log.
class Random {
public:
    /// A generator started from seed.
    explicit Random(quint64 seed = 0);

    /// The next raw 64-bit word of the mt19937_64 sequence.
    quint64 next();

    /// Uniform in [0, 1), 53 random bits.
    double uniform();

    /// Uniform in [low, high).
    double uniform(double low, double high);

    /// Uniform integer in [0, n) without modulo bias; n > 0.
    quint64 below(quint64 n);

    /// Standard normal N(0, 1).
    double normal();

    /// Writes the whole state (engine and the cached normal variate).
    void save(QDataStream& out) const;

    /// Reads a state written by save(); sets out's status to ReadCorruptData on bad input.
    void load(QDataStream& in);

    /// True when both generators will produce the same sequence.
    bool operator==(const Random& other) const;

private:
    std::mt19937_64 engine_;
    bool hasSpare_ = false;
    double spare_ = 0.0;
};

}  // namespace roombots::optim
