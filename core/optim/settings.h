#pragma once
// Optimizer settings given as text (name -> value), as the XML <optimizer><setting name=".."
// value=".."/> elements and the CLI's --set give them. SettingsReader parses them into the
// typed settings structs, naming the setting in every error, and rejects unknown names.

#include <QMap>
#include <QString>
#include <QStringList>
#include <QtGlobal>

namespace roombots::optim {

/// Settings as text, by name. Ordered, so that writing them out is deterministic.
using SettingsMap = QMap<QString, QString>;

/// Reads typed values out of a SettingsMap; every error is a roombots::Error naming the
/// setting, the expected form and the value given.
class SettingsReader {
public:
    /// Reads from map; context prefixes messages (e.g. "pso").
    SettingsReader(const SettingsMap& map, const QString& context);

    /// Sets value from the setting name when present; throws when it is no number.
    void read(const QString& name, double* value);
    /// Sets value from an integer setting name when present.
    void read(const QString& name, int* value);
    /// Sets value from an integer setting name when present.
    void read(const QString& name, qint64* value);
    /// Sets value from a boolean setting name (true/false/1/0/yes/no/on/off) when present.
    void read(const QString& name, bool* value);
    /// Sets value from a setting name when present (any text).
    void read(const QString& name, QString* value);

    /// Throws naming every setting of the map that no read() asked for.
    void rejectUnknown() const;

private:
    const QString* take(const QString& name);

    SettingsMap map_;
    QString context_;
    QStringList used_;
};

/// Formats a double so that reading it back gives the same value ("inf", "-inf", "nan" too).
QString formatSetting(double value);
/// Formats a boolean as "true" or "false".
QString formatSetting(bool value);

/// Throws a roombots::Error "<context>: setting '<name>' <problem>", with name as its subject.
[[noreturn]] void settingError(const QString& context, const QString& name, const QString& problem);

}  // namespace roombots::optim
