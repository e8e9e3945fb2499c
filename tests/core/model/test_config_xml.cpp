// Reading and writing configuration files: round trips, the DTD, located errors, atomic saves.
#include "core/model/config_xml.h"
#include "core/model/parameters.h"

#include <sys/resource.h>
#include <QDir>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>
#include <csignal>

using namespace roombots::model;

namespace {

QStringList exampleConfigs() {
    QStringList paths;
    for (const QString& f :
         QDir(QStringLiteral(ROOMBOTS_CONFIGS_DIR)).entryList({QStringLiteral("*.xml")}))
        paths << QStringLiteral(ROOMBOTS_CONFIGS_DIR "/") + f;
    return paths;
}

// the errors of parsing text, or an empty list if it parsed
QString errorsOf(const QByteArray& text) {
    const ConfigReadResult r = parseConfig(text, QStringLiteral("t.xml"));
    if (r.config)
        return QString();
    return r.errorText();
}

QByteArray minimal(const QByteArray& moduleBody, const QByteArray& extra = QByteArray()) {
    return "<?xml version=\"1.0\"?>\n<roombot_config version=\"1\">\n<module_tree>\n<module "
           "id=\"m\">" +
           moduleBody + "</module>\n</module_tree>\n" + extra + "</roombot_config>\n";
}

}  // namespace

class TestConfigXml : public QObject {
    Q_OBJECT
private Q_SLOTS:
    // a file that gives no settle_time measures from rest; "auto" and times read and write back
    void settleTimeAutoByDefault() {
        const ConfigReadResult none = parseConfig(minimal(""), QStringLiteral("m.xml"));
        QVERIFY2(none.config, qPrintable(none.errorText()));
        QVERIFY(none.config->simulation.settleAuto);
        QVERIFY(writeConfig(*none.config).contains("settle_time=\"auto\""));
        const ConfigReadResult timed =
            parseConfig(minimal("", "<parameter><simulation settle_time=\"2\"/></parameter>\n"),
                        QStringLiteral("m.xml"));
        QVERIFY2(timed.config, qPrintable(timed.errorText()));
        QVERIFY(!timed.config->simulation.settleAuto);
        QCOMPARE(timed.config->simulation.settleTime, 2.0);
        const ConfigReadResult back =
            parseConfig(writeConfig(*none.config), QStringLiteral("back.xml"));
        QVERIFY(back.config && back.config->simulation == none.config->simulation);
        const ConfigReadResult bad =
            parseConfig(minimal("", "<parameter><simulation settle_time=\"soon\"/></parameter>\n"),
                        QStringLiteral("m.xml"));
        QVERIFY(!bad.config);
        QVERIFY2(bad.errorText().contains(QStringLiteral("settle_time")),
                 qPrintable(bad.errorText()));
    }

    void everyConfigLoads_data() {
        QTest::addColumn<QString>("path");
        for (const QString& p : exampleConfigs())
            QTest::newRow(qPrintable(QFileInfo(p).fileName())) << p;
    }
    void everyConfigLoads() {
        QFETCH(QString, path);
        const ConfigReadResult r = readConfigFile(path);
        QVERIFY2(r.config, qPrintable(r.errorText()));
        QVERIFY(!r.config->description.isEmpty());  // each file says what it is
        QVERIFY(r.config->design.check().ok());
    }

    void roundTripIsLossless_data() { everyConfigLoads_data(); }
    void roundTripIsLossless() {
        QFETCH(QString, path);
        const ConfigReadResult first = readConfigFile(path);
        QVERIFY(first.config);
        const QByteArray written = writeConfig(*first.config);
        const ConfigReadResult second = parseConfig(written, path);
        QVERIFY2(second.config, qPrintable(second.errorText()));
        QVERIFY(*first.config == *second.config);
        QCOMPARE(writeConfig(*second.config), written);
    }

    void examplesAreWhatTheWriterWrites_data() { everyConfigLoads_data(); }
    void examplesAreWhatTheWriterWrites() {
        QFETCH(QString, path);
        QFile f(path);
        QVERIFY(f.open(QIODevice::ReadOnly));
        const ConfigReadResult r = readConfigFile(path);
        QVERIFY(r.config);
        QCOMPARE(writeConfig(*r.config), f.readAll());
    }

