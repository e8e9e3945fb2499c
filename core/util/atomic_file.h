#pragma once
// Atomic file replacement, for configurations, checkpoints and logs that must never be left
// half-written.

#include <QByteArray>
#include <QString>

namespace roombots {

/// Replaces the file at path with bytes atomically (write to a temporary file next to it,
/// check it is complete, rename over the old one). On failure the old file is left as it
/// was, no temporary file remains, and error (if given) says why.
bool writeFileAtomically(const QString& path, const QByteArray& bytes, QString* error);

}  // namespace roombots
