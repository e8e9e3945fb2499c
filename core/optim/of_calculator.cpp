#include "core/optim/of_calculator.h"

#include <cmath>
#include <exception>

namespace roombots::optim {

OFCalculator::~OFCalculator() = default;

Evaluation evaluateSafely(OFCalculator& calculator, const Eigen::VectorXd& x) {
    // exceptions of any kind become failed evaluations with their message
    Evaluation e;
    try {
        e = calculator.evaluate(x);
    } catch (const std::exception& ex) {
        return Evaluation::failure(QString::fromUtf8(ex.what()));
    } catch (...) {
        return Evaluation::failure(QStringLiteral("the objective threw an unknown exception"));
    }
    // a value that cannot be compared is a failure too
    if (e.ok && !std::isfinite(e.value))
        return Evaluation::failure(
            QStringLiteral("the objective returned %1")
                .arg(std::isnan(e.value) ? QStringLiteral("NaN") : QStringLiteral("infinity")));
    if (!e.ok && e.error.isEmpty())
        e.error = QStringLiteral("the evaluation failed");
    return e;
}

}  // namespace roombots::optim