    void writtenFilesValidateAgainstTheDtd_data() { everyConfigLoads_data(); }
    void writtenFilesValidateAgainstTheDtd() {
        QFETCH(QString, path);
        const ConfigReadResult r = readConfigFile(path);
        QVERIFY(r.config);
        QTemporaryDir dir;
        const QString out = dir.filePath(QStringLiteral("copy.xml"));
        QString error;
        QVERIFY2(saveConfigFile(*r.config, out, &error), qPrintable(error));
        QProcess xmllint;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert(QStringLiteral("XML_CATALOG_FILES"),
                   QStringLiteral(ROOMBOTS_RESOURCES_DIR "/catalog.xml"));
        xmllint.setProcessEnvironment(env);
        xmllint.start(
            QStringLiteral("xmllint"),
            {QStringLiteral("--valid"), QStringLiteral("--noout"), QStringLiteral("--nonet"), out});
        QVERIFY2(xmllint.waitForFinished(30000), "xmllint (libxml2-utils) must be installed");
        QVERIFY2(xmllint.exitCode() == 0, xmllint.readAllStandardError().constData());
    }

    void dtdRejectsWhatTheReaderRejects() {
        // the DTD is not decoration: xmllint catches a structural error too
        QTemporaryDir dir;
        const QString out = dir.filePath(QStringLiteral("bad.xml"));
        QFile f(out);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(
            "<?xml version=\"1.0\"?>\n<!DOCTYPE roombot_config PUBLIC \"-//Roombots Studio//DTD "
            "Roombot Config "
            "1//EN\" \"roombot_config.dtd\">\n<roombot_config version=\"1\"><module_tree><module "
            "id=\"m\">"
            "<wheel/></module></module_tree></roombot_config>\n");
        f.close();
        QProcess xmllint;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert(QStringLiteral("XML_CATALOG_FILES"),
                   QStringLiteral(ROOMBOTS_RESOURCES_DIR "/catalog.xml"));
        xmllint.setProcessEnvironment(env);
        xmllint.start(
            QStringLiteral("xmllint"),
            {QStringLiteral("--valid"), QStringLiteral("--noout"), QStringLiteral("--nonet"), out});
        QVERIFY(xmllint.waitForFinished(30000));
        QVERIFY(xmllint.exitCode() != 0);
        QVERIFY(!readConfigFile(out).config);
    }

    // a file with a byte order mark reads as without (UTF-8, UTF-16 either way)
    void byteOrderMarksAreRead() {
        const QByteArray text = minimal("");
        const ConfigReadResult plain = parseConfig(text, QStringLiteral("m.xml"));
        QVERIFY2(plain.config, qPrintable(plain.errorText()));
        const QString unicode = QString::fromUtf8(text);
        const QByteArray utf16le =
            QByteArray("\xFF\xFE") +
            QByteArray(reinterpret_cast<const char*>(unicode.utf16()), unicode.size() * 2);
        for (const QByteArray& bytes : {QByteArray("\xEF\xBB\xBF") + text, utf16le}) {
            const ConfigReadResult r = parseConfig(bytes, QStringLiteral("m.xml"));
            QVERIFY2(r.config, qPrintable(r.errorText()));
            QVERIFY(*r.config == *plain.config);
        }
    }

    void simulationSettingsAreRead() {
        const ConfigReadResult r = parseConfig(
            minimal("",
                    "<parameter><simulation contact_stiffness=\"2e5\" contact_damping=\"300\" "
                    "trials=\"4\" solver_iterations=\"30\" idle_joints=\"rigid\"/>"
                    "</parameter>\n"),
            QStringLiteral("t.xml"));
        QVERIFY2(r.config, qPrintable(r.errorText()));
        QCOMPARE(r.config->simulation.contactStiffness, 2e5);
        QCOMPARE(r.config->simulation.contactDamping, 300.0);
        QCOMPARE(r.config->simulation.trials, 4);
        QCOMPARE(r.config->simulation.solverIterations, 30);
        QCOMPARE(r.config->simulation.idleJoints, IdleJoints::Rigid);
        const ConfigReadResult back = parseConfig(writeConfig(*r.config), QStringLiteral("t.xml"));
        QVERIFY(back.config && back.config->simulation == r.config->simulation);
    }

