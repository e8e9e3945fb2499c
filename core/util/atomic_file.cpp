#include "core/util/atomic_file.h"

#include <QSaveFile>

namespace roombots {

bool writeFileAtomically(const QString& path, const QByteArray& bytes, QString* error) {
    // unbuffered, so that a short write (disk full, file-size limit) is seen here: QSaveFile's
    // own buffered flush can miss one and commit a truncated file
    QSaveFile file(path);
    auto fail = [&](const QString& why) {
        if (error)
            *error = QStringLiteral("%1: cannot write: %2").arg(path, why);
        file.cancelWriting();
        return false;
    };
    if (!file.open(QIODevice::WriteOnly | QIODevice::Unbuffered))
        return fail(file.errorString());
    qint64 written = 0;
    while (written < bytes.size()) {
        const qint64 n = file.write(bytes.constData() + written, bytes.size() - written);
        if (n <= 0)
            return fail(file.errorString());
        written += n;
    }
    if (file.size() != bytes.size())
        return fail(QStringLiteral("the file is shorter than what was written (disk full?)"));
    if (!file.commit())
        return fail(file.errorString());
    return true;
}

}  // namespace roombots
