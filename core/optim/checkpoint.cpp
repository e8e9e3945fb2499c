#include "core/optim/checkpoint.h"

#include "core/util/files.h"

#include "core/optim/factory.h"
#include "core/util/error.h"

#include <QCryptographicHash>
#include <QDataStream>
#include <QFile>

namespace roombots::optim {

namespace {

constexpr quint32 kMagic = 0x52424f43;  // "RBOC"
// far above what any bounded setting needs (core/optim/settings.h)
constexpr qint64 kMaxCheckpointBytes = 256 * 1024 * 1024;

// the identity block that save() writes first, read ahead to build the right optimizer
struct Identity {
    QString algorithm;
    SettingsMap algorithmSettings, commonSettings;
    ParameterSpace space;
    quint64 seed = 0;
};

bool readIdentity(const QByteArray& payload, Identity* id) {
    QDataStream in(payload);
    in.setVersion(QDataStream::Qt_5_15);
    quint32 stateMagic = 0;
    in >> stateMagic >> id->algorithm >> id->algorithmSettings >> id->commonSettings >> id->space >>
        id->seed;
    return in.status() == QDataStream::Ok;
}

}  // namespace

QByteArray serializeOptimizer(const Optimizer& optimizer) {
    // payload, then the framed file
    QByteArray payload;
    {
        QDataStream out(&payload, QIODevice::WriteOnly);
        out.setVersion(QDataStream::Qt_5_15);
        optimizer.save(out);
    }
    QByteArray bytes;
    QDataStream out(&bytes, QIODevice::WriteOnly);
    out.setVersion(QDataStream::Qt_5_15);
    out << kMagic << kCheckpointVersion << payload
        << QCryptographicHash::hash(payload, QCryptographicHash::Sha256);
    return bytes;
}

std::unique_ptr<Optimizer> deserializeOptimizer(const QByteArray& bytes) {
    // the frame: magic, version, checksum
    QDataStream in(bytes);
    in.setVersion(QDataStream::Qt_5_15);
    quint32 magic = 0, version = 0;
    in >> magic >> version;
    if (in.status() != QDataStream::Ok || magic != kMagic)
        throw Error(QStringLiteral("not an optimizer checkpoint"));
    if (version != kCheckpointVersion)
        throw Error(QStringLiteral("checkpoint format version %1 is not supported (this build "
                                   "reads version %2)")
                        .arg(version)
                        .arg(kCheckpointVersion));
    QByteArray payload, hash;
    in >> payload >> hash;
    if (in.status() != QDataStream::Ok)
        throw Error(QStringLiteral("the checkpoint is truncated"));
    if (hash != QCryptographicHash::hash(payload, QCryptographicHash::Sha256))
        throw Error(QStringLiteral("the checkpoint is corrupt (checksum mismatch)"));

    // an optimizer with the stored identity, then its state
    Identity id;
    if (!readIdentity(payload, &id))
        throw Error(QStringLiteral("the checkpoint is corrupt (unreadable header)"));
    SettingsMap settings = id.commonSettings;
    for (auto it = id.algorithmSettings.constBegin(); it != id.algorithmSettings.constEnd(); ++it)
        settings[it.key()] = it.value();
    std::unique_ptr<Optimizer> optimizer = makeOptimizer(id.algorithm, id.space, settings, id.seed);
    QDataStream state(payload);
    state.setVersion(QDataStream::Qt_5_15);
    optimizer->load(state);
    if (state.status() != QDataStream::Ok || !state.atEnd())
        throw Error(QStringLiteral("the checkpoint is corrupt (bad %1 state)").arg(id.algorithm));
    return optimizer;
}

void saveCheckpoint(const Optimizer& optimizer, const QString& path) {
    QString error;
    if (!writeFileSafely(path, serializeOptimizer(optimizer), &error))
        throw Error(QStringLiteral("checkpoint not saved: %1").arg(error));
}

std::unique_ptr<Optimizer> loadCheckpoint(const QString& path) {
    QString error;
    const std::optional<QByteArray> bytes = readRegularFile(path, kMaxCheckpointBytes, &error);
    if (!bytes)
        throw Error(error);  // (it names the file)
    try {
        return deserializeOptimizer(*bytes);
    } catch (const Error& e) {
        throw Error(QStringLiteral("%1: %2").arg(path, e.message()));
    }
}

QStringList bindingDifferences(const SettingsMap& saved, const SettingsMap& now) {
    QStringList out;
    const auto describe = [](const QString& name, const QString& was, const QString& is) {
        if (name == QLatin1String("objective"))
            return QStringLiteral("the design (robot, CPG or parameter ranges)");
        return QStringLiteral("%1 %2 -> %3")
            .arg(name, was.isEmpty() ? QStringLiteral("(none)") : was,
                 is.isEmpty() ? QStringLiteral("(none)") : is);
    };
    QStringList names = saved.keys() + now.keys();
    names.removeDuplicates();
    names.sort();
    // the readable settings; the design's hash only when they agree (it covers the whole file,
    // so it differs with them and cannot tell whether the design differs too)
    const QString objective = QStringLiteral("objective");
    names.removeAll(objective);
    for (const QString& name : names) {
        const QString was = saved.value(name), is = now.value(name);
        if (was != is)
            out << describe(name, was, is);
    }
    if (out.isEmpty() && saved.value(objective) != now.value(objective))
        out << describe(objective, saved.value(objective), now.value(objective));
    return out;
}

}  // namespace roombots::optim