    // the closed choices: the file's names, the enums, back; nothing else is one
    void choicesHaveTheirFileNames() {
        QCOMPARE(choiceName(Solver::Exact), QStringLiteral("exact"));
        QCOMPARE(choiceNames<Solver>(),
                 (QStringList{QStringLiteral("quickstep"), QStringLiteral("exact")}));
        QCOMPARE(choiceFromName<IdleJoints>(QStringLiteral("rigid")), IdleJoints::Rigid);
        QCOMPARE(choiceFromName<ServoController>(QStringLiteral("pid")), ServoController::Pid);
        QVERIFY(!choiceFromName<ServoController>(QStringLiteral("PID")));
        for (const QString& name : choiceNames<ServoController>())
            QCOMPARE(choiceName(*choiceFromName<ServoController>(name)), name);
        const ConfigReadResult r =
            parseConfig(minimal("", "<parameter><servo controller=\"pd\"/></parameter>\n"),
                        QStringLiteral("t.xml"));
        QVERIFY(!r.config);
        QVERIFY2(r.errorText().contains(QStringLiteral("must be one of p, pid, got 'pd'")),
                 qPrintable(r.errorText()));
    }

    void errorsAreLocated_data() {
        QTest::addColumn<QByteArray>("text");
        QTest::addColumn<QString>("expected");
        QTest::newRow("unknown element") << minimal("<wheel/>")
                                         << "t.xml:4:"
                                            "|unknown element <wheel> in <module>";
        QTest::newRow("unknown attribute")
            << minimal("<joints j0=\"1\" j9=\"2\"/>") << "t.xml:4:|unknown attribute 'j9'";
        QTest::newRow("not a number")
            << minimal("<joints j0=\"abc\"/>") << "t.xml:4:|'j0' must be a finite number";
        QTest::newRow("nan") << minimal("<joints j0=\"nan\"/>") << "t.xml:4:|finite number";
        QTest::newRow("huge") << minimal("<joints j0=\"1e400\"/>") << "t.xml:4:|finite number";
        QTest::newRow("out of range")
            << minimal("", "<parameter><simulation time_step=\"5\"/></parameter>\n")
            << "t.xml:6:|'time_step' = 5 is out of range";
        QTest::newRow("no trials")
            << minimal("", "<parameter><simulation trials=\"0\"/></parameter>\n")
            << "t.xml:6:|'trials' must be an integer in [1, 1000], got '0'";
        QTest::newRow("idle joints")
            << minimal("", "<parameter><simulation idle_joints=\"stiff\"/></parameter>\n")
            << "t.xml:6:|'idle_joints' must be one of servo, rigid, got 'stiff'";
        QTest::newRow("unknown face")
            << minimal("<module id=\"c\"><connection parent_face=\"C+q\" face=\"A-x\"/></module>")
            << "t.xml:4:|unknown parent_face 'C+q'";
        QTest::newRow("bad rotation") << minimal(
                                             "<module id=\"c\"><connection parent_face=\"A-x\" "
                                             "face=\"A-x\" rotation=\"45\"/></module>")
                                      << "t.xml:4:|'rotation' must be one of 0, 90, 180, 270";
        QTest::newRow("duplicate id")
            << minimal("<module id=\"m\"><connection parent_face=\"A-x\" face=\"A-x\"/></module>")
            << "t.xml:4:|id 'm' is already used";
        // modules and neurons share one id space (the format declares both as XML IDs)
        QTest::newRow("module id equal to a neuron id")
            << minimal(
                   "<neuron_list><neuron id=\"n\" joint=\"0\"/></neuron_list>"
                   "<module id=\"n\"><connection parent_face=\"A-x\" face=\"A-x\"/></module>")
            << "t.xml:4:|id 'n' is already used";
        // problems found once the design is built are reported at the neuron they are about
        QTest::newRow("joint driven twice") << minimal(
                                                   "<neuron_list><neuron id=\"n\" joint=\"0\"/>\n"
                                                   "<neuron id=\"k\" joint=\"0\"/></neuron_list>")
                                            << "t.xml:5:|already has a neuron";
        QTest::newRow("leg taken twice")
            << minimal(
                   "<neuron_list><neuron id=\"n\" joint=\"0\"><param name=\"leg\" "
                   "value=\"0\"/></neuron>\n<neuron id=\"k\" joint=\"1\"><param "
                   "name=\"leg\" value=\"0\"/></neuron></neuron_list>")
            << "t.xml:5:|leg 0";
        QTest::newRow("face used twice")
            << minimal(
                   "<module id=\"a\"><connection parent_face=\"A-y\" face=\"A-x\"/></module>"
                   "<module id=\"b\"><connection parent_face=\"A-y\" face=\"A-x\"/></module>")
            << "t.xml:4:|face A-y of module 'm' is already used";
        QTest::newRow("overlap")
            << minimal(
                   "<module id=\"a\"><connection parent_face=\"A+y\" face=\"A-y\"/></module>\n"
                   "<module id=\"b\"><connection parent_face=\"B+y\" face=\"A-y\"/></module>")
            << "t.xml:5:|occupy the same space";
        QTest::newRow("dangling link") << minimal(
                                              "<neuron_list><neuron id=\"n\" joint=\"0\"><link "
                                              "from=\"ghost\"/></neuron></neuron_list>")
                                       << "t.xml:4:|link from unknown neuron 'ghost'";
        QTest::newRow("open without bounds")
            << minimal(
                   "<neuron_list><neuron id=\"n\" joint=\"0\"><param name=\"amplitude\" "
                   "value=\"1\" "
                   "open=\"true\"/></neuron></neuron_list>")
            << "t.xml:4:|needs 'min' and 'max'";
        QTest::newRow("share bounds differ")
            << minimal(
                   "<neuron_list><neuron id=\"n\" joint=\"0\"><param name=\"a\" value=\"1\" "
                   "open=\"true\" "
                   "min=\"0\" max=\"2\" share=\"s\"/></neuron>\n<neuron id=\"k\" "
                   "joint=\"1\"><param name=\"a\" "
                   "value=\"1\" open=\"true\" min=\"0\" max=\"3\" "
                   "share=\"s\"/></neuron></neuron_list>")
            << "t.xml:5:|share group 's'";
        // hostile or foreign input the reader used to pass
        QTest::newRow("namespaced root")
            << QByteArray(
                   "<?xml version=\"1.0\"?>\n<r:roombot_config xmlns:r=\"urn:x\" "
                   "version=\"1\"><module_tree><module id=\"m\"/></module_tree>"
                   "</r:roombot_config>")
            << "t.xml:2:|XML namespaces are not part of the format";
        QTest::newRow("default namespace")
            << QByteArray(
                   "<?xml version=\"1.0\"?>\n<roombot_config xmlns=\"urn:x\" "
                   "version=\"1\"><module_tree><module id=\"m\"/></module_tree>"
                   "</roombot_config>")
            << "t.xml:2:|XML namespaces are not part of the format";
        QTest::newRow("undeclared entity in an attribute")
            << minimal("<neuron_list><neuron id=\"&ghost;\" joint=\"0\"/></neuron_list>")
            << "t.xml:4:|entity references are not allowed ('&ghost;')";
        QTest::newRow("too many attributes")
            << minimal("<joints " + QByteArray("j0=\"0\" ").repeated(50000) + "/>")
            << "t.xml:4:|more than 100 attributes";
        QTest::newRow("unknown optimizer setting")
            << minimal("",
                       "<optimizer algorithm=\"pso\">\n<setting name=\"particles\" "
                       "value=\"20\"/></optimizer>\n")
            << "t.xml:7:|unknown setting 'particles'";
        QTest::newRow("swarm too large")
            << minimal("",
                       "<optimizer algorithm=\"pso\">\n<setting name=\"swarm_size\" "
                       "value=\"100000000\"/></optimizer>\n")
            << "t.xml:7:|'swarm_size' must be in [2, 10000]";
        QTest::newRow("informants beyond the swarm")
            << minimal("",
                       "<optimizer algorithm=\"pso\">\n<setting name=\"swarm_size\" "
                       "value=\"10\"/>\n<setting name=\"informants\" value=\"11\"/>"
                       "</optimizer>\n")
            << "t.xml:8:|'informants' must be in [1, 10]";
        QTest::newRow("missing version")
            << QByteArray(
                   "<roombot_config><module_tree><module id=\"m\"/></module_tree></roombot_config>")
            << "t.xml:1:|missing attribute 'version'";
        QTest::newRow("wrong version") << QByteArray(
                                              "<roombot_config version=\"7\"><module_tree><module "
                                              "id=\"m\"/></module_tree></roombot_config>")
                                       << "t.xml:1:|unsupported format version '7'";
        QTest::newRow("text") << minimal("hello") << "t.xml:4:|unexpected text 'hello'";
        QTest::newRow("malformed") << QByteArray("<roombot_config version=\"1\"><module_tree>")
                                   << "t.xml:1:|malformed XML";
        QTest::newRow("not XML") << QByteArray("vm\n") << "t.xml:1:|not an XML file";
        QTest::newRow("entity")
            << QByteArray(
                   "<?xml version=\"1.0\"?>\n<!DOCTYPE roombot_config [<!ENTITY a \"x\">]>\n"
                   "<roombot_config version=\"1\"/>")
            << "t.xml:2:|entity declarations";
        QTest::newRow("no module tree")
            << QByteArray("<roombot_config version=\"1\"/>") << "t.xml:1:|needs a <module_tree>";
        QTest::newRow("unknown neuron parameter")
            << minimal(
                   "<neuron_list><neuron id=\"n\" joint=\"0\"><param name=\"colour\" "
                   "value=\"1\"/></neuron>"
                   "</neuron_list>")
            << "t.xml:4:|'colour'";
        QTest::newRow("negative frequency")
            << minimal(
                   "<neuron_list>\n<neuron id=\"n\" joint=\"0\"><param name=\"frequency\" "
                   "value=\"-2\"/></neuron>"
                   "</neuron_list>")
            << "t.xml:5:|frequency";
        QTest::newRow("unknown cpg model")
            << QByteArray(
                   "<roombot_config version=\"1\"><module_tree>\n<cpg model=\"spiking\"/>"
                   "<module id=\"m\"><neuron_list><neuron id=\"n\" "
                   "joint=\"0\"/></neuron_list></module>"
                   "</module_tree></roombot_config>")
            << "t.xml:|spiking";
        QTest::newRow("pose on child") << minimal(
                                              "<module id=\"c\"><pose/><connection "
                                              "parent_face=\"A-x\" face=\"A-x\"/></module>")
                                       << "t.xml:4:|only the root module has a <pose>";
    }
    void errorsAreLocated() {
        QFETCH(QByteArray, text);
        QFETCH(QString, expected);
        const QStringList parts = expected.split(QLatin1Char('|'));
        const QString errors = errorsOf(text);
        QVERIFY2(!errors.isEmpty(), "the text should have been refused");
        QVERIFY2(errors.startsWith(parts[0]), qPrintable(errors));
        QVERIFY2(errors.contains(parts[1]), qPrintable(errors));
    }

