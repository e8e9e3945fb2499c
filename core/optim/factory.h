#pragma once
// Builds an optimizer from text, as a config file or the command line gives it: a registry of
// the algorithms (name, how to make one, its settings' defaults), like the CPG models'.

#include "core/optim/optimizer.h"
#include "core/optim/settings.h"

#include <QStringList>
#include <memory>

namespace roombots::optim {

/// The algorithm names makeOptimizer() accepts: "pso", "cmaes", "powell", "random".
QStringList algorithmNames();

/// A new optimizer of algorithm over space, seeded with seed. settings holds the algorithm's
/// settings and the common ones (max_evaluations, max_iterations, target, penalty) by name;
/// missing ones take their defaults. Throws roombots::Error for an unknown algorithm, an
/// unknown setting name or an invalid value, naming it.
std::unique_ptr<Optimizer> makeOptimizer(const QString& algorithm, const ParameterSpace& space,
                                         const SettingsMap& settings, quint64 seed);

/// Checks settings as makeOptimizer() would, without making an optimizer: throws roombots::Error
/// for an unknown algorithm, an unknown setting name or a value out of its range, with the
/// setting's name as the error's subject.
void checkSettings(const QString& algorithm, const SettingsMap& settings);

/// Every setting of algorithm with its default value (common ones included), for help texts.
/// Throws roombots::Error for an unknown algorithm.
SettingsMap defaultSettings(const QString& algorithm);

}  // namespace roombots::optim
