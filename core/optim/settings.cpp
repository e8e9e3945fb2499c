#include "core/optim/settings.h"

#include "core/util/error.h"

#include <QLocale>
#include <cmath>
#include <limits>

namespace roombots::optim {

SettingsReader::SettingsReader(const SettingsMap& map, const QString& context)
    : map_(map), context_(context) {}

const QString* SettingsReader::take(const QString& name) {
    used_ << name;
    const auto it = map_.constFind(name);
    return it == map_.constEnd() ? nullptr : &it.value();
}

namespace {

// strict number parsing, with the infinities spelled out
bool parseDouble(const QString& text, double* value) {
    const QString t = text.trimmed().toLower();
    if (t == QLatin1String("inf") || t == QLatin1String("+inf") || t == QLatin1String("infinity")) {
        *value = std::numeric_limits<double>::infinity();
        return true;
    }
    if (t == QLatin1String("-inf") || t == QLatin1String("-infinity")) {
        *value = -std::numeric_limits<double>::infinity();
        return true;
    }
    if (t == QLatin1String("nan") || t == QLatin1String("auto")) {
        *value = std::numeric_limits<double>::quiet_NaN();
        return true;
    }
    bool ok = false;
    *value = t.toDouble(&ok);
    return ok;
}

}  // namespace

void SettingsReader::read(const QString& name, double* value) {
    const QString* text = take(name);
    if (!text)
        return;
    if (!parseDouble(*text, value))
        settingError(context_, name, QStringLiteral("must be a number, got '%1'").arg(*text));
}

void SettingsReader::read(const QString& name, qint64* value) {
    const QString* text = take(name);
    if (!text)
        return;
    bool ok = false;
    const qint64 v = text->trimmed().toLongLong(&ok);
    if (!ok)
        settingError(context_, name, QStringLiteral("must be an integer, got '%1'").arg(*text));
    *value = v;
}

void SettingsReader::read(const QString& name, int* value) {
    qint64 v = *value;
    read(name, &v);
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
        settingError(context_, name, QStringLiteral("is out of range: %1").arg(v));
    *value = static_cast<int>(v);
}

void SettingsReader::read(const QString& name, bool* value) {
    const QString* text = take(name);
    if (!text)
        return;
    const QString t = text->trimmed().toLower();
    if (t == QLatin1String("true") || t == QLatin1String("1") || t == QLatin1String("yes") ||
        t == QLatin1String("on"))
        *value = true;
    else if (t == QLatin1String("false") || t == QLatin1String("0") || t == QLatin1String("no") ||
             t == QLatin1String("off"))
        *value = false;
    else
        settingError(context_, name, QStringLiteral("must be true or false, got '%1'").arg(*text));
}

void SettingsReader::read(const QString& name, QString* value) {
    const QString* text = take(name);
    if (text)
        *value = text->trimmed();
}

void SettingsReader::rejectUnknown() const {
    QStringList unknown;
    for (auto it = map_.constBegin(); it != map_.constEnd(); ++it)
        if (!used_.contains(it.key()))
            unknown << it.key();
    if (unknown.isEmpty())
        return;
    QStringList known = used_;
    known.sort();
    throw Error(QStringLiteral("%1: unknown setting%2 '%3'; the known settings are: %4")
                    .arg(context_, unknown.size() > 1 ? QStringLiteral("s") : QString(),
                         unknown.join(QStringLiteral("', '")), known.join(QStringLiteral(", "))),
                unknown.first());
}

QString formatSetting(double value) {
    if (std::isnan(value))
        return QStringLiteral("auto");
    if (std::isinf(value))
        return value > 0 ? QStringLiteral("inf") : QStringLiteral("-inf");
    return QString::number(value, 'g', QLocale::FloatingPointShortest);
}

QString formatSetting(bool value) {
    return value ? QStringLiteral("true") : QStringLiteral("false");
}

void settingError(const QString& context, const QString& name, const QString& problem) {
    throw Error(QStringLiteral("%1: setting '%2' %3").arg(context, name, problem), name);
}

}  // namespace roombots::optim
