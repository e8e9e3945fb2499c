#pragma once
// The space an optimizer searches: named dimensions with bounds, each driving one or more
// targets (keys that the caller maps onto model parameters; several targets in one
// dimension form a shared group, e.g. for symmetric legs). The optimizers work on the
// normalized cube [0, 1]^n; the objective always sees real values.

#include <Eigen/Core>
#include <QDataStream>
#include <QString>
#include <QStringList>
#include <vector>

namespace roombots::optim {

/// One open parameter: its name, its bounds and the targets its value is written to.
struct Dimension {
    QString name;         ///< unique within the space, e.g. "leg_amplitude"
    double min = 0.0;     ///< lower bound, in the parameter's own unit
    double max = 1.0;     ///< upper bound, > min
    QStringList targets;  ///< opaque keys driven by this value; empty means {name}
};

/// An ordered list of dimensions; validated when built.
class ParameterSpace {
public:
    /// An empty space (size 0); add dimensions with add().
    ParameterSpace() = default;

    /// A space of the given dimensions; throws roombots::Error when one is invalid.
    explicit ParameterSpace(const std::vector<Dimension>& dimensions);

    /// A box [min, max]^n with dimensions named x0, x1, ... (for test functions).
    static ParameterSpace box(int n, double min, double max);

    /// Appends a dimension; throws roombots::Error naming it when its bounds are not finite,
    /// min >= max, its name is empty or already used.
    void add(const Dimension& dimension);

    /// Number of dimensions.
    int size() const { return static_cast<int>(dimensions_.size()); }

    /// Dimension i (0-based).
    const Dimension& dimension(int i) const { return dimensions_.at(static_cast<size_t>(i)); }

    /// All dimensions in order.
    const std::vector<Dimension>& dimensions() const { return dimensions_; }

    /// Names in order.
    QStringList names() const;

    /// Index of the dimension called name, or -1.
    int indexOf(const QString& name) const;

    /// Lower and upper bounds as vectors.
    Eigen::VectorXd lower() const;
    Eigen::VectorXd upper() const;

    /// Maps a point of [0, 1]^n to real values (coordinates outside [0, 1] are clamped).
    Eigen::VectorXd toReal(const Eigen::VectorXd& normalized) const;

    /// Maps real values to [0, 1]^n (not clamped).
    Eigen::VectorXd toNormalized(const Eigen::VectorXd& real) const;

    /// The targets driven by a real point: (target key, value) for every target of every
    /// dimension, in dimension order.
    std::vector<std::pair<QString, double>> targetValues(const Eigen::VectorXd& real) const;

    /// Same names, bounds and targets.
    bool operator==(const ParameterSpace& other) const;
    bool operator!=(const ParameterSpace& other) const { return !(*this == other); }

private:
    std::vector<Dimension> dimensions_;
};

/// Serialization (used by checkpoints).
QDataStream& operator<<(QDataStream& out, const ParameterSpace& space);
QDataStream& operator>>(QDataStream& in, ParameterSpace& space);

}  // namespace roombots::optim
