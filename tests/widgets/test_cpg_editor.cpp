// The CPG editor on the quadruped: its graph, a phase bias and a weight changed and a link
// parameter marked open and shared, each one undoable and kept through save and load.
#include "core/model/config_xml.h"
#include "sim/gait_evaluation.h"
#include "widgets/cpg_editor.h"
#include "widgets/design_document.h"
#include "widgets/main_window.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QGraphicsItem>
#include <QGraphicsScene>
#include <QLineEdit>
#include <QPushButton>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QtTest>

using namespace roombots;
using widgets::CpgEditor;
using widgets::MainWindow;

namespace {

// the phase bias of the link from -> child of a design
cpg::ParamSpec phaseBias(const model::RobotDesign& d, const QString& child, const QString& from) {
    for (const cpg::NeuronSpec& n : d.network().neurons)
        if (n.id == child)
            for (const cpg::LinkSpec& l : n.links)
                if (l.from == from)
                    return l.params.at(QStringLiteral("phase_bias"));
    return {};
}

}  // namespace

class TestCpgEditor : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    // the graph: a node per neuron, an arrow per link, labelled with weight and phase bias
    void graphShowsNeuronsAndLinks() {
        MainWindow w;
        QVERIFY(w.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")));
        CpgEditor* cpg = w.cpgEditor();
        const auto& neurons = w.document()->design().network().neurons;
        int links = 0;
        for (const auto& n : neurons)
            links += static_cast<int>(n.links.size());
        QCOMPARE(cpg->nodeCount(), static_cast<int>(neurons.size()));
        QCOMPARE(cpg->linkCount(), links);
        QCOMPARE(cpg->linkLabel(QStringLiteral("hip_a"), QStringLiteral("thorax")),
                 QStringLiteral("w 1, \u03c8 90\u00b0"));
        QVERIFY(cpg->linkLabel(QStringLiteral("thorax"), QStringLiteral("hip_a")).isEmpty());

        // clicking an arrow (selecting its item) selects the link
        QGraphicsItem* arrow = nullptr;
        for (QGraphicsItem* item : cpg->scene()->items())
            if (item->data(0).toString() == QLatin1String("leg_a.j0"))
                arrow = item;
        QVERIFY(arrow);
        arrow->setSelected(true);
        QCOMPARE(cpg->selectedChild(), QStringLiteral("leg_a.j0"));
        QCOMPARE(cpg->selectedFrom(), QStringLiteral("hip_a"));
        QVERIFY(cpg->applyButton()->isEnabled());
    }

    // a changed phase bias and a parameter made open and shared persist and undo
    void editsPersistAndUndo() {
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("edited.xml"));
        MainWindow w;
        QVERIFY(w.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")));
        CpgEditor* cpg = w.cpgEditor();
        const QString hip = QStringLiteral("hip_a"), thorax = QStringLiteral("thorax");
        const QString leg = QStringLiteral("leg_a.j0");
        const int dimensions = sim::parameterSpace(w.document()->config()).size();

        // the phase bias of thorax -> hip_a to 45 degrees, still open and shared
        QVERIFY(cpg->selectLink(hip, thorax));
        QCOMPARE(cpg->valueBox()->value(), 90.0);
        QVERIFY(cpg->openBox()->isChecked());
        QCOMPARE(cpg->shareEdit()->text(), QStringLiteral("hip_thorax_bias"));
        cpg->valueBox()->setValue(45);
        cpg->applyButton()->click();
        QCOMPARE(phaseBias(w.document()->design(), hip, thorax).value, 45.0);
        QCOMPARE(cpg->linkLabel(hip, thorax), QStringLiteral("w 1, \u03c8 45\u00b0"));

        // its weight to 0.5, a second edit of the same link
        cpg->paramBox()->setCurrentText(QStringLiteral("weight"));
        QCOMPARE(cpg->valueBox()->value(), 1.0);
        QVERIFY(!cpg->openBox()->isChecked());
        cpg->valueBox()->setValue(0.5);
        cpg->applyButton()->click();
        QCOMPARE(cpg->linkLabel(hip, thorax), QStringLiteral("w 0.5, \u03c8 45\u00b0"));
        cpg->paramBox()->setCurrentText(QStringLiteral("phase_bias"));
        QCOMPARE(cpg->valueBox()->value(), 45.0);

        // the fixed phase bias of hip_a -> leg_a.j0 made open, bounded and shared
        QVERIFY(cpg->selectLink(leg, hip));
        QVERIFY(!cpg->openBox()->isChecked());
        cpg->openBox()->setChecked(true);
        cpg->minBox()->setValue(-90);
        cpg->maxBox()->setValue(120);
        cpg->shareEdit()->setText(QStringLiteral("leg_bias"));
        cpg->applyButton()->click();
        const cpg::ParamSpec opened = phaseBias(w.document()->design(), leg, hip);
        QVERIFY(opened.open);
        QCOMPARE(opened.min, -90.0);
        QCOMPARE(opened.max, 120.0);
        QCOMPARE(opened.share, QStringLiteral("leg_bias"));
        QCOMPARE(sim::parameterSpace(w.document()->config()).size(), dimensions + 1);
        QVERIFY(sim::parameterSpace(w.document()->config())
                    .names()
                    .contains(QStringLiteral("leg_bias")));
        QCOMPARE(w.document()->undoStack()->count(), 3);

        // save and load keep both edits
        QVERIFY(w.saveFile(path));
        const auto r = model::readConfigFile(path);
        QVERIFY2(r.config, qPrintable(r.errorText()));
        QCOMPARE(phaseBias(r.config->design, hip, thorax).value, 45.0);
        QCOMPARE(phaseBias(r.config->design, leg, hip), opened);
        MainWindow reopened;
        QVERIFY(reopened.openFile(path));
        QCOMPARE(reopened.document()->design(), w.document()->design());
        QCOMPARE(reopened.cpgEditor()->linkLabel(hip, thorax),
                 QStringLiteral("w 0.5, \u03c8 45\u00b0"));

        // undo both, redo both
        QUndoStack* undo = w.document()->undoStack();
        undo->undo();
        QVERIFY(!phaseBias(w.document()->design(), leg, hip).open);
        QCOMPARE(sim::parameterSpace(w.document()->config()).size(), dimensions);
        undo->undo();
        QCOMPARE(cpg->linkLabel(hip, thorax), QStringLiteral("w 1, \u03c8 45\u00b0"));
        undo->undo();
        QCOMPARE(phaseBias(w.document()->design(), hip, thorax).value, 90.0);
        QCOMPARE(cpg->linkLabel(hip, thorax), QStringLiteral("w 1, \u03c8 90\u00b0"));
        undo->redo();
        undo->redo();
        undo->redo();
        QCOMPARE(phaseBias(w.document()->design(), hip, thorax).value, 45.0);
        QCOMPARE(phaseBias(w.document()->design(), leg, hip), opened);
        QCOMPARE(w.document()->design(), reopened.document()->design());
    }

    // an open parameter without a valid range is refused and changes nothing
    void invalidBoundsAreRefused() {
        MainWindow w;
        QVERIFY(w.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")));
        CpgEditor* cpg = w.cpgEditor();
        const model::RobotDesign before = w.document()->design();
        QVERIFY(cpg->selectLink(QStringLiteral("leg_a.j0"), QStringLiteral("hip_a")));
        cpg->openBox()->setChecked(true);
        cpg->minBox()->setValue(100);
        cpg->maxBox()->setValue(-100);
        cpg->applyButton()->click();
        QCOMPARE(w.document()->design(), before);
        QCOMPARE(w.document()->undoStack()->count(), 0);
        QVERIFY(w.statusBar()->currentMessage().contains(QStringLiteral("min below max")));
    }
};

QTEST_MAIN(TestCpgEditor)
#include "test_cpg_editor.moc"
