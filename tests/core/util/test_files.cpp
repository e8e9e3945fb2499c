// Safe reads and writes: regular files replaced atomically, devices and FIFOs never replaced,
// nothing that blocks or grows without bound.

#include "core/util/files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QTemporaryDir>
#include <QTest>
#include <thread>

using namespace roombots;

namespace {

QByteArray contentOf(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

// a character device node in dir (the kernel's /dev/null or /dev/full), or empty where the
// process may not make device nodes
QString makeDevice(const QTemporaryDir& dir, const char* name, unsigned minor) {
    const QString path = dir.filePath(QString::fromLatin1(name));
    if (::mknod(QFile::encodeName(path).constData(), S_IFCHR | 0666, makedev(1, minor)) != 0)
        return QString();
    return path;
}

}  // namespace

class TestFiles : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void replacesARegularFile() {
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("a.xml"));
        QString error;
        QVERIFY2(writeFileSafely(path, "first", &error), qPrintable(error));
        QVERIFY2(writeFileSafely(path, "second", &error), qPrintable(error));
        QCOMPARE(contentOf(path), QByteArray("second"));
        // no temporary file left next to it
        QCOMPARE(QDir(dir.path()).entryList(QDir::Files | QDir::Hidden).size(), 1);
    }

    void followsSymbolicLinks() {
        QTemporaryDir dir;
        const QString target = dir.filePath(QStringLiteral("target.xml"));
        const QString link = dir.filePath(QStringLiteral("link.xml"));
        QVERIFY(writeFileSafely(target, "old", nullptr));
        QVERIFY(QFile::link(target, link));
        QString error;
        QVERIFY2(writeFileSafely(link, "new", &error), qPrintable(error));
        QVERIFY(QFileInfo(link).isSymLink());
        QCOMPARE(contentOf(target), QByteArray("new"));
    }

    void writesADeviceInPlace() {
        QTemporaryDir dir;
        const QString null = makeDevice(dir, "null", 3);
        if (null.isEmpty())
            QSKIP("this process may not make device nodes");
        QString error;
        QVERIFY2(writeFileSafely(null, "anything", &error), qPrintable(error));
        struct stat st {};
        QCOMPARE(::stat(QFile::encodeName(null).constData(), &st), 0);
        QVERIFY2(S_ISCHR(st.st_mode), "the device node must still be a device");
    }

    void aFullDeviceIsAnErrorAndStaysADevice() {
        QTemporaryDir dir;
        const QString full = makeDevice(dir, "full", 7);
        if (full.isEmpty())
            QSKIP("this process may not make device nodes");
        QString error;
        QVERIFY(!writeFileSafely(full, QByteArray(4096, 'x'), &error));
        QVERIFY2(error.startsWith(full) && error.contains(QStringLiteral("space")),
                 qPrintable(error));
        struct stat st {};
        QCOMPARE(::stat(QFile::encodeName(full).constData(), &st), 0);
        QVERIFY(S_ISCHR(st.st_mode));
        // the streaming open works on it too, and its writes fail
        QFile stream;
        QVERIFY2(openForStreaming(stream, full, &error), qPrintable(error));
        QVERIFY(!(stream.write(QByteArray(4096, 'x')) == 4096 && stream.flush()));
    }

    void aFifoNobodyReadsIsAnErrorNotAHang() {
        QTemporaryDir dir;
        const QString fifo = dir.filePath(QStringLiteral("pipe"));
        QCOMPARE(::mkfifo(QFile::encodeName(fifo).constData(), 0600), 0);
        QString error;
        QVERIFY(!writeFileSafely(fifo, "data", &error));
        QVERIFY2(error.contains(QStringLiteral("nothing reads it")), qPrintable(error));
        QFile stream;
        QVERIFY(!openForStreaming(stream, fifo, &error));
        QVERIFY2(error.contains(QStringLiteral("nothing reads it")), qPrintable(error));
        QVERIFY(QFileInfo(fifo).exists() && !QFileInfo(fifo).isFile());
    }

    void aFifoWithAReaderGetsEverything() {
        QTemporaryDir dir;
        const QString fifo = dir.filePath(QStringLiteral("pipe"));
        QCOMPARE(::mkfifo(QFile::encodeName(fifo).constData(), 0600), 0);
        // the reader opens without blocking, so the writer finds it there
        const int fd = ::open(QFile::encodeName(fifo).constData(), O_RDONLY | O_NONBLOCK);
        QVERIFY(fd >= 0);
        const QByteArray bytes(200 * 1024, 'r');  // more than a pipe holds
        QByteArray received;
        std::thread reader([&] {
            char chunk[8192];
            for (int idle = 0; idle < 2000 && received.size() < bytes.size();) {
                const ssize_t n = ::read(fd, chunk, sizeof chunk);
                if (n > 0)
                    received.append(chunk, int(n));
                else {
                    ++idle;
                    ::usleep(1000);
                }
            }
        });
        QString error;
        const bool ok = writeFileSafely(fifo, bytes, &error);
        reader.join();
        ::close(fd);
        QVERIFY2(ok, qPrintable(error));
        QCOMPARE(received, bytes);
    }

    void refusesDirectories() {
        QTemporaryDir dir;
        QString error;
        QVERIFY(!writeFileSafely(dir.path(), "x", &error));
        QVERIFY2(error.contains(QStringLiteral("a directory")), qPrintable(error));
        QVERIFY(!readRegularFile(dir.path(), 100, &error));
        QVERIFY2(error.contains(QStringLiteral("a directory")), qPrintable(error));
    }

    // a file that cannot be made says where: a missing folder, or one that takes no files
    void saysWhereAFileCannotBeMade() {
        QTemporaryDir dir;
        QString error;
        const QString missing = dir.filePath(QStringLiteral("no/such/folder/x.xml"));
        QVERIFY(!writeFileSafely(missing, "x", &error));
        QVERIFY2(error.contains(QStringLiteral("the folder ") +
                                dir.filePath(QStringLiteral("no/such/folder")) +
                                QStringLiteral(" does not exist")),
                 qPrintable(error));
        QVERIFY(!writeFileSafely(QStringLiteral("/proc/roombots-test.xml"), "x", &error));
        QVERIFY2(error.contains(QStringLiteral("cannot create a file in /proc")),
                 qPrintable(error));
        QVERIFY(!QFile::exists(QStringLiteral("/proc/roombots-test.xml")));
    }

    void readsRegularFilesWithinTheLimit() {
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("r.txt"));
        QVERIFY(writeFileSafely(path, "0123456789", nullptr));
        QString error;
        const auto bytes = readRegularFile(path, 10, &error);
        QVERIFY2(bytes, qPrintable(error));
        QCOMPARE(*bytes, QByteArray("0123456789"));
        QVERIFY(!readRegularFile(path, 9, &error));
        QVERIFY2(error.startsWith(path) && error.contains(QStringLiteral("larger than 9 bytes")),
                 qPrintable(error));
        QVERIFY(!readRegularFile(dir.filePath(QStringLiteral("missing")), 10, &error));
        QVERIFY2(error.contains(QStringLiteral("cannot open")), qPrintable(error));
    }

    void refusesFifosAndDevicesWithoutBlocking() {
        QTemporaryDir dir;
        const QString fifo = dir.filePath(QStringLiteral("pipe"));
        QCOMPARE(::mkfifo(QFile::encodeName(fifo).constData(), 0600), 0);
        QString error;
        QVERIFY(!readRegularFile(fifo, 1 << 20, &error));
        QVERIFY2(error.contains(QStringLiteral("a FIFO, not a regular file")), qPrintable(error));
        // /dev/zero would never end
        QVERIFY(!readRegularFile(QStringLiteral("/dev/zero"), 1 << 20, &error));
        QVERIFY2(error.contains(QStringLiteral("a character device")), qPrintable(error));
        QCOMPARE(fileKind(fifo), QStringLiteral("a FIFO"));
        QCOMPARE(fileKind(dir.filePath(QStringLiteral("nothing"))), QStringLiteral("missing"));
    }
};

QTEST_GUILESS_MAIN(TestFiles)
#include "test_files.moc"
