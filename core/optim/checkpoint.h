#pragma once
// Checkpoints: the whole state of an optimizer (algorithm, settings, space, generator, batch in
// progress, log) in a versioned, checksummed QDataStream format. Loading a checkpoint and going
// on gives exactly the run that was not interrupted; candidates asked but not told at saving
// time are asked again, with the same ids.
//
// Format: magic "RBOC" (quint32), format version (quint32), payload (QByteArray, written with
// QDataStream::Qt_5_15), SHA-256 of the payload (QByteArray).

#include "core/optim/optimizer.h"

#include <QByteArray>
#include <QString>
#include <QStringList>
#include <memory>

namespace roombots::optim {

/// The checkpoint format version written by this build.
constexpr quint32 kCheckpointVersion = 2;

/// The checkpoint of optimizer as bytes (for files, or for sending over a network).
QByteArray serializeOptimizer(const Optimizer& optimizer);

/// A new optimizer restored from bytes written by serializeOptimizer(). Throws roombots::Error
/// for data that is not a checkpoint, truncated, corrupt, or of another format version.
std::unique_ptr<Optimizer> deserializeOptimizer(const QByteArray& bytes);

/// Writes the checkpoint of optimizer to path atomically (core/util/files.h: a crash leaves
/// the old file). Throws roombots::Error when the file cannot be written.
void saveCheckpoint(const Optimizer& optimizer, const QString& path);

/// Reads the checkpoint at path. Throws roombots::Error naming the file on any problem.
std::unique_ptr<Optimizer> loadCheckpoint(const QString& path);

/// What differs between the binding a run was saved with (Optimizer::binding()) and the one
/// of the run asked for now, one phrase per setting ("duration 30 -> 10"); "objective" (a hash
/// of the whole file) as "the design (robot, CPG or parameter ranges)" only when no setting
/// differs. Empty when they agree.
QStringList bindingDifferences(const SettingsMap& saved, const SettingsMap& now);

}  // namespace roombots::optim
