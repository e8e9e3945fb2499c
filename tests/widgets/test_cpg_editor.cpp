// The CPG editor on the quadruped: its graph, a phase bias and a weight changed and a link
// parameter marked open and shared, links and neurons added and removed, a neuron parameter
// opened and shared, the model switched, a gait template applied and a CPG generated from
// the structure; each one undoable and kept through save and load, refused edits changing
// nothing.
#include "core/model/config_xml.h"
#include "core/symmetry/cpg_design.h"
#include "sim/gait_evaluation.h"
#include "widgets/cpg_editor.h"
#include "widgets/cpg_layout.h"
#include "widgets/design_document.h"
#include "widgets/design_editor.h"
#include "widgets/main_window.h"

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QGraphicsItem>
#include <QGraphicsScene>
#include <QGraphicsView>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QPushButton>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QToolButton>
#include <QWheelEvent>
#include <QtTest>
#include <set>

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

const cpg::NeuronSpec* neuron(const model::RobotDesign& d, const QString& id) {
    for (const cpg::NeuronSpec& n : d.network().neurons)
        if (n.id == id)
            return &n;
    return nullptr;
}

const cpg::LinkSpec* link(const model::RobotDesign& d, const QString& child, const QString& from) {
    if (const cpg::NeuronSpec* n = neuron(d, child))
        for (const cpg::LinkSpec& l : n->links)
            if (l.from == from)
                return &l;
    return nullptr;
}

// the window's design saved into dir, read back with the XML reader and compared
bool keptBySaveAndLoad(MainWindow& w, const QTemporaryDir& dir) {
    const QString path = dir.filePath(QStringLiteral("saved.xml"));
    if (!w.saveFile(path))
        return false;
    const auto r = model::readConfigFile(path);
    if (!r.config) {
        qWarning("%s", qPrintable(r.errorText()));
        return false;
    }
    return r.config->design == w.document()->design();
}

// a click on the node of neuron id (its item selected, as a mouse click does)
void clickNode(CpgEditor* cpg, const QString& id) {
    for (QGraphicsItem* item : cpg->scene()->items())
        if (item->data(2).toString() == id)
            item->setSelected(true);
}

// the combo box item whose data is value made current
void choose(QComboBox* box, const QString& value) {
    box->setCurrentIndex(box->findData(value));
}

