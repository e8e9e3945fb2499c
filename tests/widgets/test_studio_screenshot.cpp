// roombots-studio --screenshot under xvfb-run: the 3D view must have drawn the robot, the
// ground grid, and the legend naming the role colours.
#include <QImage>
#include <QProcess>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

class TestStudioScreenshot : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void drawsTheQuadruped() {
        const QString xvfb = QStandardPaths::findExecutable(QStringLiteral("xvfb-run"));
        if (xvfb.isEmpty())
            QSKIP("xvfb-run is not installed");
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        const QString out = dir.filePath(QStringLiteral("quadruped.png"));

        // the studio on a real (virtual) X display, not on the tests' offscreen platform
        QProcess studio;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.remove(QStringLiteral("QT_QPA_PLATFORM"));
        env.remove(QStringLiteral("ROOMBOTS_NO_3D"));
        studio.setProcessEnvironment(env);
        studio.setProcessChannelMode(QProcess::MergedChannels);
        studio.start(xvfb, {QStringLiteral("-a"), QStringLiteral("-s"),
                            QStringLiteral("-screen 0 1280x1024x24"),
                            QStringLiteral(ROOMBOTS_STUDIO), QStringLiteral("--screenshot"), out,
                            QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")});
        QVERIFY(studio.waitForStarted());
        QVERIFY2(studio.waitForFinished(120000), "the studio did not exit");
        const QString log = QString::fromLocal8Bit(studio.readAll());
        QVERIFY2(studio.exitStatus() == QProcess::NormalExit && studio.exitCode() == 0,
                 qPrintable(log));

        // the widgets are grey; the robot's parts and face markers are strongly coloured,
        // so coloured pixels are the robot drawn in the 3D view's area
        QImage image(out);
        QVERIFY2(!image.isNull(), qPrintable(log));
        QVERIFY2(image.width() >= 1024 && image.height() >= 700,
                 qPrintable(QStringLiteral("%1x%2").arg(image.width()).arg(image.height())));
        qint64 coloured = 0, colouredInCentre = 0;
        const QRect centre(image.width() / 4, image.height() / 5, image.width() / 2,
                           image.height() * 3 / 5);
        for (int y = 0; y < image.height(); ++y)
            for (int x = 0; x < image.width(); ++x) {
                const QColor c = image.pixelColor(x, y);
                const int spread = std::max({c.red(), c.green(), c.blue()}) -
                                   std::min({c.red(), c.green(), c.blue()});
                if (spread > 60) {
                    ++coloured;
                    if (centre.contains(x, y))
                        ++colouredInCentre;
                }
            }
        const qint64 total = qint64(image.width()) * image.height();
        QVERIFY2(coloured > total / 50, qPrintable(QString::number(coloured)));
        // the drawing sits in the middle of the window, framed
        QVERIFY(colouredInCentre > coloured * 8 / 10);

        // the grid: its lines are drawn unlit in their own colours (minor every 10 cm, major
        // every metre); the legend: a swatch of the body and of the effector colour
        auto count = [&image](const QColor& c) {
            qint64 n = 0;
            for (int y = 0; y < image.height(); ++y)
                for (int x = 0; x < image.width(); ++x)
                    n += image.pixelColor(x, y).rgb() == c.rgb();
            return n;
        };
        const qint64 minorGrid = count(QColor(200, 204, 210));
        const qint64 majorGrid = count(QColor(150, 156, 165));
        QVERIFY2(minorGrid > 1000 && majorGrid > 50,
                 qPrintable(QStringLiteral("grid pixels %1, %2").arg(minorGrid).arg(majorGrid)));
        const qint64 body = count(QColor(52, 101, 164));
        const qint64 effector = count(QColor(206, 92, 0));
        QVERIFY2(body >= 30 && effector >= 30,
                 qPrintable(QStringLiteral("legend swatches %1, %2").arg(body).arg(effector)));
    }
};

QTEST_MAIN(TestStudioScreenshot)
#include "test_studio_screenshot.moc"
