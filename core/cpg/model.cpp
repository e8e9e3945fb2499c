#include "core/cpg/model.h"

#include <cmath>

namespace roombots::cpg {

double toSiFactor(ParamUnit unit) {
    switch (unit) {
        case ParamUnit::Degree:
            return kPi / 180.0;
        case ParamUnit::Hertz:
            return 2.0 * kPi;
        case ParamUnit::None:
            break;
    }
    return 1.0;
}

QString unitSymbol(ParamUnit unit) {
    switch (unit) {
        case ParamUnit::Degree:
            return QStringLiteral("deg");
        case ParamUnit::Hertz:
            return QStringLiteral("Hz");
        case ParamUnit::None:
            break;
    }
    return QString();
}

namespace {

// a parameter name list "a, b, c"
QString nameList(const std::vector<ParamInfo>& infos) {
    QStringList names;
    for (const ParamInfo& p : infos)
        names << p.name;
    return names.join(QStringLiteral(", "));
}

int indexIn(const std::vector<ParamInfo>& infos, const QString& name) {
    for (size_t i = 0; i < infos.size(); ++i)
        if (infos[i].name == name)
            return int(i);
    return -1;
}

}  // namespace

int Model::neuronParamIndex(const QString& name) const {
    return indexIn(neuronParams(), name);
}

int Model::linkParamIndex(const QString& name) const {
    return indexIn(linkParams(), name);
}

QString Model::neuronParamList() const {
    return nameList(neuronParams());
}

QString Model::linkParamList() const {
    return nameList(linkParams());
}

QString checkParamValue(const ParamInfo& info, double v) {
    const QString unit = unitSymbol(info.unit);
    const QString suffix = unit.isEmpty() ? QString() : QStringLiteral(" ") + unit;
    // finite values only
    if (!std::isfinite(v))
        return QStringLiteral("must be a finite number, got %1").arg(v);
    // range
    if (info.minExclusive ? !(v > info.min) : !(v >= info.min))
        return QStringLiteral("must be %1 %2%3, got %4%3")
            .arg(info.minExclusive ? QStringLiteral(">") : QStringLiteral(">="))
            .arg(info.min)
            .arg(suffix)
            .arg(v);
    if (!(v <= info.max))
        return QStringLiteral("must be <= %1%2, got %3%2").arg(info.max).arg(suffix).arg(v);
    // whole numbers
    if (info.integer && v != std::floor(v))
        return QStringLiteral("must be a whole number, got %1").arg(v);
    return QString();
}

}  // namespace roombots::cpg
