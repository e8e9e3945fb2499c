#include "core/optim/test_functions.h"

#include "core/optim/random.h"
#include "core/util/error.h"

#include <cmath>

namespace roombots::optim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSchwefelOptimum = 420.9687462275036;
constexpr double kSchwefelConstant = 418.9828872724338;

}  // namespace

QStringList testFunctionNames() {
    return {QStringLiteral("sphere"), QStringLiteral("ellipsoid"), QStringLiteral("rosenbrock"),
            QStringLiteral("rastrigin"), QStringLiteral("schwefel")};
}

TestFunction::TestFunction(TestFunctionKind kind, int dimension, int instance)
    : kind_(kind), dimension_(dimension) {
    if (dimension < 1)
        throw Error(QStringLiteral("test function: the dimension must be at least 1, got %1")
                        .arg(dimension));
    if (kind == TestFunctionKind::Rosenbrock && dimension < 2)
        throw Error(QStringLiteral("test function rosenbrock: the dimension must be at least 2"));
    // the shift depends on the instance and dimension only
    Random random(1000003ull * static_cast<quint64>(instance) + static_cast<quint64>(dimension));
    optimum_.resize(dimension);
    for (int i = 0; i < dimension; ++i)
        optimum_[i] = random.uniform(-4.0, 4.0);
}

TestFunction TestFunction::byName(const QString& name, int dimension, int instance) {
    const int index = testFunctionNames().indexOf(name);
    if (index < 0)
        throw Error(QStringLiteral("unknown test function '%1'; known: %2")
                        .arg(name, testFunctionNames().join(QStringLiteral(", "))));
    return TestFunction(static_cast<TestFunctionKind>(index), dimension, instance);
}

QString TestFunction::name() const {
    return testFunctionNames().at(static_cast<int>(kind_));
}

double TestFunction::value(const Eigen::VectorXd& x) const {
    const int n = dimension_;
    const Eigen::VectorXd z = x - optimum_;
    double f = 0.0;
    switch (kind_) {
        case TestFunctionKind::Sphere:
            f = z.squaredNorm();
            break;
        case TestFunctionKind::Ellipsoid:
            for (int i = 0; i < n; ++i) {
                const double exponent = n > 1 ? 6.0 * i / (n - 1) : 0.0;
                f += std::pow(10.0, exponent) * z[i] * z[i];
            }
            break;
        case TestFunctionKind::Rosenbrock: {
            const double scale = std::max(1.0, std::sqrt(static_cast<double>(n)) / 8.0);
            const Eigen::VectorXd y = (scale * z).array() + 1.0;
            for (int i = 0; i + 1 < n; ++i) {
                const double a = y[i] * y[i] - y[i + 1];
                const double b = y[i] - 1.0;
                f += 100.0 * a * a + b * b;
            }
            break;
        }
        case TestFunctionKind::Rastrigin:
            f = 10.0 * n;
            for (int i = 0; i < n; ++i)
                f += z[i] * z[i] - 10.0 * std::cos(2.0 * kPi * z[i]);
            break;
        case TestFunctionKind::Schwefel:
            f = kSchwefelConstant * n;
            for (int i = 0; i < n; ++i) {
                const double s = 100.0 * z[i] + kSchwefelOptimum;
                f -= s * std::sin(std::sqrt(std::abs(s)));
                const double outside = std::max(0.0, std::abs(s) - 500.0);
                f += 0.1 * outside * outside;
            }
            break;
    }
    // (Schwefel's constant is rounded: its value at the optimum is 0 within 1e-12 D)
    return f;
}

QString testFunctionHelp() {
    return QStringLiteral(
        "Test functions (minimum 0 at a shifted optimum x_opt in [-4, 4]^D, domain [-5, 5]^D;\n"
        "z = x - x_opt):\n"
        "  sphere      sum z_i^2\n"
        "  ellipsoid   sum 10^(6 (i-1)/(D-1)) z_i^2   (condition number 1e6)\n"
        "  rosenbrock  sum_{i<D} 100 (y_i^2 - y_{i+1})^2 + (y_i - 1)^2,\n"
        "              y = max(1, sqrt(D)/8) z + 1\n"
        "  rastrigin   10 D + sum (z_i^2 - 10 cos(2 pi z_i))   (10^D local minima)\n"
        "  schwefel    418.98288727 D - sum s_i sin(sqrt|s_i|) + 0.1 sum max(0, |s_i| - 500)^2,\n"
        "              s = 100 z + 420.96874623\n");
}

}  // namespace roombots::optim
