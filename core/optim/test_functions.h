#pragma once
// Standard test functions, BBOB-style: minimum value 0 at a shifted optimum x_opt, domain
// [-5, 5]^D. x_opt is drawn uniformly in [-4, 4]^D by Random(1000003 * instance + D), so it is
// fixed for a (dimension, instance) pair and the same on every machine. With z = x - x_opt:
//   sphere      f = sum z_i^2
//   ellipsoid   f = sum 10^(6 (i-1)/(D-1)) z_i^2                     (condition 1e6)
//   rosenbrock  f = sum_{i<D} 100 (y_i^2 - y_{i+1})^2 + (y_i - 1)^2,  y = max(1, sqrt(D)/8) z + 1
//   rastrigin   f = 10 D + sum (z_i^2 - 10 cos(2 pi z_i))             (10^D local minima)
//   schwefel    f = 418.9828872724338 D - sum s_i sin(sqrt|s_i|) + 0.1 sum max(0, |s_i| - 500)^2,
//               s = 100 z + 420.9687462275036                         (optimum far from the next
//               best local minima; the last term keeps it the global one outside [-500, 500])

#include "core/optim/of_calculator.h"
#include "core/optim/parameter_space.h"

#include <QStringList>

namespace roombots::optim {

/// The built-in test functions.
enum class TestFunctionKind { Sphere, Ellipsoid, Rosenbrock, Rastrigin, Schwefel };

/// Names in enum order: "sphere", "ellipsoid", "rosenbrock", "rastrigin", "schwefel".
QStringList testFunctionNames();

/// A test function as an objective (thread-safe, never fails).
class TestFunction : public OFCalculator {
public:
    /// The function kind in dimension >= 1 (>= 2 for Rosenbrock); instance selects the shift
    /// (1 by default). Throws roombots::Error for a bad dimension.
    TestFunction(TestFunctionKind kind, int dimension, int instance = 1);

    /// The function called name; throws roombots::Error for an unknown name or dimension < 1.
    static TestFunction byName(const QString& name, int dimension, int instance = 1);

    /// Its value at x (x.size() == dimension()).
    double value(const Eigen::VectorXd& x) const;

    Evaluation evaluate(const Eigen::VectorXd& x) override { return Evaluation::success(value(x)); }
    bool threadSafe() const override { return true; }

    /// The domain [-5, 5]^D, dimensions named x0, x1, ...
    ParameterSpace domain() const { return ParameterSpace::box(dimension_, -5.0, 5.0); }
    /// The minimizer x_opt; the minimum value is 0.
    const Eigen::VectorXd& optimum() const { return optimum_; }
    /// The kind, dimension and name.
    TestFunctionKind kind() const { return kind_; }
    int dimension() const { return dimension_; }
    QString name() const;

private:
    TestFunctionKind kind_;
    int dimension_;
    Eigen::VectorXd optimum_;
};

/// The definitions above as help text for users (one function a line).
QString testFunctionHelp();

}  // namespace roombots::optim
