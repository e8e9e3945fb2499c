#pragma once
// What flows between an Optimizer and the evaluation back-ends: candidates out, results back.

#include <Eigen/Core>
#include <QString>
#include <QtGlobal>

namespace roombots::optim {

/// A point the optimizer wants evaluated. The id is unique within one optimization run
/// (also across checkpoints), so results can come back in any order, from any process.
struct Candidate {
    quint64 id = 0;
    Eigen::VectorXd x;  ///< real parameter values, within the ParameterSpace bounds
};

/// The outcome of one objective-function evaluation (minimized).
struct Evaluation {
    bool ok = false;  ///< false: the evaluation failed (error says why); value is ignored
    double value = 0.0;
    QString error;  ///< why it failed, for logs and the user

    /// A successful evaluation.
    static Evaluation success(double value) { return {true, value, QString()}; }
    /// A failed evaluation with its reason.
    static Evaluation failure(const QString& why) { return {false, 0.0, why}; }
};

/// An Evaluation together with the id of the Candidate it belongs to.
struct EvaluationResult {
    quint64 id = 0;
    Evaluation evaluation;
};

}  // namespace roombots::optim
