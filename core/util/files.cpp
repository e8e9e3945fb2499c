#include "core/util/files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <QDir>
#include <QFileInfo>
#include <QSaveFile>
#include <cerrno>
#include <cstring>

namespace roombots {
namespace {

QString errnoText(int code) {
    return QString::fromLocal8Bit(std::strerror(code));
}

QString kindOf(mode_t mode) {
    if (S_ISREG(mode))
        return QStringLiteral("a regular file");
    if (S_ISDIR(mode))
        return QStringLiteral("a directory");
    if (S_ISFIFO(mode))
        return QStringLiteral("a FIFO");
    if (S_ISCHR(mode))
        return QStringLiteral("a character device");
    if (S_ISBLK(mode))
        return QStringLiteral("a block device");
    if (S_ISSOCK(mode))
        return QStringLiteral("a socket");
    return QStringLiteral("a special file");
}

// write(2) until done, across interruptions and short writes
bool writeAll(int fd, const QByteArray& bytes, int* code) {
    qint64 written = 0;
    while (written < bytes.size()) {
        const ssize_t n =
            ::write(fd, bytes.constData() + written, static_cast<size_t>(bytes.size() - written));
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0) {
            *code = n < 0 ? errno : ENOSPC;
            return false;
        }
        written += n;
    }
    return true;
}

// a character device or FIFO: written in place, never replaced
bool writeInPlace(const QString& path, mode_t mode, const QByteArray& bytes, QString* error) {
    const QByteArray name = QFile::encodeName(path);
    // O_NONBLOCK: opening a FIFO nobody reads fails (ENXIO) instead of waiting forever
    const int fd = ::open(name.constData(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        const int code = errno;
        if (code == ENXIO && S_ISFIFO(mode))
            *error =
                QStringLiteral("%1: cannot write: it is a FIFO and nothing reads it").arg(path);
        else
            *error = QStringLiteral("%1: cannot write: %2").arg(path, errnoText(code));
        return false;
    }
    // blocking writes from here on (a FIFO reader gets everything)
    const int flags = ::fcntl(fd, F_GETFL);
    if (flags >= 0)
        ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
    int code = 0;
    const bool ok = writeAll(fd, bytes, &code);
    if (::close(fd) != 0 && ok) {
        *error = QStringLiteral("%1: cannot write: %2").arg(path, errnoText(errno));
        return false;
    }
    if (!ok)
        *error = QStringLiteral("%1: cannot write: %2").arg(path, errnoText(code));
    return ok;
}

// the rename is only durable once the directory entry is on disk too
void syncDirectory(const QString& file) {
    const QByteArray dir = QFile::encodeName(QFileInfo(file).absolutePath());
    const int fd = ::open(dir.constData(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0) {
        ::fsync(fd);
        ::close(fd);
    }
}

bool replaceAtomically(const QString& path, const QByteArray& bytes, QString* error) {
    // unbuffered, so that a short write (disk full, file-size limit) is seen here: QSaveFile's
    // own buffered flush can miss one and commit a truncated file
    QSaveFile file(path);
    auto fail = [&](const QString& why) {
        *error = QStringLiteral("%1: cannot write: %2").arg(path, why);
        file.cancelWriting();
        return false;
    };
    if (!file.open(QIODevice::WriteOnly | QIODevice::Unbuffered)) {
        // (the new file is made beside the old one: say where it could not be made)
        const QString folder = QFileInfo(path).absolutePath();
        if (!QFileInfo(folder).isDir())
            return fail(QStringLiteral("the folder %1 does not exist").arg(folder));
        return fail(
            QStringLiteral("cannot create a file in %1: %2").arg(folder, file.errorString()));
    }
    qint64 written = 0;
    while (written < bytes.size()) {
        const qint64 n = file.write(bytes.constData() + written, bytes.size() - written);
        if (n <= 0)
            return fail(file.errorString());
        written += n;
    }
    if (file.size() != bytes.size())
        return fail(QStringLiteral("the file is shorter than what was written (disk full?)"));
    // commit() syncs the file before renaming it over the old one
    if (!file.commit())
        return fail(file.errorString());
    syncDirectory(QFileInfo(path).canonicalFilePath());
    return true;
}

}  // namespace

QString fileKind(const QString& path) {
    struct stat st {};
    if (::stat(QFile::encodeName(path).constData(), &st) != 0)
        return QStringLiteral("missing");
    return kindOf(st.st_mode);
}

bool writeFileSafely(const QString& path, const QByteArray& bytes, QString* error) {
    QString ignored;
    QString& why = error ? *error : ignored;
    if (path.isEmpty()) {
        why = QStringLiteral("cannot write: no file name");
        return false;
    }
    struct stat st {};
    if (::stat(QFile::encodeName(path).constData(), &st) == 0) {
        if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode))
            return writeInPlace(path, st.st_mode, bytes, &why);
        if (!S_ISREG(st.st_mode)) {
            why = QStringLiteral("%1: cannot write: it is %2").arg(path, kindOf(st.st_mode));
            return false;
        }
    }
    return replaceAtomically(path, bytes, &why);
}

