#pragma once
// Optimization logs for plotting in other tools: CSV with a header row, or JSON lines (one
// object per iteration). Numbers are written with enough digits to read back exactly.
//
// CSV columns: iteration,evaluations,best,mean,spread,failures, then one column per parameter
// (named after the space's dimensions) holding the best point so far.
// JSON lines: {"iteration":..,"evaluations":..,"best":..,"mean":..,"spread":..,"failures":..,
// "best_parameters":[..]}; NaN and infinities are written as null.

#include "core/optim/optimizer.h"

#include <QFile>
#include <QString>
#include <QStringList>

namespace roombots::optim {

/// The two log formats.
enum class LogFormat { Csv, JsonLines };

/// The CSV header line for a space (no line end).
QString csvHeader(const ParameterSpace& space);
/// One CSV line for row (no line end).
QString csvLine(const LogRow& row);
/// One JSON line for row (no line end).
QString jsonLine(const LogRow& row);

/// Appends log rows to a file as they come, flushing each line.
class LogWriter {
public:
    /// Opens path for writing (truncating it) and writes the CSV header when format is Csv.
    /// Throws roombots::Error when the file cannot be opened.
    LogWriter(const QString& path, LogFormat format, const ParameterSpace& space);

    /// The format a file name implies: JsonLines for .jsonl/.json/.ndjson, Csv otherwise.
    static LogFormat formatForPath(const QString& path);

    /// Writes one row; throws roombots::Error when writing fails.
    void write(const LogRow& row);

private:
    QString path_;
    QFile file_;
    LogFormat format_;
};

}  // namespace roombots::optim
