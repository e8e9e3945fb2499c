#pragma once
// Reading and writing configuration files (resources/roombot_config.dtd).
// Reading is strict: unknown elements and attributes, bad numbers, out-of-range values and
// dangling references are errors, each reported as file:line:column: message. A file with
// any error gives no configuration at all (never a half-loaded one). Saving is atomic.

#include "core/model/config.h"
#include "core/util/error.h"

#include <QByteArray>
#include <map>
#include <optional>
#include <vector>

namespace roombots::model {

/// The public identifier every written file names in its DOCTYPE.
extern const char* const kConfigPublicId;
/// The file format version this program reads and writes.
constexpr int kConfigVersion = 1;
/// The largest configuration file read [bytes].
constexpr qint64 kMaxConfigFileBytes = 64 << 20;

/// The outcome of reading a configuration: a config, or the problems found (never both).
struct ConfigReadResult {
    std::optional<RobotConfig> config;
    std::vector<Diagnostic> errors;
    /// Where each module and neuron of a config read is in the file (by id; "" for the root
    /// module; "<simulation>" and "<servo>" for those elements, where the file has them), so a
    /// later check can point at it.
    std::map<QString, Diagnostic> places;
    /// All errors, one "file:line:column: message" per line.
    QString errorText() const;
    /// message at the element of the module or neuron subject (the root module when subject
    /// is unknown).
    Diagnostic at(const QString& subject, const QString& message) const;
};

/// Reads and checks a configuration from bytes; fileName is used in messages only.
ConfigReadResult parseConfig(const QByteArray& data, const QString& fileName);
/// Reads and checks the configuration file at path.
ConfigReadResult readConfigFile(const QString& path);

/// The configuration as the text of a file (UTF-8, naming the DTD).
QByteArray writeConfig(const RobotConfig& config);
/// Writes the configuration atomically: on failure the old file is left as it was and
/// error says why.
bool saveConfigFile(const RobotConfig& config, const QString& path, QString* error);

}  // namespace roombots::model
