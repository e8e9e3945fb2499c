// Hostile and damaged input: every variant of every example config gives located errors,
// never a crash, a hang or a half-loaded configuration. Also runs under ASan/UBSan in CI.
#include "core/model/config_xml.h"

#include <QDir>
#include <QRegularExpression>
#include "tests/support/support.h"

#include <QtTest>
#include <random>

using namespace roombots::model;

namespace {

std::vector<std::pair<QString, QByteArray>> examples() {
    // (every example: at least the five shipped, so no loop below passes over none)
    std::vector<std::pair<QString, QByteArray>> out;
    for (const QString& f : roombots::testing::exampleNames()) {
        QFile file(roombots::testing::examplePath(f));
        if (!file.open(QIODevice::ReadOnly))
            qFatal("%s: %s", qPrintable(f), qPrintable(file.errorString()));
        out.emplace_back(f, file.readAll());
    }
    return out;
}

// a refused text: every message is file:line:column: message
void expectLocatedErrors(const QByteArray& text, const char* what) {
    const ConfigReadResult r = parseConfig(text, QStringLiteral("in.xml"));
    QVERIFY2(!r.config, what);
    QVERIFY2(!r.errors.empty(), what);
    static const QRegularExpression form(QStringLiteral("^in\\.xml:\\d+:\\d+: \\S"));
    for (const auto& d : r.errors)
        QVERIFY2(form.match(d.toString()).hasMatch(),
                 qPrintable(QString::fromLatin1(what) + ": " + d.toString()));
}

// a text that may or may not parse, but must not half-load
void expectWholeOrNothing(const QByteArray& text) {
    const ConfigReadResult r = parseConfig(text, QStringLiteral("in.xml"));
    QVERIFY(r.config.has_value() != !r.errors.empty());
    if (r.config)
        QVERIFY(r.config->design.check().ok());
}

}  // namespace

class TestConfigRobustness : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void truncated() {
        for (const auto& [name, text] : examples()) {
            const int end = text.lastIndexOf("</roombot_config>");
            for (int i = 0; i < 60; ++i) {
                const int cut = static_cast<int>(static_cast<qint64>(end) * i / 60);
                expectLocatedErrors(text.left(cut),
                                    qPrintable(name + QStringLiteral(" cut at %1").arg(cut)));
            }
        }
    }

    void garbled() {
        std::mt19937 rng(12345);
        for (const auto& [name, text] : examples()) {
            for (int variant = 0; variant < 150; ++variant) {
                QByteArray t = text;
                std::uniform_int_distribution<int> pos(0, t.size() - 1);
                std::uniform_int_distribution<int> byte(0, 255);
                const int edits = 1 + variant % 8;
                for (int e = 0; e < edits; ++e)
                    t[pos(rng)] = static_cast<char>(byte(rng));
                expectWholeOrNothing(t);
            }
            // whole lines dropped or repeated
            const QList<QByteArray> lines = text.split('\n');
            for (int i = 0; i < lines.size(); ++i) {
                QList<QByteArray> dropped = lines;
                dropped.removeAt(i);
                expectWholeOrNothing(dropped.join('\n'));
                QList<QByteArray> doubled = lines;
                doubled.insert(i, lines[i]);
                expectWholeOrNothing(doubled.join('\n'));
            }
        }
    }

    void hostileNumbers() {
        for (const auto& [name, text] : examples()) {
            for (const char* bad :
                 {"1e999", "nan", "-inf", "0x1p3", "1,5", "", "9999999999999999999999999"}) {
                QByteArray t = text;
                t.replace("value=\"0.25\"", QByteArray("value=\"") + bad + "\"");
                t.replace("j0=\"", QByteArray("j0=\"") + bad);
                if (t == text)
                    continue;
                expectLocatedErrors(
                    t, qPrintable(name + QStringLiteral(" with ") + QLatin1String(bad)));
            }
        }
    }

    void unknownIds() {
        for (const auto& [name, text] : examples()) {
            QByteArray t = text;
            const int at = t.indexOf("<link from=\"");
            if (at < 0)
                continue;
            t.insert(at + 12, "nobody_");
            expectLocatedErrors(t, qPrintable(name));
        }
    }

    void deepNesting() {
        QByteArray t = "<roombot_config version=\"1\"><module_tree>";
        for (int i = 0; i < 100000; ++i)
            t += "<module id=\"m" + QByteArray::number(i) + "\">";
        expectLocatedErrors(t, "100000 nested modules");
        QByteArray closed = t;
        for (int i = 0; i < 100000; ++i)
            closed += "</module>";
        closed += "</module_tree></roombot_config>";
        expectLocatedErrors(closed, "100000 nested modules, closed");
    }

    void entityBomb() {
        QByteArray t =
            "<?xml version=\"1.0\"?>\n<!DOCTYPE roombot_config [\n<!ENTITY a \"aaaaaaaaaa\">\n";
        for (char c = 'b'; c <= 'k'; ++c)
            t += QByteArray("<!ENTITY ") + c + " \"" +
                 QByteArray(10, static_cast<char>(c - 1))
                     .replace(QByteArray(1, static_cast<char>(c - 1)),
                              QByteArray("&") + static_cast<char>(c - 1) + ";") +
                 "\">\n";
        t += "]>\n<roombot_config version=\"1\" name=\"&k;\"><module_tree><module "
             "id=\"m\"/></module_tree></roombot_config>";
        expectLocatedErrors(t, "billion laughs");
        // an external entity pointing at a local file
        expectLocatedErrors(
            "<?xml version=\"1.0\"?>\n<!DOCTYPE roombot_config [<!ENTITY x SYSTEM "
            "\"file:///etc/passwd\">]>"
            "<roombot_config version=\"1\" name=\"&x;\"/>",
            "external entity");
        // an undeclared entity
        expectLocatedErrors(
            "<roombot_config version=\"1\" name=\"&x;\"><module_tree><module "
            "id=\"m\"/></module_tree>"
            "</roombot_config>",
            "undeclared entity");
    }

    void manyModulesAndLongValues() {
        QByteArray t = "<roombot_config version=\"1\"><module_tree><module id=\"root\">";
        for (int i = 0; i < 2000; ++i)
            t += "<module id=\"m" + QByteArray::number(i) +
                 "\"><connection parent_face=\"A-x\" face=\"A-x\"/></module>";
        t += "</module></module_tree></roombot_config>";
        expectLocatedErrors(t, "2000 children of one module");
        QByteArray longName = "<roombot_config version=\"1\"><module_tree><module id=\"" +
                              QByteArray(100000, 'a') + "\"/></module_tree></roombot_config>";
        expectLocatedErrors(longName, "a 100000-character id");
    }

    void binaryGarbage() {
        std::mt19937 rng(99);
        std::uniform_int_distribution<int> byte(0, 255);
        for (int n = 0; n < 50; ++n) {
            QByteArray t(1 + n * 37, '\0');
            for (char& c : t)
                c = static_cast<char>(byte(rng));
            expectLocatedErrors(t, "random bytes");
        }
        expectLocatedErrors(QByteArray(), "an empty file");
    }
};

QTEST_GUILESS_MAIN(TestConfigRobustness)
#include "test_config_robustness.moc"