bool openForStreaming(QFile& file, const QString& path, QString* error) {
    QString ignored;
    QString& why = error ? *error : ignored;
    struct stat st {};
    const QByteArray name = QFile::encodeName(path);
    int flags = O_WRONLY | O_CLOEXEC | O_NONBLOCK;
    if (::stat(name.constData(), &st) == 0) {
        if (!S_ISREG(st.st_mode) && !S_ISCHR(st.st_mode) && !S_ISFIFO(st.st_mode)) {
            why = QStringLiteral("%1: cannot write: it is %2").arg(path, kindOf(st.st_mode));
            return false;
        }
        if (S_ISREG(st.st_mode))
            flags |= O_TRUNC;
    } else {
        flags |= O_CREAT | O_TRUNC;
    }
    const int fd = ::open(name.constData(), flags, 0644);
    if (fd < 0) {
        const int code = errno;
        why = code == ENXIO
                  ? QStringLiteral("%1: cannot write: it is a FIFO and nothing reads it").arg(path)
                  : QStringLiteral("%1: cannot write: %2").arg(path, errnoText(code));
        return false;
    }
    const int now = ::fcntl(fd, F_GETFL);
    if (now >= 0)
        ::fcntl(fd, F_SETFL, now & ~O_NONBLOCK);
    if (!file.open(fd, QIODevice::WriteOnly | QIODevice::Text, QFileDevice::AutoCloseHandle)) {
        why = QStringLiteral("%1: cannot write: %2").arg(path, file.errorString());
        ::close(fd);
        return false;
    }
    return true;
}

std::optional<QByteArray> readRegularFile(const QString& path, qint64 maxBytes, QString* error) {
    QString ignored;
    QString& why = error ? *error : ignored;
    const QByteArray name = QFile::encodeName(path);
    // O_NONBLOCK: opening a FIFO does not wait for a writer; it is refused just below
    const int fd = ::open(name.constData(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        why = QStringLiteral("%1: cannot open: %2").arg(path, errnoText(errno));
        return std::nullopt;
    }
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        why = QStringLiteral("%1: cannot read: it is %2, not a regular file")
                  .arg(path, kindOf(st.st_mode));
        ::close(fd);
        return std::nullopt;
    }
    auto tooLarge = [&] {
        why = QStringLiteral("%1: the file is larger than %2")
                  .arg(path)
                  .arg(maxBytes >= (1 << 20) ? QStringLiteral("%1 MiB").arg(maxBytes >> 20)
                                             : QStringLiteral("%1 bytes").arg(maxBytes));
        ::close(fd);
        return std::nullopt;
    };
    if (st.st_size > maxBytes)
        return tooLarge();
    // read to the end, but never past the limit (the file may grow while it is read)
    QByteArray bytes;
    bytes.reserve(static_cast<int>(st.st_size));
    char chunk[64 * 1024];
    for (;;) {
        const ssize_t n = ::read(fd, chunk, sizeof chunk);
        if (n < 0 && errno == EINTR)
            continue;
        if (n < 0) {
            why = QStringLiteral("%1: cannot read: %2").arg(path, errnoText(errno));
            ::close(fd);
            return std::nullopt;
        }
        if (n == 0)
            break;
        if (bytes.size() + n > maxBytes)
            return tooLarge();
        bytes.append(chunk, static_cast<int>(n));
    }
    ::close(fd);
    return bytes;
}

}  // namespace roombots
