// The assembly editor driven as a user drives it: clicking faces in the 3D view, choosing
// the new module's face and rotation, setting joints and rotations in the property panel,
// undo/redo, saving, opening broken files and closing with unsaved changes.
#include "core/model/config_xml.h"
#include "core/model/parameters.h"
#include "sim/export/exporters.h"
#include "sim/learning.h"
#include "sim/optimization_session.h"
#include "widgets/assembly_view.h"
#include "widgets/attach_panel.h"
#include "widgets/design_document.h"
#include "widgets/main_window.h"
#include "widgets/module_tree_model.h"
#include "widgets/optimization_panel.h"
#include "widgets/property_panel.h"
#include "widgets/simulation_panel.h"
#include "widgets/symmetry_panel.h"

#include <QAction>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMenu>
#include <QMenuBar>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTreeView>
#include <QtTest>
#include <cmath>
#include <deque>

using namespace roombots;
using widgets::MainWindow;

namespace {

// a main window whose questions the test answers
class ScriptedWindow : public MainWindow {
public:
    std::deque<UnsavedChoice> unsavedAnswers;
    int unsavedQuestions = 0;
    QString saveFileName;
    QString exportFileName;
    QStringList exportFormats;
    QStringList errors;

protected:
    UnsavedChoice askUnsavedChanges() override {
        ++unsavedQuestions;
        if (unsavedAnswers.empty())
            return UnsavedChoice::Cancel;
        const UnsavedChoice c = unsavedAnswers.front();
        unsavedAnswers.pop_front();
        return c;
    }
    QString askOpenFileName() override { return QString(); }
    QString askSaveFileName() override { return saveFileName; }
    QString askExportFileName(const QString& format) override {
        exportFormats << format;
        return exportFileName;
    }
    void showError(const QString& title, const QString& text) override {
        errors << title + QLatin1Char('\n') + text;
    }

public:
    std::deque<bool> confirmAnswers;
    QStringList confirmQuestions;

protected:
    bool askConfirmation(const QString& title, const QString& text) override {
        confirmQuestions << title + QLatin1Char('\n') + text;
        if (confirmAnswers.empty())
            return false;
        const bool yes = confirmAnswers.front();
        confirmAnswers.pop_front();
        return yes;
    }
};

// the action of a menu called text (without '&'), or null
QAction* menuAction(MainWindow& w, const QString& text) {
    for (QAction* menu : w.menuBar()->actions())
        if (menu->menu())
            for (QAction* a : menu->menu()->actions())
                if (a->text().remove(QLatin1Char('&')).startsWith(text))
                    return a;
    return nullptr;
}

// points the camera at a face from outside along its normal, then clicks the middle of the
// view with the mouse
void clickFace(MainWindow& w, const QString& id, model::Face face) {
    widgets::AssemblyView* view = w.assemblyView();
    const model::RobotDesign& d = w.document()->design();
    const Eigen::Isometry3d pose =
        model::facePose(view->picker().poses()[static_cast<size_t>(d.indexOf(id))], face);
    const Eigen::Vector3d n = pose.linear().col(2);
    widgets::OrbitCamera& cam = view->camera();
    cam.target = pose.translation();
    cam.distance = 0.6;
    cam.azimuth = std::atan2(n.y(), n.x()) * 180 / M_PI;
    cam.elevation = std::clamp(std::asin(n.z()) * 180 / M_PI, -80.0, 80.0);
    view->cameraChanged();
    QWidget* target = view->viewportWidget();
    const QSize size = view->viewportSize();
    QTest::mouseClick(target, Qt::LeftButton, Qt::NoModifier,
                      QPoint(size.width() / 2, size.height() / 2));
}

// the structure of a design: per module (in order) name, joints, parent index and connection
struct ModuleShape {
    QString name;
    std::array<double, 3> joints;
    int parent;
    int parentFace, childFace, rotation;
    bool operator==(const ModuleShape& o) const {
        return name == o.name && joints == o.joints && parent == o.parent &&
               parentFace == o.parentFace && childFace == o.childFace && rotation == o.rotation;
    }
};
std::vector<ModuleShape> shapeOf(const model::RobotDesign& d) {
    std::vector<ModuleShape> s;
    for (int i = 0; i < d.moduleCount(); ++i) {
        const model::Module& m = d.modules()[static_cast<size_t>(i)];
        ModuleShape ms{m.name, m.joints, d.parentIndex(i), -1, -1, -1};
        if (m.connection) {
            ms.parentFace = static_cast<int>(m.connection->parentFace);
            ms.childFace = static_cast<int>(m.connection->childFace);
            ms.rotation = m.connection->rotation;
        }
        s.push_back(ms);
    }
    return s;
}

// root poses equal to the precision of the pose fields
bool samePose(const model::RootPose& a, const model::RootPose& b) {
    const double d[6] = {a.x - b.x,       a.y - b.y,         a.z - b.z,
                         a.roll - b.roll, a.pitch - b.pitch, a.yaw - b.yaw};
    return std::all_of(std::begin(d), std::end(d), [](double v) { return std::abs(v) < 1e-3; });
}

model::RobotDesign quadruped() {
    const auto r = model::readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml"));
    return r.config ? r.config->design : model::RobotDesign();
}

void selectInTree(MainWindow& w, const QString& id) {
    QTreeView* tree = w.moduleTree();
    const QModelIndex index = w.moduleTreeModel()->indexOfModule(id);
    QVERIFY(index.isValid());
    tree->scrollTo(index);
    QTest::mouseClick(tree->viewport(), Qt::LeftButton, Qt::NoModifier,
                      tree->visualRect(index).center());
}

}  // namespace

