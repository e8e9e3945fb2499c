#pragma once
// The models a NetworkSpec can name, looked up at run time. The built-in models are "phase"
// (phase_oscillator.h) and "hopf" (hopf_oscillator.h); more can be registered at start-up.
// All functions are thread-safe.

#include "core/cpg/model.h"

#include <QStringList>
#include <memory>

namespace roombots::cpg {

/// The model registered under `name`, or nullptr when there is none.
std::shared_ptr<const Model> findModel(const QString& name);

/// The model registered under `name`; throws Error naming the known models when there is none.
std::shared_ptr<const Model> modelByName(const QString& name);

/// Names of all registered models, sorted.
QStringList modelNames();

/// Adds a model under model->name(); throws Error when that name is already taken.
void registerModel(std::shared_ptr<const Model> model);

}  // namespace roombots::cpg
