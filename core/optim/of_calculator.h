#pragma once
// OFCalculator (objective-function calculator): the user's problem. The Optimizer never calls
// it: an Evaluator does, in whatever thread or process it likes (inverted control, report 2.3).

#include "core/optim/evaluation.h"

#include <Eigen/Core>
#include <functional>
#include <memory>

namespace roombots::optim {

/// The objective function to minimize, implemented by the user of the library.
class OFCalculator {
public:
    virtual ~OFCalculator();

    /// Evaluates the objective at x (real values, in the ParameterSpace's order and units).
    /// May throw: evaluators turn exceptions into failed evaluations carrying the message.
    virtual Evaluation evaluate(const Eigen::VectorXd& x) = 0;

    /// True when evaluate() may run concurrently in several threads on this one object.
    /// The default is false: thread pools then use clone() per thread, or serialize calls.
    virtual bool threadSafe() const { return false; }

    /// An independent copy for another thread, or nullptr when the calculator cannot be
    /// copied (the default).
    virtual std::unique_ptr<OFCalculator> clone() const { return nullptr; }
};

/// Calls calculator.evaluate(x), turning exceptions into failed evaluations and non-finite
/// values (NaN, infinities) into failed evaluations saying so. Never throws.
Evaluation evaluateSafely(OFCalculator& calculator, const Eigen::VectorXd& x);

/// An OFCalculator wrapping a function; threadSafe() as declared by the caller.
class FunctionCalculator : public OFCalculator {
public:
    /// The function type: real parameters to objective value.
    using Function = std::function<double(const Eigen::VectorXd&)>;

    /// Wraps f; threadSafe says whether f may be called concurrently.
    explicit FunctionCalculator(Function f, bool threadSafe = true)
        : f_(std::move(f)), threadSafe_(threadSafe) {}

    Evaluation evaluate(const Eigen::VectorXd& x) override { return Evaluation::success(f_(x)); }
    bool threadSafe() const override { return threadSafe_; }

private:
    Function f_;
    bool threadSafe_;
};

}  // namespace roombots::optim