class TestMainWindow : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true);
        QSettings().clear();
    }

    void buildsTheQuadrupedByClicking() {
        ScriptedWindow w;
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QUndoStack* undo = w.document()->undoStack();
        std::vector<model::RobotDesign> steps{w.document()->design()};
        auto record = [&] {
            steps.push_back(w.document()->design());
            QCOMPARE(undo->count(), static_cast<int>(steps.size()) - 1);
            QCOMPARE(undo->index(), undo->count());
        };
        const QString root = w.document()->design().modules()[0].id;
        widgets::PropertyPanel* props = w.propertyPanel();
        widgets::AttachPanel* attach = w.attachPanel();

        // the body: selected in the tree, renamed, hips and thorax set
        selectInTree(w, root);
        QCOMPARE(w.selectedModule(), root);
        QCOMPARE(w.assemblyView()->selectedModule(), root);
        QCOMPARE(props->moduleId(), root);
        props->nameEdit()->selectAll();
        QTest::keyClicks(props->nameEdit(), QStringLiteral("Body"));
        QTest::keyClick(props->nameEdit(), Qt::Key_Return);
        QCOMPARE(w.document()->design().modules()[0].name, QStringLiteral("Body"));
        record();
        const double bodyJoints[3] = {60, 180, -60};
        for (int j = 0; j < 3; ++j) {
            props->jointSpinBox(j)->setValue(bodyJoints[j]);
            QCOMPARE(w.document()->design().modules()[0].joints[static_cast<size_t>(j)],
                     bodyJoints[j]);
            QCOMPARE(props->jointSlider(j)->value(), static_cast<int>(bodyJoints[j]));
            record();
        }
        QVERIFY(undo->undoText().contains(QStringLiteral("J2")));
        // the root pose: one undo step however many fields change
        const double pose[6] = {0, 0, 0.2, -135, -19.4712, 45};
        for (int i = 0; i < 6; ++i)
            props->poseSpinBox(i)->setValue(pose[i]);
        QCOMPARE(w.document()->design().rootPose().z, 0.2);
        QCOMPARE(w.document()->design().rootPose().yaw, 45.0);
        record();

        // four legs, each by clicking the body's free face and choosing face A-y at 270 deg;
        // the last one is attached at 0 deg and turned afterwards in the property panel
        const struct {
            const char* id;
            model::Face face;
            const char* name;
        } legs[] = {{"leg_a", model::Face::AmX, "Leg on body A-x"},
                    {"leg_b", model::Face::ApY, "Leg on body A+y"},
                    {"leg_c", model::Face::BmY, "Leg on body B-y"},
                    {"leg_d", model::Face::BpX, "Leg on body B+x"}};
        for (const auto& leg : legs) {
            const QString id = QString::fromLatin1(leg.id);
            const bool last = id == QLatin1String("leg_d");
            clickFace(w, root, leg.face);
            QCOMPARE(w.selectedModule(), root);
            QVERIFY(w.selectedFace());
            QCOMPARE(*w.selectedFace(), leg.face);
            QCOMPARE(w.assemblyView()->selectedFace(), std::optional<model::Face>(leg.face));
            QVERIFY(attach->isEnabled());
            QCOMPARE(attach->parentFace(), leg.face);
            attach->faceBox()->setCurrentIndex(attach->faceBox()->findText(QStringLiteral("A-y")));
            attach->rotationBox()->setCurrentIndex(last ? 0 : 3);
            attach->idEdit()->setText(id);
            attach->nameEdit()->setText(QString::fromLatin1(leg.name));
            // the preview shows the new module before anything is added
            QCOMPARE(w.assemblyView()->previewModule(), id);
            QCOMPARE(w.document()->design().module(id), nullptr);
            QTest::mouseClick(attach->attachButton(), Qt::LeftButton);
            QVERIFY2(w.document()->design().module(id),
                     qPrintable(w.statusBar()->currentMessage()));
            QVERIFY(w.assemblyView()->previewModule().isEmpty());
            QCOMPARE(w.selectedModule(), id);
            QCOMPARE(w.moduleTreeModel()->moduleId(w.moduleTree()->currentIndex()), id);
            QVERIFY(undo->undoText().contains(id));
            record();
            if (last) {
                props->rotationBox()->setCurrentIndex(3);
                QCOMPARE(w.document()->design().module(id)->connection->rotation, 3);
                record();
            }
        }
        // a face in use is no longer free: clicking it selects the module in front
        clickFace(w, root, model::Face::AmX);
        QCOMPARE(w.selectedModule(), QStringLiteral("leg_a"));
        QVERIFY(!w.selectedFace() || w.selectedModule() != root);

        // a refused attach (the id is taken) says why in the status bar and changes nothing
        clickFace(w, root, model::Face::AmZ);
        QCOMPARE(w.selectedFace(), std::optional<model::Face>(model::Face::AmZ));
        attach->idEdit()->setText(QStringLiteral("leg_a"));
        QVERIFY(!attach->noteLabel()->text().isEmpty());
        QTest::mouseClick(attach->attachButton(), Qt::LeftButton);
        QVERIFY(w.statusBar()->currentMessage().contains(QStringLiteral("leg_a")));
        QCOMPARE(w.document()->design(), steps.back());
        QCOMPARE(undo->count(), static_cast<int>(steps.size()) - 1);

        // the result is the report's quadruped, placed as in the file
        QVERIFY(shapeOf(w.document()->design()) == shapeOf(quadruped()));
        QVERIFY(samePose(w.document()->design().rootPose(), quadruped().rootPose()));

        // undo every step back to the start, then redo every step
        for (int i = static_cast<int>(steps.size()) - 2; i >= 0; --i) {
            undo->undo();
            QCOMPARE(w.document()->design(), steps[static_cast<size_t>(i)]);
            QCOMPARE(w.moduleTreeModel()->design(), steps[static_cast<size_t>(i)]);
        }
        QVERIFY(!w.document()->isModified());
        for (size_t i = 1; i < steps.size(); ++i) {
            undo->redo();
            QCOMPARE(w.document()->design(), steps[i]);
        }
        QVERIFY(w.document()->isModified());

        // saved and read back, it has the quadruped's modules, connections and joints
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        w.saveFileName = dir.filePath(QStringLiteral("built.xml"));
        QTest::keyClick(&w, Qt::Key_S, Qt::ControlModifier);
        QTRY_VERIFY(!w.document()->isModified());
        QCOMPARE(w.document()->filePath(), w.saveFileName);
        QCOMPARE(w.recentFiles().value(0), QFileInfo(w.saveFileName).absoluteFilePath());
        const auto saved = model::readConfigFile(w.saveFileName);
        QVERIFY2(saved.config, qPrintable(saved.errorText()));
        QVERIFY(shapeOf(saved.config->design) == shapeOf(quadruped()));
        QVERIFY(samePose(saved.config->design.rootPose(), quadruped().rootPose()));
        QCOMPARE(w.unsavedQuestions, 0);
    }

    // Learn to walk: one button, the run live in the Optimization dock, then the learned
    // robot in the design as one undo step, playing
    void learnsToWalkAsOneUndoStep() {
        ScriptedWindow w;
        model::RobotConfig three;
        model::RobotDesign d(QStringLiteral("m0"));
        d.addModule(QStringLiteral("m0"), model::Face::BpX, QStringLiteral("m1"), model::Face::AmX,
                    0);
        d.addModule(QStringLiteral("m1"), model::Face::BpX, QStringLiteral("m2"), model::Face::AmX,
                    1);
        model::RootPose high;
        high.z = 0.3;
        d.setRootPose(high);
        three.design = d;
        three.simulation.duration = 1;
        w.document()->reset(three, QString());
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        auto* panel = w.findChild<widgets::OptimizationPanel*>();
        QVERIFY(panel);
        QPushButton* learn = nullptr;
        for (QPushButton* b : panel->findChildren<QPushButton*>())
            if (b->text() == QLatin1String("Learn to walk"))
                learn = b;
        QVERIFY(learn && learn->isEnabled());
        QSignalSpy rows(panel, &widgets::OptimizationPanel::iterationShown);
        learn->click();
        QVERIFY(panel->isLearning());
        // the design is untouched while it learns
        QCOMPARE(w.document()->undoStack()->count(), 0);
        QTRY_VERIFY_WITH_TIMEOUT(w.document()->undoStack()->count() == 1, 180000);
        QVERIFY(rows.count() > 0);
        QCOMPARE(w.document()->undoStack()->text(0), QStringLiteral("Learn to walk"));
        const model::RobotConfig& learned = w.document()->config();
        QVERIFY(!learned.design.network().neurons.empty());
        const int open = model::parameterSpace(learned).size();
        QVERIFY(open >= 1 && open <= 10);
        QVERIFY(learned.simulation.settleAuto);
        QVERIFY(learned.design.rootPose().z < 0.3);
        // the learned best, applied: the panel's best parameters are the design's now
        QVERIFY(panel->session() && panel->session()->result() &&
                panel->session()->result()->hasBest());
        QCOMPARE(model::writeConfig(model::withParameters(
                     learned, panel->session()->result()->run.bestParameters)),
                 model::writeConfig(learned));
        QTRY_VERIFY(w.simulationPanel()->isPlaying());
        // one undo step back to the robot as it was; the run's results stay, its best does
        // not apply to the robot as it was, and applies again after Redo
        const size_t rowsShown = panel->rows().size();
        w.document()->undoStack()->undo();
        QCOMPARE(w.document()->design(), d);
        QVERIFY(w.document()->config().simulation == three.simulation);
        QVERIFY(!w.document()->isModified());
        QCOMPARE(panel->rows().size(), rowsShown);
        QVERIFY(!panel->startsLabel()->text().isEmpty());
        QVERIFY(!panel->applyButton()->isEnabled());
        QVERIFY2(panel->progressLabel()->text().contains(QStringLiteral("does not apply")),
                 qPrintable(panel->progressLabel()->text()));
        w.document()->undoStack()->redo();
        QVERIFY(panel->applyButton()->isEnabled());
        QVERIFY(panel->watchButton()->isEnabled());
        // another document: the results were the other one's
        w.unsavedAnswers = {MainWindow::UnsavedChoice::Discard};
        QVERIFY(w.newDocument());
        QVERIFY(panel->rows().empty());
        QVERIFY(!panel->applyButton()->isEnabled());
    }

    // a new robot rests on the ground; Edit > Place on Ground puts any robot there, as one
    // undo step
    void placesTheRobotOnTheGround() {
        ScriptedWindow w;
        QVERIFY(std::abs(sim::lowestPoint(w.document()->design())) < 1e-9);
        QVERIFY(w.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")));
        const model::RobotDesign file = w.document()->design();
        QVERIFY(sim::lowestPoint(file) > 0.01);  // (the file's robot starts in the air)
        auto* ground = w.findChild<QAction*>(QStringLiteral("placeOnGroundAction"));
        QVERIFY(ground);
        ground->trigger();
        QCOMPARE(w.document()->undoStack()->count(), 1);
        QVERIFY(std::abs(sim::lowestPoint(w.document()->design())) < 1e-9);
        QVERIFY2(w.statusBar()->currentMessage().contains(QStringLiteral("down")),
                 qPrintable(w.statusBar()->currentMessage()));
        // already there: nothing to undo
        ground->trigger();
        QCOMPARE(w.document()->undoStack()->count(), 1);
        w.document()->undoStack()->undo();
        QCOMPARE(w.document()->design(), file);
        QVERIFY(w.newDocument());
        QVERIFY(std::abs(sim::lowestPoint(w.document()->design())) < 1e-9);
    }

    void treeAndViewSelectTogether() {
        ScriptedWindow w;
        w.show();
        QVERIFY(w.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")));
        selectInTree(w, QStringLiteral("leg_c"));
        QCOMPARE(w.assemblyView()->selectedModule(), QStringLiteral("leg_c"));
        QCOMPARE(w.propertyPanel()->moduleId(), QStringLiteral("leg_c"));
        // a click on a used face of the body hits leg_a in front of it
        clickFace(w, QStringLiteral("body"), model::Face::AmX);
        QCOMPARE(w.assemblyView()->selectedModule(), QStringLiteral("leg_a"));
        QCOMPARE(w.moduleTreeModel()->moduleId(w.moduleTree()->currentIndex()),
                 QStringLiteral("leg_a"));
        // deleting from the panel removes the subtree, undo brings it back
        QTest::mouseClick(w.propertyPanel()->deleteButton(), Qt::LeftButton);
        QCOMPARE(w.document()->design().module(QStringLiteral("leg_a")), nullptr);
        QVERIFY(w.selectedModule().isEmpty());
        w.document()->undoStack()->undo();
        QCOMPARE(w.document()->design(), quadruped());
    }

    void symmetryViewAnalysesAndAppliesThePosture() {
        ScriptedWindow w;
        w.show();
        QVERIFY(w.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")));
        // the hips out of their symmetric posture first
        w.selectModule(QStringLiteral("body"));
        w.propertyPanel()->jointSpinBox(0)->setValue(10);
        const model::RobotDesign bent = w.document()->design();

        widgets::SymmetryPanel* panel = w.symmetryPanel();
        QVERIFY(!panel->applyButton()->isEnabled());
        QTest::mouseClick(panel->analyseButton(), Qt::LeftButton);
        QVERIFY(panel->analysis());
        const auto& a = *panel->analysis();
        QCOMPARE(a.tree.role[0], symmetry::Role::Body);
        for (int i = 1; i < 5; ++i)
            QCOMPARE(a.tree.role[static_cast<size_t>(i)], symmetry::Role::Effector);
        QVERIFY(panel->generatorList()->count() > 0);
        QVERIFY(panel->pairList()->count() > 0);

        // selecting a pair highlights both of its modules
        panel->pairList()->setCurrentRow(0);
        const symmetry::PairSymmetry& p = a.symmetricPairs[0];
        const QStringList pair{bent.modules()[static_cast<size_t>(p.a)].id,
                               bent.modules()[static_cast<size_t>(p.b)].id};
        QCOMPARE(w.assemblyView()->highlighted(), pair);

        // applying the posture is one undoable edit that makes the hips symmetric
        const int steps = w.document()->undoStack()->count();
        QTest::mouseClick(panel->applyButton(), Qt::LeftButton);
        QCOMPARE(w.document()->undoStack()->count(), steps + 1);
        const auto& body = w.document()->design().modules()[0].joints;
        QVERIFY2(std::abs(body[2] + body[0]) < 1.0, qPrintable(QString::number(body[0])));
        QVERIFY(!(w.document()->design() == bent));
        QVERIFY(!panel->analysis());  // stale after the edit
        // the outcome is said below the button
        QVERIFY2(panel->feedbackLabel()->text().contains(QStringLiteral("most symmetric posture")),
                 qPrintable(panel->feedbackLabel()->text()));
        // analysed once, the dock follows the design: the edit is analysed in its turn
        QVERIFY(panel->isAnalysisDue());
        QTRY_VERIFY(panel->analysis());
        QVERIFY(panel->pairList()->count() > 0);
        QVERIFY(panel->feedbackLabel()->text().contains(QStringLiteral("most symmetric posture")));
        w.document()->undoStack()->undo();
        QCOMPARE(w.document()->design(), bent);
        // a module deleted: analysed again, one module fewer
        w.selectModule(QStringLiteral("leg_d"));
        w.propertyPanel()->deleteButton()->click();
        QVERIFY(!w.document()->design().module(QStringLiteral("leg_d")));
        QTRY_VERIFY(panel->analysis());
        QCOMPARE(panel->analysis()->tree.role.size(), size_t(4));
    }

    // the hexapod: the labelled graph has no symmetry, the plain module tree's leg pairs are
    // listed beside it; the summary explains the elected root and shows the role colours
    void symmetryDockShowsBothGraphs() {
        ScriptedWindow w;
        QVERIFY(w.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/hexapod.xml")));
        widgets::SymmetryPanel* panel = w.symmetryPanel();
        QVERIFY(panel->analyse());
        const auto& a = *panel->analysis();
        QVERIFY(a.symmetricPairs.empty());
        QCOMPARE(panel->pairList()->count(), 1);
        QCOMPARE(panel->pairList()->item(0)->text(), QStringLiteral("none"));
        QCOMPARE(int(a.plainSymmetricPairs.size()), panel->plainPairList()->count());
        QVERIFY(panel->plainPairList()->count() >= 6);
        QVERIFY(panel->plainGeneratorList()->count() >= 1);
        // a plain pair highlights its legs in 3D
        panel->plainPairList()->setCurrentRow(0);
        QCOMPARE(w.assemblyView()->highlighted().size(), 2);
        const QString summary = panel->summaryLabel()->text();
        const QString root = w.document()->design().modules()[size_t(a.tree.root)].id;
        QVERIFY2(summary.contains(QStringLiteral("Root <b>%1</b>").arg(root)) &&
                     summary.contains(QStringLiteral("centre of the module tree")),
                 qPrintable(summary));
        if (a.tree.root != 0)
            QVERIFY(summary.contains(QStringLiteral("off-centre")));
        // the role colours of the 3D view
        QVERIFY(summary.contains(QStringLiteral("#3465a4")));
        QVERIFY(summary.contains(QStringLiteral("#ce5c00")));
    }

    void brokenFileShowsTheErrorAndKeepsTheDesign() {
        QTemporaryDir dir;
        const QString broken = dir.filePath(QStringLiteral("broken.xml"));
        QFile f(broken);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(
            "<?xml version=\"1.0\"?>\n<roombot_config version=\"1\" name=\"x\">\n"
            "  <module_tree>\n    <module id=\"a\">\n      <joints j0=\"abc\"/>\n"
            "    </module>\n  </module_tree>\n</roombot_config>\n");
        f.close();

        ScriptedWindow w;
        w.show();
        const QString good = QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml");
        QVERIFY(w.openFile(good));
        const model::RobotDesign before = w.document()->design();
        QVERIFY(!w.openFile(broken));
        QCOMPARE(w.errors.size(), 1);
        QVERIFY2(QRegularExpression(QStringLiteral("broken\\.xml:\\d+:\\d+: "))
                     .match(w.errors[0])
                     .hasMatch(),
                 qPrintable(w.errors[0]));
        QVERIFY(w.lastError().contains(QStringLiteral("broken.xml:")));
        QCOMPARE(w.document()->design(), before);
        QCOMPARE(w.document()->filePath(), good);
        QVERIFY(!w.document()->isModified());
        QCOMPARE(w.recentFiles().value(0), QFileInfo(good).absoluteFilePath());

        // two recent files of one name: File > Open Recent says which folder each is in
        QTemporaryDir other;
        const QString twin = other.filePath(QStringLiteral("quadruped.xml"));
        QVERIFY(QFile::copy(good, twin));
        QVERIFY(w.openFile(twin));
        QAction* recent = menuAction(w, QStringLiteral("Open Recent"));
        QVERIFY(recent && recent->menu());
        QStringList texts;
        for (QAction* a : recent->menu()->actions())
            texts << a->text();
        QVERIFY2(texts.contains(QStringLiteral("quadruped.xml (in %1)").arg(other.path())),
                 qPrintable(texts.join(QStringLiteral(" | "))));
        QVERIFY2(texts.contains(
                     QStringLiteral("quadruped.xml (in %1)").arg(QFileInfo(good).absolutePath())),
                 qPrintable(texts.join(QStringLiteral(" | "))));
    }

    void closingWithUnsavedChangesAsks() {
        ScriptedWindow w;
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        // unmodified: closes without a question
        {
            ScriptedWindow clean;
            clean.show();
            QVERIFY(clean.close());
            QCOMPARE(clean.unsavedQuestions, 0);
        }
        const QString root = w.document()->design().modules()[0].id;
        w.selectModule(root);
        w.propertyPanel()->jointSpinBox(1)->setValue(90);
        QVERIFY(w.document()->isModified());
        QVERIFY(w.isWindowModified());

        // cancel keeps the window and the edit
        w.unsavedAnswers = {MainWindow::UnsavedChoice::Cancel};
        QVERIFY(!w.close());
        QCOMPARE(w.unsavedQuestions, 1);
        QVERIFY(w.isVisible());
        QCOMPARE(w.document()->design().modules()[0].joints[1], 90.0);

        // New asks too; save writes the file first
        QTemporaryDir dir;
        w.saveFileName = dir.filePath(QStringLiteral("kept.xml"));
        w.unsavedAnswers = {MainWindow::UnsavedChoice::Save};
        QVERIFY(w.newDocument());
        QCOMPARE(w.unsavedQuestions, 2);
        const auto kept = model::readConfigFile(w.saveFileName);
        QVERIFY(kept.config);
        QCOMPARE(kept.config->design.modules()[0].joints[1], 90.0);
        QCOMPARE(w.document()->design().moduleCount(), 1);
        QCOMPARE(w.document()->design().modules()[0].joints[1], 0.0);

        // discard closes
        w.selectModule(w.document()->design().modules()[0].id);
        w.propertyPanel()->jointSpinBox(0)->setValue(120);
        w.unsavedAnswers = {MainWindow::UnsavedChoice::Discard};
        QVERIFY(w.close());
        QCOMPARE(w.unsavedQuestions, 3);
    }

    // Ctrl+Z undoes the design's last step even while a Properties spin box has the focus
    // (just after a value was typed and entered in it), and Ctrl+Shift+Z redoes it
    void undoWorksFromAFocusedSpinBox() {
        ScriptedWindow w;
        QVERIFY(w.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")));
        w.show();
        QApplication::setActiveWindow(&w);
        QVERIFY(QTest::qWaitForWindowActive(&w));
        w.selectModule(QStringLiteral("leg_a"));
        QDoubleSpinBox* spin = w.propertyPanel()->jointSpinBox(0);
        spin->setFocus();
        QVERIFY(spin->hasFocus());
        spin->selectAll();
        QTest::keyClicks(spin, QStringLiteral("45"));
        QTest::keyClick(spin, Qt::Key_Return);
        QCOMPARE(w.document()->design().module(QStringLiteral("leg_a"))->joints[0], 45.0);
        QCOMPARE(w.document()->undoStack()->count(), 1);
        QVERIFY(spin->hasFocus());
        QTest::keyClick(spin, Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(w.document()->design().module(QStringLiteral("leg_a"))->joints[0], 0.0);
        QCOMPARE(w.document()->undoStack()->index(), 0);
        // the status bar says what went back
        QVERIFY2(w.lastMessage().startsWith(QStringLiteral("Undone: Set leg_a J0 to 45")),
                 qPrintable(w.lastMessage()));
        QCOMPARE(spin->value(), 0.0);
        QTest::keyClick(spin, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
        QCOMPARE(w.document()->design().module(QStringLiteral("leg_a"))->joints[0], 45.0);
        // text typed and not entered yet: Ctrl+Z undoes the typing, not the design
        const int index = w.document()->undoStack()->index();
        spin->selectAll();
        QTest::keyClicks(spin, QStringLiteral("30"));
        QTest::keyClick(spin, Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(w.document()->undoStack()->index(), index);
        QCOMPARE(w.document()->design().module(QStringLiteral("leg_a"))->joints[0], 45.0);
        QVERIFY(!spin->text().startsWith(QStringLiteral("30")));
        // the name field too
        w.propertyPanel()->nameEdit()->setFocus();
        QTest::keyClick(w.propertyPanel()->nameEdit(), Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(w.document()->undoStack()->index(), 0);
        QVERIFY(w.close());
    }

    // Del on a module with modules below it asks; the status bar says what went; the root
    // is refused with the reason
    void deleteAsksAndSaysWhatWent() {
        ScriptedWindow w;
        model::RobotConfig config =
            *model::readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")).config;
        QVERIFY(config.design
                    .addModule(QStringLiteral("leg_a"), model::Face::BpX, QStringLiteral("toe"),
                               model::Face::AmX, 0)
                    .ok());
        w.document()->reset(config, QString());
        QAction* del = menuAction(w, QStringLiteral("Delete Module"));
        QVERIFY(del);
        w.selectModule(QStringLiteral("leg_a"));
        QVERIFY(del->isEnabled());
        // cancelled: asked, nothing deleted
        w.confirmAnswers = {false};
        del->trigger();
        QCOMPARE(w.confirmQuestions.size(), 1);
        QVERIFY(w.confirmQuestions.first().contains(QStringLiteral("toe")));
        QVERIFY(w.document()->design().module(QStringLiteral("toe")));
        // confirmed: one step, said in the status bar
        w.confirmAnswers = {true};
        del->trigger();
        QVERIFY(!w.document()->design().module(QStringLiteral("leg_a")));
        QCOMPARE(w.document()->undoStack()->count(), 1);
        QVERIFY2(w.statusBar()->currentMessage().contains(QStringLiteral("Deleted leg_a")),
                 qPrintable(w.statusBar()->currentMessage()));
        QVERIFY(w.statusBar()->currentMessage().contains(QStringLiteral("toe")));
        // a leaf goes without a question
        w.selectModule(QStringLiteral("leg_b"));
        del->trigger();
        QCOMPARE(w.confirmQuestions.size(), 2);
        QVERIFY(!w.document()->design().module(QStringLiteral("leg_b")));
        // the root stays, and Delete says why
        w.selectModule(QStringLiteral("body"));
        QVERIFY(del->isEnabled());
        del->trigger();
        QVERIFY(w.document()->design().module(QStringLiteral("body")));
        QVERIFY2(w.lastMessage().contains(QStringLiteral("root module")),
                 qPrintable(w.lastMessage()));
    }

    // Edit > Copy, Paste (on the selected free face) and Mirror from the menu
    void copyPasteAndMirrorFromTheMenu() {
        ScriptedWindow w;
        model::RobotConfig config =
            *model::readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")).config;
        QVERIFY(config.design.removeModule(QStringLiteral("leg_d")).ok());
        w.document()->reset(config, QString());
        QAction* copy = menuAction(w, QStringLiteral("Copy Subtree"));
        QAction* paste = menuAction(w, QStringLiteral("Paste"));
        QAction* mirror = menuAction(w, QStringLiteral("Mirror Subtree"));
        QVERIFY(copy && paste && mirror);
        QVERIFY(!paste->isEnabled());
        w.selectModule(QStringLiteral("leg_a"));
        copy->trigger();
        QVERIFY(paste->isEnabled());
        QCOMPARE(paste->text().remove(QLatin1Char('&')), QStringLiteral("Paste leg_a"));
        // pasting needs a free face
        paste->trigger();
        QVERIFY(w.lastMessage().contains(QStringLiteral("free face")));
        w.selectFace(QStringLiteral("body"), model::Face::BpX);
        paste->trigger();
        QCOMPARE(w.selectedModule(), QStringLiteral("leg_a_2"));
        QCOMPARE(w.document()->undoStack()->count(), 1);
        w.document()->undoStack()->undo();
        // mirror the selected leg
        w.selectModule(QStringLiteral("leg_a"));
        mirror->trigger();
        QVERIFY(w.document()->design().module(w.selectedModule()));
        QCOMPARE(w.document()->design().module(w.selectedModule())->connection->parentFace,
                 model::Face::BpX);
        QVERIFY(w.lastMessage().startsWith(QStringLiteral("Mirrored leg_a")));
    }

    // the window fits a 1024x700 screen, and the docks' arrangement is remembered
    void fitsASmallScreenAndRemembersItsLayout() {
        {
            ScriptedWindow w;
            QVERIFY(w.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")));
            w.show();
            QVERIFY(QTest::qWaitForWindowExposed(&w));
            const QSize least = w.minimumSizeHint();
            QVERIFY2(least.width() <= 1000 && least.height() <= 660,
                     qPrintable(QStringLiteral("%1x%2").arg(least.width()).arg(least.height())));
            w.resize(1024, 700);
            QTRY_COMPARE(w.size(), QSize(1024, 700));
            // every dock is there, the bottom ones in tabs
            QVERIFY(w.simulationDock()->isVisible());
            QVERIFY(!w.tabifiedDockWidgets(w.simulationDock()).isEmpty());
            w.cpgDock()->hide();
            QVERIFY(w.close());
        }
        ScriptedWindow again;
        QVERIFY(again.cpgDock()->isHidden());
        again.resetLayout();
        QVERIFY(!again.cpgDock()->isHidden());
        QVERIFY(again.lastMessage().contains(QStringLiteral("default")));
        QVERIFY(again.close());
        // (the next test starts with the default layout)
        QSettings().remove(QStringLiteral("layout"));
    }

    // File > Open Example lists the shipped robots and opens them
    void openExampleFromTheMenu() {
        ScriptedWindow w;
        QAction* examples = menuAction(w, QStringLiteral("Open Example"));
        QVERIFY(examples && examples->menu());
        QAction* hexapod = nullptr;
        for (QAction* a : examples->menu()->actions())
            if (a->text() == QLatin1String("hexapod"))
                hexapod = a;
        QVERIFY(hexapod);
        QVERIFY(examples->menu()->actions().size() >= 5);
        const QStringList recent = w.recentFiles();
        hexapod->trigger();
        QVERIFY(w.document()->design().module(QStringLiteral("l1")));
        QCOMPARE(w.recentFiles(), recent);  // (not a file of the user's)
        // an untitled copy: Save asks where (a name without suffix gets .xml), the shipped
        // example stays as it is
        QVERIFY(w.document()->filePath().isEmpty());
        QVERIFY2(w.statusBar()->currentMessage().contains(QStringLiteral("untitled copy")),
                 qPrintable(w.statusBar()->currentMessage()));
        QTemporaryDir dir;
        w.saveFileName = dir.filePath(QStringLiteral("mine"));
        QAction* save = menuAction(w, QStringLiteral("Save"));  // (File > Save comes first)
        QVERIFY(save && save->text().remove(QLatin1Char('&')) == QLatin1String("Save"));
        save->trigger();
        QCOMPARE(w.document()->filePath(), dir.filePath(QStringLiteral("mine.xml")));
        QVERIFY(QFileInfo::exists(dir.filePath(QStringLiteral("mine.xml"))));
    }

    // Help lists the shortcuts (Save As on Ctrl+Shift+S among them) and says what this is
    void helpListsTheShortcuts() {
        ScriptedWindow w;
        QMap<QString, QString> keys;
        for (const auto& [what, key] : w.keyboardShortcuts())
            keys[what] = key;
        QCOMPARE(keys.value(QStringLiteral("Save As\u2026")),
                 QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S).toString(QKeySequence::NativeText));
        QCOMPARE(keys.value(QStringLiteral("Undo")),
                 QKeySequence(QKeySequence::Undo).toString(QKeySequence::NativeText));
        QVERIFY(keys.value(QStringLiteral("Redo")).contains(QStringLiteral("Shift")));
        QCOMPARE(keys.value(QStringLiteral("Frame All")), QStringLiteral("F"));
        QVERIFY(keys.contains(QStringLiteral("Copy Subtree")));
        QVERIFY(keys.contains(QStringLiteral("Mirror Subtree")));
        QVERIFY(keys.contains(QStringLiteral("Delete Module")));
        QVERIFY(keys.contains(QStringLiteral("Keyboard Shortcuts")));
        QVERIFY(keys.contains(QStringLiteral("Orbit the 3D view")));
        QVERIFY(menuAction(w, QStringLiteral("About Roombots Studio")));
    }

    void exportMenuWritesEachFormat() {
        ScriptedWindow w;
        QVERIFY(w.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")));
        QTemporaryDir dir;
        // File > Export > each format, as a user picks it from the menu
        QMenu* exportMenu = nullptr;
        for (QAction* a : w.menuBar()->actions())
            if (a->menu())
                for (QAction* b : a->menu()->actions())
                    if (b->menu() && b->text().remove(QLatin1Char('&')) == QLatin1String("Export"))
                        exportMenu = b->menu();
        QVERIFY(exportMenu);
        QCOMPARE(exportMenu->actions().size(), 3);
        int i = 0;
        for (QAction* a : exportMenu->actions()) {
            w.exportFileName = dir.filePath(QStringLiteral("robot%1").arg(i++));
            a->trigger();
            QFile f(w.exportFileName);
            QVERIFY2(f.open(QIODevice::ReadOnly), qPrintable(w.exportFileName));
            QCOMPARE(f.readAll(), sim::exportRobot(w.document()->config(), w.exportFormats.last()));
        }
        QCOMPARE(w.exportFormats, (QStringList{QStringLiteral("wbt"), QStringLiteral("urdf"),
                                               QStringLiteral("mjcf")}));
        // the dialog never proposes the design's own file (MJCF is XML too)
        const QString design = w.document()->filePath();
        QCOMPARE(
            QFileInfo(MainWindow::suggestedExportPath(design, QStringLiteral("mjcf"))).fileName(),
            QStringLiteral("quadruped.mjcf.xml"));
        QCOMPARE(
            QFileInfo(MainWindow::suggestedExportPath(design, QStringLiteral("urdf"))).fileName(),
            QStringLiteral("quadruped.urdf"));
        QVERIFY(MainWindow::suggestedExportPath(QString(), QStringLiteral("wbt")).isEmpty());
        // a place that cannot be written: an error, nothing written
        QVERIFY(w.errors.isEmpty());
        QVERIFY(
            !w.exportFile(QStringLiteral("urdf"), QStringLiteral("/nonexistent-dir/robot.urdf")));
        QCOMPARE(w.errors.size(), 1);
        QVERIFY(!QFileInfo::exists(QStringLiteral("/nonexistent-dir/robot.urdf")));
        // the design's own file is refused, and stays the design
        const QString own = dir.filePath(QStringLiteral("own.xml"));
        QVERIFY(w.saveFile(own));
        QVERIFY(!w.exportFile(QStringLiteral("mjcf"), own));
        QCOMPARE(w.errors.size(), 2);
        QVERIFY(model::readConfigFile(own).config);
    }
};

QTEST_MAIN(TestMainWindow)
#include "test_main_window.moc"
