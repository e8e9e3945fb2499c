#pragma once
// Reading and writing the files a user names: configurations, checkpoints, traces, exports,
// token files. Writes never leave a file half-written and never replace what is not a regular
// file; reads never block on a FIFO or grow without bound on a device.

#include <QByteArray>
#include <QString>

class QFile;
#include <optional>

namespace roombots {

/// Writes bytes to path, safely for what path is:
/// - a regular file or a new path: atomically (a temporary file next to it, checked complete,
///   synced, renamed over the old one, the directory synced). On failure the old file is left
///   as it was and no temporary file remains.
/// - an existing character device, FIFO or socket: in place, never replaced (so /dev/null
///   works and /dev/full reports "no space left"); a FIFO nobody reads is an error, not a hang.
/// - a directory or a block device: refused.
/// Symbolic links are followed. Returns false with error (if given) naming path and why.
bool writeFileSafely(const QString& path, const QByteArray& bytes, QString* error);

/// Opens file (not yet open) on path for a stream of writes (a log): a regular file is created
/// or truncated; a character device or FIFO is opened as it is, and a FIFO nobody reads is an
/// error instead of a hang; a directory or block device is refused. Returns false with error
/// (if given) naming path and why.
bool openForStreaming(QFile& file, const QString& path, QString* error);

/// Reads the whole of a regular file of at most maxBytes bytes. Anything else (a directory, a
/// FIFO, a device, a socket, a larger file, a file that keeps growing) is refused without
/// blocking, with error (if given) naming path and why.
std::optional<QByteArray> readRegularFile(const QString& path, qint64 maxBytes, QString* error);

/// What kind of file path is, for messages: "a directory", "a FIFO", "a character device",
/// "a block device", "a socket", "a regular file", or "missing" when there is nothing there.
QString fileKind(const QString& path);

}  // namespace roombots