    void reportsSeveralProblemsAtOnce() {
        const QString errors = errorsOf(minimal("<joints j0=\"x\" j1=\"y\"/><wheel/>"));
        QVERIFY(errors.count(QLatin1Char('\n')) >= 2);
    }

    void failedSaveKeepsTheOldFile() {
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("robot.xml"));
        RobotConfig config;
        config.name = QStringLiteral("first");
        QString error;
        QVERIFY(saveConfigFile(config, path, &error));
        const qint64 oldSize = QFileInfo(path).size();
        // a file-size limit makes the write fail half-way, even for root
        const ConfigReadResult big =
            readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/hexapod.xml"));
        QVERIFY(big.config);
        rlimit old{};
        QCOMPARE(getrlimit(RLIMIT_FSIZE, &old), 0);
        const auto oldHandler = std::signal(SIGXFSZ, SIG_IGN);
        rlimit small = old;
        small.rlim_cur = static_cast<rlim_t>(oldSize + 100);
        QCOMPARE(setrlimit(RLIMIT_FSIZE, &small), 0);
        const bool saved = saveConfigFile(*big.config, path, &error);
        setrlimit(RLIMIT_FSIZE, &old);
        std::signal(SIGXFSZ, oldHandler);
        QVERIFY(!saved);
        QVERIFY2(error.contains(path), qPrintable(error));
        const ConfigReadResult r = readConfigFile(path);
        QVERIFY2(r.config, qPrintable(r.errorText()));
        QCOMPARE(r.config->name, QStringLiteral("first"));
        // and no temporary file is left behind
        QCOMPARE(QDir(dir.path()).entryList(QDir::Files), QStringList{QStringLiteral("robot.xml")});
    }

    void saveIntoMissingDirectoryFails() {
        QString error;
        QVERIFY(
            !saveConfigFile(RobotConfig(), QStringLiteral("/nonexistent-dir/x/robot.xml"), &error));
        QVERIFY(!error.isEmpty());
    }

    void openParametersOfTheQuadruped() {
        const ConfigReadResult r =
            readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml"));
        QVERIFY(r.config);
        const auto open = openParameters(r.config->design);
        QStringList names;
        for (const OpenParameter& p : open)
            names << p.name;
        QCOMPARE(names.size(), 5);
        QVERIFY(names.contains(QStringLiteral("leg_amplitude")));
        QVERIFY(names.contains(QStringLiteral("leg_offset")));
        QVERIFY(names.contains(QStringLiteral("hip_amplitude")));
        QVERIFY(names.contains(QStringLiteral("hip_thorax_bias")));
        for (const OpenParameter& p : open)
            if (p.name == QLatin1String("leg_amplitude"))
                QCOMPARE(p.targets.size(), 4);
        // frequency is fixed at 0.25 Hz everywhere
        for (const auto& n : r.config->design.network().neurons) {
            QCOMPARE(n.params.at(QStringLiteral("frequency")).value, 0.25);
            QVERIFY(!n.params.at(QStringLiteral("frequency")).open);
        }
        QCOMPARE(r.config->design.network().neurons.size(), size_t(7));
        // setting a shared parameter through its references
        roombots::cpg::NetworkSpec net = r.config->design.network();
        for (const OpenParameter& p : open)
            for (const ParamRef& ref : p.targets)
                applyParameter(net, ref, 12.5);
        QCOMPARE(net.neurons[0].params.at(QStringLiteral("amplitude")).value, 12.5);
        const ParamRef nobody{ParamRef::Kind::Neuron, QStringLiteral("nobody"), QString(),
                              QStringLiteral("amplitude")};
        QVERIFY_EXCEPTION_THROWN(applyParameter(net, nobody, 1), roombots::Error);
        // a reference as the text a search space keeps, and back
        for (const OpenParameter& p : open)
            for (const ParamRef& ref : p.targets) {
                const std::optional<ParamRef> back = ParamRef::fromKey(ref.key());
                QVERIFY(back);
                QVERIFY(*back == ref);
            }
        QCOMPARE(nobody.key(), QStringLiteral("neuron:nobody:amplitude"));
        QVERIFY(!ParamRef::fromKey(QStringLiteral("neuron:nobody")));
        QVERIFY(!ParamRef::fromKey(QStringLiteral("joint:m0:1")));
        // the space: one dimension per open parameter, its targets the references' keys
        const roombots::optim::ParameterSpace space = parameterSpace(*r.config);
        QCOMPARE(space.size(), 5);
        QCOMPARE(space.dimension(0).targets.size(), int(open[0].targets.size()));
        QCOMPARE(space.dimension(0).targets.first(), open[0].targets.front().key());
    }
};

QTEST_GUILESS_MAIN(TestConfigXml)
#include "test_config_xml.moc"