// one neuron parameter set through the form
void setNeuronParam(CpgEditor* cpg, const QString& id, const QString& name, double value) {
    QVERIFY(cpg->selectNeuron(id));
    cpg->paramBox()->setCurrentText(name);
    QCOMPARE(cpg->paramBox()->currentText(), name);
    cpg->valueBox()->setValue(value);
    cpg->applyButton()->click();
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

    // the dock fits below the 3D view of a 1280x800 window, whatever the form shows
    // a large network is read by zooming: the wheel zooms about the mouse, zoomed in the
    // graph is dragged, a double click on the background fits it again
    void theWheelZoomsTheGraph() {
        MainWindow w;
        QVERIFY(w.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/snake.xml")));
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        auto* view = w.cpgEditor()->findChild<QGraphicsView*>();
        QVERIFY(view);
        const double fitted = view->transform().m11();
        QVERIFY(fitted > 0);
        const QPoint at = view->viewport()->rect().center();
        auto wheel = [&](int delta) {
            QWheelEvent e(QPointF(at), QPointF(view->viewport()->mapToGlobal(at)), QPoint(),
                          QPoint(0, delta), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
            QApplication::sendEvent(view->viewport(), &e);
        };
        wheel(120);
        wheel(120);
        QVERIFY2(view->transform().m11() > 1.5 * fitted,
                 qPrintable(QString::number(view->transform().m11() / fitted)));
        QCOMPARE(view->dragMode(), QGraphicsView::ScrollHandDrag);
        // never smaller than the whole network
        for (int i = 0; i < 10; ++i)
            wheel(-120);
        QCOMPARE(view->transform().m11(), fitted);
        QCOMPARE(view->dragMode(), QGraphicsView::NoDrag);
        wheel(120);
        QVERIFY(view->transform().m11() > fitted);
        QTest::mouseDClick(view->viewport(), Qt::LeftButton, Qt::NoModifier, QPoint(1, 1));
        QCOMPARE(view->transform().m11(), fitted);
    }

    void dockStaysCompact() {
        MainWindow w;
        QVERIFY(w.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")));
        CpgEditor* cpg = w.cpgEditor();
        const auto check = [&] {
            const QSize s = w.cpgDock()->minimumSizeHint();
            QVERIFY2(s.width() <= 720 && s.height() <= 240,
                     qPrintable(QStringLiteral("%1x%2").arg(s.width()).arg(s.height())));
        };
        check();
        QVERIFY(cpg->selectNeuron(QStringLiteral("hip_a")));
        cpg->paramBox()->setCurrentText(QStringLiteral("feedback_gain"));
        check();
        cpg->showPage(CpgEditor::Page::AddNeuron);
        check();
        cpg->showPage(CpgEditor::Page::AddLink);
        check();
        cpg->modelBox()->setCurrentText(QStringLiteral("hopf"));
        QVERIFY(cpg->selectNeuron(QStringLiteral("hip_a")));
        cpg->paramBox()->setCurrentText(QStringLiteral("stance_frequency"));
        check();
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
        const int dimensions = model::parameterSpace(w.document()->config()).size();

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
        QCOMPARE(model::parameterSpace(w.document()->config()).size(), dimensions + 1);
        QVERIFY(model::parameterSpace(w.document()->config())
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
        QCOMPARE(model::parameterSpace(w.document()->config()).size(), dimensions);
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

    // one parameter edited field by field (each applies when left) is one undo step, named
    // after what the parameter became; another parameter is a step of its own
    void oneParameterFieldByFieldIsOneUndoStep() {
        MainWindow w;
        QVERIFY(w.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")));
        CpgEditor* cpg = w.cpgEditor();
        QUndoStack* undo = w.document()->undoStack();
        const model::RobotDesign before = w.document()->design();
        const QString hip = QStringLiteral("hip_a"), leg = QStringLiteral("leg_a.j0");
        QVERIFY(cpg->selectLink(leg, hip));
        cpg->paramBox()->setCurrentText(QStringLiteral("weight"));
        cpg->valueBox()->setValue(1.5);
        cpg->applyButton()->click();
        cpg->openBox()->setChecked(true);
        cpg->minBox()->setValue(0.5);
        cpg->applyButton()->click();
        cpg->maxBox()->setValue(3);
        cpg->applyButton()->click();
        cpg->shareEdit()->setText(QStringLiteral("w"));
        cpg->applyButton()->click();
        QCOMPARE(undo->count(), 1);
        QCOMPARE(undo->text(0),
                 QStringLiteral("Set weight of the link hip_a \u2192 leg_a.j0 to 1.5, "
                                "open in [0.5, 3], shared as w"));
        // another parameter: its own step; one undo each
        cpg->paramBox()->setCurrentText(QStringLiteral("phase_bias"));
        cpg->valueBox()->setValue(30);
        cpg->applyButton()->click();
        QCOMPARE(undo->count(), 2);
        undo->undo();
        undo->undo();
        QCOMPARE(w.document()->design(), before);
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

    // a link added from one neuron to another; a second one, a self link refused
    void addLinkPersistsAndUndoes() {
        QTemporaryDir dir;
        MainWindow w;
        QVERIFY(w.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")));
        CpgEditor* cpg = w.cpgEditor();
        const model::RobotDesign before = w.document()->design();
        const int links = cpg->linkCount();
        // (two neurons with no link between them: the legs are linked to each other)
        const QString a = QStringLiteral("leg_a.j0"), b = QStringLiteral("thorax");

        cpg->addLinkButton()->click();
        QCOMPARE(cpg->page(), CpgEditor::Page::AddLink);
        choose(cpg->linkFromBox(), a);
        choose(cpg->linkToBox(), b);
        cpg->createLinkButton()->click();
        const cpg::LinkSpec* added = link(w.document()->design(), b, a);
        QVERIFY2(added, qPrintable(w.statusBar()->currentMessage()));
        QCOMPARE(added->params.at(QStringLiteral("weight")).value, 1.0);
        QCOMPARE(added->params.at(QStringLiteral("phase_bias")).value, 0.0);
        QCOMPARE(cpg->linkCount(), links + 1);
        QCOMPARE(cpg->linkLabel(b, a), QStringLiteral("w 1, \u03c8 0\u00b0"));
        // the new link is selected for editing
        QCOMPARE(cpg->page(), CpgEditor::Page::Edit);
        QCOMPARE(cpg->selectedChild(), b);
        QCOMPARE(cpg->selectedFrom(), a);
        QCOMPARE(w.document()->undoStack()->count(), 1);
        const model::RobotDesign after = w.document()->design();

        // the same link again, and a link to itself: refused, saying why
        cpg->addLinkButton()->click();
        choose(cpg->linkFromBox(), a);
        choose(cpg->linkToBox(), b);
        cpg->createLinkButton()->click();
        QVERIFY(w.statusBar()->currentMessage().contains(QStringLiteral("already a link")));
        choose(cpg->linkToBox(), a);
        cpg->createLinkButton()->click();
        QVERIFY(w.statusBar()->currentMessage().contains(QStringLiteral("itself")));
        QCOMPARE(w.document()->design(), after);
        QCOMPARE(w.document()->undoStack()->count(), 1);

        QVERIFY(keptBySaveAndLoad(w, dir));
        w.document()->undoStack()->undo();
        QCOMPARE(w.document()->design(), before);
        QCOMPARE(cpg->linkCount(), links);
        w.document()->undoStack()->redo();
        QCOMPARE(w.document()->design(), after);

        // and removed again, one more step
        QVERIFY(cpg->selectLink(b, a));
        cpg->removeButton()->click();
        QCOMPARE(w.document()->design(), before);
        QCOMPARE(w.document()->undoStack()->count(), 2);
    }

    // a neuron added on a free joint; a driven joint refused
    void addNeuronPersistsAndUndoes() {
        QTemporaryDir dir;
        MainWindow w;
        QVERIFY(w.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")));
        CpgEditor* cpg = w.cpgEditor();
        const model::RobotDesign before = w.document()->design();
        const int nodes = cpg->nodeCount();

        // body: all three joints are driven, J1 by the thorax
        cpg->addNeuronButton()->click();
        QCOMPARE(cpg->page(), CpgEditor::Page::AddNeuron);
        choose(cpg->neuronModuleBox(), QStringLiteral("body"));
        cpg->neuronJointBox()->setCurrentIndex(1);
        cpg->createNeuronButton()->click();
        QVERIFY(w.statusBar()->currentMessage().contains(
            QStringLiteral("already driven by neuron 'thorax'")));
        QCOMPARE(w.document()->design(), before);
        QCOMPARE(w.document()->undoStack()->count(), 0);

        // leg_c: J0 is driven, the form offers J1
        choose(cpg->neuronModuleBox(), QStringLiteral("leg_c"));
        QCOMPARE(cpg->neuronJointBox()->currentIndex(), 1);
        cpg->createNeuronButton()->click();
        const QString id = QStringLiteral("leg_c.j1");
        const cpg::NeuronSpec* added = neuron(w.document()->design(), id);
        QVERIFY2(added, qPrintable(w.statusBar()->currentMessage()));
        QCOMPARE(added->module, QStringLiteral("leg_c"));
        QCOMPARE(added->joint, 1);
        QCOMPARE(added->params.at(QStringLiteral("frequency")).value, 0.25);
        QCOMPARE(cpg->nodeCount(), nodes + 1);
        QCOMPARE(cpg->nodeLabel(id), QStringLiteral("leg_c\nJ1"));
        QCOMPARE(cpg->selectedNeuron(), id);
        QCOMPARE(w.document()->undoStack()->count(), 1);

        QVERIFY(keptBySaveAndLoad(w, dir));
        const model::RobotDesign after = w.document()->design();
        w.document()->undoStack()->undo();
        QCOMPARE(w.document()->design(), before);
        QVERIFY(cpg->selectedNeuron().isEmpty());
        w.document()->undoStack()->redo();
        QCOMPARE(w.document()->design(), after);
    }

    // a neuron removed with the links from and to it
    void removeNeuronPersistsAndUndoes() {
        QTemporaryDir dir;
        MainWindow w;
        QVERIFY(w.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")));
        CpgEditor* cpg = w.cpgEditor();
        const model::RobotDesign before = w.document()->design();
        const QString hip = QStringLiteral("hip_b");

        QVERIFY(!cpg->removeButton()->isEnabled());
        clickNode(cpg, hip);
        QCOMPARE(cpg->selectedNeuron(), hip);
        QVERIFY(cpg->selectedChild().isEmpty());
        QCOMPARE(cpg->page(), CpgEditor::Page::Edit);
        QVERIFY(cpg->removeButton()->isEnabled());
        cpg->removeButton()->click();
        const model::RobotDesign& d = w.document()->design();
        QVERIFY(!neuron(d, hip));
        QVERIFY(neuron(d, QStringLiteral("leg_c.j0")));
        QVERIFY(!link(d, QStringLiteral("leg_c.j0"), hip));
        QVERIFY(!link(d, QStringLiteral("leg_d.j0"), hip));
        QCOMPARE(cpg->nodeCount(), 6);
        // (18 links less hip_b's three)
        QCOMPARE(cpg->linkCount(), 15);
        QVERIFY(cpg->selectedNeuron().isEmpty());
        QCOMPARE(w.document()->undoStack()->count(), 1);

        QVERIFY(keptBySaveAndLoad(w, dir));
        const model::RobotDesign after = w.document()->design();
        w.document()->undoStack()->undo();
        QCOMPARE(w.document()->design(), before);
        QCOMPARE(cpg->nodeCount(), 7);
        w.document()->undoStack()->redo();
        QCOMPARE(w.document()->design(), after);
    }

    // a neuron's frequency changed, opened with bounds and shared by two legs
    void neuronParameterOpenAndShared() {
        QTemporaryDir dir;
        MainWindow w;
        QVERIFY(w.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")));
        CpgEditor* cpg = w.cpgEditor();
        const model::RobotDesign before = w.document()->design();
        const int dimensions = model::parameterSpace(w.document()->config()).size();
        const QString f = QStringLiteral("frequency"), group = QStringLiteral("leg_frequency");

        // the form shows the model's neuron parameters
        QVERIFY(cpg->selectNeuron(QStringLiteral("leg_a.j0")));
        QVERIFY(cpg->paramBox()->findText(QStringLiteral("amplitude")) >= 0);
        QVERIFY(cpg->paramBox()->findText(QStringLiteral("phase_bias")) < 0);
        cpg->paramBox()->setCurrentText(f);
        QCOMPARE(cpg->valueBox()->value(), 0.25);
        QVERIFY(!cpg->openBox()->isChecked());
        QVERIFY(!cpg->minBox()->isEnabled());
        cpg->valueBox()->setValue(0.3);
        cpg->openBox()->setChecked(true);
        QVERIFY(cpg->minBox()->isEnabled());
        cpg->minBox()->setValue(0.1);
        cpg->maxBox()->setValue(1.0);
        cpg->shareEdit()->setText(group);
        cpg->applyButton()->click();
        cpg::ParamSpec expected;
        expected.value = 0.3;
        expected.open = true;
        expected.min = 0.1;
        expected.max = 1.0;
        expected.share = group;
        QCOMPARE(neuron(w.document()->design(), QStringLiteral("leg_a.j0"))->params.at(f),
                 expected);
        QCOMPARE(model::parameterSpace(w.document()->config()).size(), dimensions + 1);

        // a second leg in the same group: still one dimension
        QVERIFY(cpg->selectNeuron(QStringLiteral("leg_b.j0")));
        QCOMPARE(cpg->paramBox()->currentText(), f);
        cpg->openBox()->setChecked(true);
        cpg->minBox()->setValue(0.1);
        cpg->maxBox()->setValue(1.0);
        cpg->shareEdit()->setText(group);
        cpg->applyButton()->click();
        QVERIFY(neuron(w.document()->design(), QStringLiteral("leg_b.j0"))->params.at(f).open);
        QCOMPARE(model::parameterSpace(w.document()->config()).size(), dimensions + 1);
        QVERIFY(model::parameterSpace(w.document()->config()).names().contains(group));
        QCOMPARE(w.document()->undoStack()->count(), 2);

        // refused: a value outside the bounds; the boxes keep to the model's ranges
        const model::RobotDesign after = w.document()->design();
        cpg->valueBox()->setValue(2.0);
        cpg->applyButton()->click();
        QVERIFY(w.statusBar()->currentMessage().contains(QStringLiteral("outside")));
        QCOMPARE(cpg->valueBox()->value(), 0.25);  // the form shows the design again
        cpg->paramBox()->setCurrentText(QStringLiteral("offset"));
        cpg->paramBox()->setCurrentText(QStringLiteral("amplitude"));
        QCOMPARE(cpg->valueBox()->minimum(), 0.0);  // the model's range
        QCOMPARE(w.document()->design(), after);
        QCOMPARE(w.document()->undoStack()->count(), 2);

        QVERIFY(keptBySaveAndLoad(w, dir));
        w.document()->undoStack()->undo();
        w.document()->undoStack()->undo();
        QCOMPARE(w.document()->design(), before);
        QCOMPARE(model::parameterSpace(w.document()->config()).size(), dimensions);
        w.document()->undoStack()->redo();
        w.document()->undoStack()->redo();
        QCOMPARE(w.document()->design(), after);
    }

    // how a neuron drives its servo: the sign flipped, an offset
    void neuronServoPersistsAndUndoes() {
        QTemporaryDir dir;
        MainWindow w;
        QVERIFY(w.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")));
        CpgEditor* cpg = w.cpgEditor();
        const model::RobotDesign before = w.document()->design();
        const QString leg = QStringLiteral("leg_a.j0");

        QVERIFY(cpg->selectNeuron(leg));
        cpg->paramBox()->setCurrentText(QStringLiteral("sign"));
        QCOMPARE(cpg->valueBox()->value(), 1.0);
        QVERIFY(!cpg->openBox()->isEnabled());
        cpg->valueBox()->stepDown();
        QCOMPARE(cpg->valueBox()->value(), -1.0);
        cpg->applyButton()->click();
        QCOMPARE(neuron(w.document()->design(), leg)->sign, -1.0);
        cpg->paramBox()->setCurrentText(QStringLiteral("servo_offset"));
        QCOMPARE(cpg->valueBox()->value(), 0.0);
        cpg->valueBox()->setValue(12.5);
        cpg->applyButton()->click();
        QCOMPARE(neuron(w.document()->design(), leg)->servoOffset, 12.5);
        QCOMPARE(neuron(w.document()->design(), leg)->sign, -1.0);

        // a sign of 0 is refused
        const model::RobotDesign after = w.document()->design();
        cpg->paramBox()->setCurrentText(QStringLiteral("sign"));
        cpg->valueBox()->setValue(0);
        cpg->applyButton()->click();
        QVERIFY(w.statusBar()->currentMessage().contains(QStringLiteral("1 or -1")));
        QCOMPARE(w.document()->design(), after);
        QCOMPARE(w.document()->undoStack()->count(), 2);

        QVERIFY(keptBySaveAndLoad(w, dir));
        w.document()->undoStack()->undo();
        w.document()->undoStack()->undo();
        QCOMPARE(w.document()->design(), before);
        w.document()->undoStack()->redo();
        w.document()->undoStack()->redo();
        QCOMPARE(w.document()->design(), after);
    }

    // phase to Hopf: the form and the labels follow the model
    void switchModelPersistsAndUndoes() {
        QTemporaryDir dir;
        MainWindow w;
        QVERIFY(w.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")));
        CpgEditor* cpg = w.cpgEditor();
        const model::RobotDesign before = w.document()->design();
        const QString hip = QStringLiteral("hip_a"), thorax = QStringLiteral("thorax");
        QCOMPARE(cpg->modelBox()->currentText(), QStringLiteral("phase"));
        // the legend names the model's link labels
        const auto* legend = cpg->findChild<QLabel*>(QStringLiteral("cpgLegend"));
        QVERIFY(legend);
        QVERIFY2(legend->text().contains(QStringLiteral("w weight, \u03c8 phase bias")),
                 qPrintable(legend->text()));

        cpg->modelBox()->setCurrentText(QStringLiteral("hopf"));
        QVERIFY2(legend->text().contains(QStringLiteral("labelled k coupling")),
                 qPrintable(legend->text()));
        const model::RobotDesign& d = w.document()->design();
        QCOMPARE(d.network().model, QStringLiteral("hopf"));
        QCOMPARE(neuron(d, hip)->params.at(QStringLiteral("stance_frequency")).value, 0.25);
        QCOMPARE(link(d, hip, thorax)->params.at(QStringLiteral("k")).value, 1.0);
        QCOMPARE(cpg->linkLabel(hip, thorax), QStringLiteral("k 1"));
        QVERIFY(cpg->selectLink(hip, thorax));
        QCOMPARE(cpg->paramBox()->count(), 1);
        QCOMPARE(cpg->paramBox()->currentText(), QStringLiteral("k"));
        QVERIFY(cpg->selectNeuron(hip));
        QVERIFY(cpg->paramBox()->findText(QStringLiteral("swing_frequency")) >= 0);
        QCOMPARE(w.document()->undoStack()->count(), 1);

        QVERIFY(keptBySaveAndLoad(w, dir));
        const model::RobotDesign after = w.document()->design();
        w.document()->undoStack()->undo();
        QCOMPARE(w.document()->design(), before);
        QCOMPARE(cpg->modelBox()->currentText(), QStringLiteral("phase"));
        QCOMPARE(cpg->linkLabel(hip, thorax), QStringLiteral("w 1, \u03c8 90\u00b0"));
        w.document()->undoStack()->redo();
        QCOMPARE(w.document()->design(), after);
        QCOMPARE(cpg->modelBox()->currentText(), QStringLiteral("hopf"));
    }

    // the layout reads like the report's figures: the body in a row on top, a column per leg
    // in the template's order (LF, RF, LH, RH), masters first and marked; no two labels overlap
    void layoutPutsTheLegsInColumns() {
        const auto r = model::readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml"));
        QVERIFY(r.config);
        const widgets::CpgLayout layout = widgets::layoutCpg(r.config->design, 28);
        const auto at = [&layout](const char* id) { return layout.centres.at(QLatin1String(id)); };
        QCOMPARE(at("thorax").y(), at("hip_a").y());
        QCOMPARE(at("hip_b").y(), at("hip_a").y());
        for (const char* leg : {"leg_a.j0", "leg_b.j0", "leg_c.j0", "leg_d.j0"}) {
            QVERIFY(at(leg).y() > at("thorax").y() + 56);
            QCOMPARE(at(leg).y(), at("leg_a.j0").y());
            QVERIFY(layout.masters.contains(QLatin1String(leg)));
        }
        QVERIFY(!layout.masters.contains(QStringLiteral("thorax")));
        // LF, RF, LH, RH from left to right
        QVERIFY(at("leg_c.j0").x() < at("leg_d.j0").x());
        QVERIFY(at("leg_d.j0").x() < at("leg_a.j0").x());
        QVERIFY(at("leg_a.j0").x() < at("leg_b.j0").x());
        // each body neuron over the legs it drives: the links from the body do not cross
        std::vector<std::pair<QPointF, QPointF>> bodyToLeg;
        for (const auto& n : r.config->design.network().neurons)
            for (const auto& l : n.links)
                if (at(l.from.toLatin1().constData()).y() < at(n.id.toLatin1().constData()).y())
                    bodyToLeg.push_back({layout.centres.at(l.from), layout.centres.at(n.id)});
        QCOMPARE(int(bodyToLeg.size()), 4);
        for (const auto& [p1, q1] : bodyToLeg)
            for (const auto& [p2, q2] : bodyToLeg)
                if (p1.x() < p2.x())
                    QVERIFY(q1.x() < q2.x());
        QCOMPARE(layout.headings.front().text, QStringLiteral("body"));
        QVERIFY(std::any_of(layout.headings.begin(), layout.headings.end(),
                            [](const auto& h) { return h.text == QLatin1String("leg_c (LF)"); }));

        // a generated hexapod: six columns of legs, each topped by its master
        const auto hexapod =
            model::readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/hexapod.xml"));
        QVERIFY(hexapod.config);
        model::RobotDesign generated = symmetry::designCpg(hexapod.config->design).design;
        const widgets::CpgLayout six = widgets::layoutCpg(generated, 28);
        QCOMPARE(six.masters.size(), 6);
        std::set<double> columns;
        for (const QString& m : six.masters)
            columns.insert(six.centres.at(m).x());
        QCOMPARE(columns.size(), size_t(6));
        // (below the body's row: a leg's other neurons under its master)
        const double legTop = six.centres.at(*six.masters.begin()).y();
        for (const auto& [id, c] : six.centres)
            if (columns.count(c.x()) && !six.masters.contains(id) && c.y() >= legTop)
                QVERIFY(c.y() > legTop);

        // in the editor: the labels shown overlap no node and no other label
        MainWindow w;
        w.document()->reset(*hexapod.config, QString());
        w.editor()->generateCpg(QStringLiteral("auto"));
        CpgEditor* cpg = w.cpgEditor();
        std::vector<QRectF> labels, nodes;
        for (QGraphicsItem* item : cpg->scene()->items()) {
            if (item->data(3).toBool() && item->isVisible())
                labels.push_back(item->sceneBoundingRect());
            if (qgraphicsitem_cast<QGraphicsEllipseItem*>(item) && item->data(2).isValid())
                nodes.push_back(item->sceneBoundingRect());
        }
        QVERIFY(labels.size() >= 5);
        for (size_t i = 0; i < labels.size(); ++i) {
            for (size_t j = i + 1; j < labels.size(); ++j)
                QVERIFY(!labels[i].intersects(labels[j]));
            for (const QRectF& n : nodes)
                QVERIFY(!labels[i].intersects(n));
        }
    }

    // Enter in a value field applies it (one undo step); leaving it unchanged edits nothing
    void enterAppliesAValue() {
        MainWindow w;
        QVERIFY(w.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")));
        w.show();
        CpgEditor* cpg = w.cpgEditor();
        QVERIFY(cpg->selectNeuron(QStringLiteral("thorax")));
        cpg->paramBox()->setCurrentText(QStringLiteral("amplitude"));
        QDoubleSpinBox* value = cpg->valueBox();
        value->setFocus();
        value->selectAll();
        QTest::keyClicks(value, QStringLiteral("35"));
        QTest::keyClick(value, Qt::Key_Return);
        QCOMPARE(w.document()->undoStack()->count(), 1);
        const auto& thorax = w.document()->design().network().neurons;
        const auto it = std::find_if(thorax.begin(), thorax.end(),
                                     [](const auto& n) { return n.id == QLatin1String("thorax"); });
        QCOMPARE(it->params.at(QStringLiteral("amplitude")).value, 35.0);
        // again without a change: nothing
        QTest::keyClick(value, Qt::Key_Return);
        QCOMPARE(w.document()->undoStack()->count(), 1);
    }

    // a gait template: the shipped quadruped's legs carry their places, so it applies at once;
    // refused without a leg 0; applied again once the four legs are assigned by hand
    void gaitTemplatePersistsAndUndoes() {
        QTemporaryDir dir;
        MainWindow w;
        QVERIFY(w.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")));
        CpgEditor* cpg = w.cpgEditor();
        const model::RobotDesign before = w.document()->design();
        choose(cpg->gaitBox(), QStringLiteral("trot"));
        QCOMPARE(w.document()->design().network().gait, QStringLiteral("trot"));
        QCOMPARE(cpg->gaitLinkCount(), 12);
        w.document()->undoStack()->undo();
        QCOMPARE(w.document()->design(), before);

        // without a leg 0: refused, saying so
        setNeuronParam(cpg, QStringLiteral("leg_c.j0"), QStringLiteral("leg"), -1);
        const model::RobotDesign withoutLeg0 = w.document()->design();
        choose(cpg->gaitBox(), QStringLiteral("trot"));
        QVERIFY2(w.statusBar()->currentMessage().contains(QStringLiteral("no neuron is leg 0")),
                 qPrintable(w.statusBar()->currentMessage()));
        QCOMPARE(w.document()->design(), withoutLeg0);
        QCOMPARE(cpg->gaitBox()->currentData().toString(), QString());  // back to none
        QCOMPARE(w.document()->undoStack()->count(), 1);

        // a leg index used twice is refused; leg 0 by hand again, then the template
        setNeuronParam(cpg, QStringLiteral("leg_c.j0"), QStringLiteral("leg"), 1);
        QVERIFY(w.statusBar()->currentMessage().startsWith(QStringLiteral("Cannot edit neuron")));
        QCOMPARE(w.document()->design(), withoutLeg0);
        setNeuronParam(cpg, QStringLiteral("leg_c.j0"), QStringLiteral("leg"), 0);
        QVERIFY(!cpg->openBox()->isEnabled());  // a whole number, never open
        QCOMPARE(cpg->nodeLabel(QStringLiteral("leg_c.j0")), QStringLiteral("leg_c\nJ0 LF"));
        QCOMPARE(cpg->nodeLabel(QStringLiteral("leg_a.j0")), QStringLiteral("leg_a\nJ0 LH"));
        const model::RobotDesign withLegs = w.document()->design();
        QCOMPARE(withLegs, before);
        choose(cpg->gaitBox(), QStringLiteral("trot"));
        QCOMPARE(w.document()->design().network().gait, QStringLiteral("trot"));
        QCOMPARE(cpg->gaitLinkCount(), 12);  // each leg from the three others
        // (leg_c.j0's leg set twice in a row is one step; the template another)
        QCOMPARE(w.document()->undoStack()->count(), 2);

        QVERIFY(keptBySaveAndLoad(w, dir));
        const model::RobotDesign after = w.document()->design();
        w.document()->undoStack()->undo();
        QCOMPARE(w.document()->design(), withLegs);
        QCOMPARE(cpg->gaitBox()->currentData().toString(), QString());
        QCOMPARE(cpg->gaitLinkCount(), 0);
        w.document()->undoStack()->redo();
        QCOMPARE(w.document()->design(), after);
        QCOMPARE(cpg->gaitBox()->currentText(), QStringLiteral("trot"));
    }

    // Generate from structure: the CPG roombots design-cpg writes, as one undo step
    void generateFromStructurePersistsAndUndoes() {
        QTemporaryDir dir;
        MainWindow w;
        QVERIFY(w.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")));
        CpgEditor* cpg = w.cpgEditor();
        const model::RobotDesign before = w.document()->design();

        QAction* trot = nullptr;
        for (QAction* a : cpg->generateButton()->menu()->actions())
            if (a->data().toString() == QLatin1String("trot"))
                trot = a;
        QVERIFY(trot);
        trot->trigger();
        QCOMPARE(w.document()->undoStack()->count(), 1);
        QVERIFY(w.statusBar()->currentMessage().contains(QStringLiteral("coupled as a trot")));

        // what the command line writes for the same file and gait, read back
        symmetry::CpgDesignSettings settings;
        settings.gait = QStringLiteral("trot");
        model::RobotConfig original = w.document()->config();
        original.design = before;
        const auto expected =
            model::parseConfig(model::writeConfig(symmetry::withDesignedCpg(original, settings)),
                               QStringLiteral("design-cpg.xml"));
        QVERIFY2(expected.config, qPrintable(expected.errorText()));
        QCOMPARE(w.document()->design(), expected.config->design);
        QCOMPARE(cpg->nodeCount(), 7);
        QVERIFY(neuron(w.document()->design(), QStringLiteral("leg_a.j0")));
        QCOMPARE(static_cast<int>(model::openParameters(w.document()->design()).size()), 6);

        QVERIFY(keptBySaveAndLoad(w, dir));
        const model::RobotDesign after = w.document()->design();
        w.document()->undoStack()->undo();
        QCOMPARE(w.document()->design(), before);
        w.document()->undoStack()->redo();
        QCOMPARE(w.document()->design(), after);

        // a gait that does not fit the robot is refused: the snake has no four legs
        QVERIFY(w.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/snake.xml")));
        const model::RobotDesign snake = w.document()->design();
        trot->trigger();
        QVERIFY(w.statusBar()->currentMessage().contains(QStringLiteral("needs 4 legs")));
        QCOMPARE(w.document()->design(), snake);
        QCOMPARE(w.document()->undoStack()->count(), 0);
    }
};

QTEST_MAIN(TestCpgEditor)
#include "test_cpg_editor.moc"
