#include "core/optim/optimization_log.h"

#include "core/util/error.h"
#include "core/util/files.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLocale>
#include <cmath>

namespace roombots::optim {

namespace {

// shortest text that reads back as the same double; "nan", "inf", "-inf" for the others
QString number(double v) {
    if (std::isnan(v))
        return QStringLiteral("nan");
    if (std::isinf(v))
        return v > 0 ? QStringLiteral("inf") : QStringLiteral("-inf");
    return QString::number(v, 'g', QLocale::FloatingPointShortest);
}

QJsonValue json(double v) {
    return std::isfinite(v) ? QJsonValue(v) : QJsonValue();
}

}  // namespace

QString csvHeader(const ParameterSpace& space) {
    QStringList columns{QStringLiteral("iteration"), QStringLiteral("evaluations"),
                        QStringLiteral("best"),      QStringLiteral("mean"),
                        QStringLiteral("spread"),    QStringLiteral("failures")};
    // parameter names quoted when they hold separators or quotes
    for (const QString& name : space.names()) {
        if (name.contains(QLatin1Char(',')) || name.contains(QLatin1Char('"')))
            columns << QLatin1Char('"') +
                           QString(name).replace(QStringLiteral("\""), QStringLiteral("\"\"")) +
                           QLatin1Char('"');
        else
            columns << name;
    }
    return columns.join(QLatin1Char(','));
}

QString csvLine(const LogRow& row) {
    QStringList fields{QString::number(row.iteration),
                       QString::number(row.evaluations),
                       number(row.best),
                       number(row.mean),
                       number(row.spread),
                       QString::number(row.failures)};
    for (Eigen::Index i = 0; i < row.bestX.size(); ++i)
        fields << number(row.bestX[i]);
    return fields.join(QLatin1Char(','));
}

QString jsonLine(const LogRow& row) {
    QJsonArray x;
    for (Eigen::Index i = 0; i < row.bestX.size(); ++i)
        x.append(json(row.bestX[i]));
    const QJsonObject o{{QStringLiteral("iteration"), row.iteration},
                        {QStringLiteral("evaluations"), row.evaluations},
                        {QStringLiteral("best"), json(row.best)},
                        {QStringLiteral("mean"), json(row.mean)},
                        {QStringLiteral("spread"), json(row.spread)},
                        {QStringLiteral("failures"), row.failures},
                        {QStringLiteral("best_parameters"), x}};
    return QString::fromUtf8(QJsonDocument(o).toJson(QJsonDocument::Compact));
}

LogWriter::LogWriter(const QString& path, LogFormat format, const ParameterSpace& space)
    : path_(path), format_(format) {
    QString error;
    if (!openForStreaming(file_, path, &error))
        throw Error(QStringLiteral("cannot write the log: %1").arg(error));
    if (format_ == LogFormat::Csv) {
        file_.write((csvHeader(space) + QLatin1Char('\n')).toUtf8());
        file_.flush();
    }
}

LogFormat LogWriter::formatForPath(const QString& path) {
    const QString lower = path.toLower();
    if (lower.endsWith(QLatin1String(".jsonl")) || lower.endsWith(QLatin1String(".json")) ||
        lower.endsWith(QLatin1String(".ndjson")))
        return LogFormat::JsonLines;
    return LogFormat::Csv;
}

void LogWriter::write(const LogRow& row) {
    const QString line = format_ == LogFormat::Csv ? csvLine(row) : jsonLine(row);
    if (file_.write((line + QLatin1Char('\n')).toUtf8()) < 0 || !file_.flush())
        throw Error(QStringLiteral("%1: cannot write the log: %2").arg(path_, file_.errorString()));
}

}  // namespace roombots::optim
