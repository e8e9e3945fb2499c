// Edit > Simulation Settings as a user drives it: the dialog shows a file's <simulation>,
// refuses a time step that does not divide the control step, and OK changes the settings as
// one undo step that Save writes.
#include "core/model/config_xml.h"
#include "widgets/design_document.h"
#include "widgets/main_window.h"
#include "widgets/simulation_settings_dialog.h"

#include <QApplication>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QMenuBar>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTemporaryDir>
#include <QTimer>
#include <QtTest>

using namespace roombots;
using widgets::SimulationSettingsDialog;

namespace {

// the field of dialog labelled label
template <typename T>
T* field(QDialog* dialog, const QString& label) {
    auto* form = dialog->findChild<QFormLayout*>();
    for (int row = 0; form && row < form->rowCount(); ++row) {
        auto* l = qobject_cast<QLabel*>(form->itemAt(row, QFormLayout::LabelRole)->widget());
        if (l && l->text() == label)
            return qobject_cast<T*>(form->itemAt(row, QFormLayout::FieldRole)->widget());
    }
    return nullptr;
}

QPushButton* okButton(QDialog* dialog) {
    return dialog->findChild<QDialogButtonBox*>()->button(QDialogButtonBox::Ok);
}

model::RobotConfig quadruped() {
    const auto r = model::readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml"));
    return *r.config;
}

}  // namespace

class TestSimulationSettings : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void dialogShowsAndChecksTheSettings() {
        const model::SimulationSettings file = quadruped().simulation;
        SimulationSettingsDialog dialog(file);
        auto* step = field<QDoubleSpinBox>(&dialog, QStringLiteral("ODE time step [ms]"));
        auto* iterations = field<QSpinBox>(&dialog, QStringLiteral("Solver iterations"));
        auto* idle = field<QComboBox>(&dialog, QStringLiteral("Idle joints"));
        QVERIFY(step && iterations && idle);
        QCOMPARE(step->value(), 1.0);
        QCOMPARE(iterations->value(), 40);
        QCOMPARE(idle->currentData().toInt(), int(model::IdleJoints::Rigid));
        // untouched, the settings are the file's, exactly
        QVERIFY(dialog.settings() == file);
        QVERIFY(okButton(&dialog)->isEnabled());

        // 4 ms does not divide the 10-ms control step: said, and OK disabled
        step->setValue(4);
        QCOMPARE(dialog.problems(),
                 QStringList{QStringLiteral("control_step must be a whole multiple of time_step")});
        QVERIFY(!okButton(&dialog)->isEnabled());
        auto* problem = dialog.findChild<QLabel*>(QStringLiteral("problem"));
        QVERIFY(problem->text().contains(QStringLiteral("time_step")));
        step->setValue(2.5);
        QVERIFY(dialog.problems().isEmpty());
        QVERIFY(okButton(&dialog)->isEnabled());
        iterations->setValue(80);
        idle->setCurrentIndex(idle->findData(int(model::IdleJoints::Servo)));
        const model::SimulationSettings s = dialog.settings();
        QCOMPARE(s.timeStep, 0.0025);
        QCOMPARE(s.solverIterations, 80);
        QCOMPARE(s.idleJoints, model::IdleJoints::Servo);
        QCOMPARE(s.duration, file.duration);

        // a settle time as long as the run
        field<QDoubleSpinBox>(&dialog, QStringLiteral("Settle time [s]"))->setValue(30);
        QVERIFY(!okButton(&dialog)->isEnabled());
        // the exact solver has no iterations
        auto* solver = field<QComboBox>(&dialog, QStringLiteral("ODE solver"));
        solver->setCurrentIndex(solver->findData(int(model::Solver::Exact)));
        QVERIFY(!iterations->isEnabled());
    }

    void theEngineIsChosenWithItsStep() {
        const model::SimulationSettings file = quadruped().simulation;
        SimulationSettingsDialog dialog(file);
        auto* engine = field<QComboBox>(&dialog, QStringLiteral("Engine"));
        auto* odeStep = field<QDoubleSpinBox>(&dialog, QStringLiteral("ODE time step [ms]"));
        auto* mjStep = field<QDoubleSpinBox>(&dialog, QStringLiteral("MuJoCo time step [ms]"));
        auto* solver = field<QComboBox>(&dialog, QStringLiteral("ODE solver"));
        QVERIFY(engine && odeStep && mjStep && solver);
        QCOMPARE(engine->currentData().toInt(), int(model::Engine::Ode));
        QVERIFY(odeStep->isEnabled() && !mjStep->isEnabled() && solver->isEnabled());
        engine->setCurrentIndex(engine->findData(int(model::Engine::Mujoco)));
        QVERIFY(!odeStep->isEnabled() && mjStep->isEnabled() && !solver->isEnabled());
        QCOMPARE(mjStep->value(), model::kMujocoTimeStep * 1e3);
        mjStep->setValue(3);  // does not divide the 10-ms control step
        QVERIFY(!okButton(&dialog)->isEnabled());
        QVERIFY(dialog.problems().join(' ').contains(QStringLiteral("mujoco_time_step")));
        mjStep->setValue(1);
        QVERIFY(okButton(&dialog)->isEnabled());
        const model::SimulationSettings s = dialog.settings();
        QCOMPARE(s.engine, model::Engine::Mujoco);
        QCOMPARE(s.mujocoTimeStep, 0.001);
        QCOMPARE(s.timeStep, file.timeStep);
    }

    void theCpgCanRunOnEveryModule() {
        const model::SimulationSettings file = quadruped().simulation;
        SimulationSettingsDialog dialog(file);
        auto* cpg = field<QComboBox>(&dialog, QStringLiteral("CPG"));
        auto* delay = field<QDoubleSpinBox>(&dialog, QStringLiteral("Bus delay per hop [ms]"));
        auto* loss = field<QDoubleSpinBox>(&dialog, QStringLiteral("Bus loss per hop [%]"));
        auto* seed = field<QSpinBox>(&dialog, QStringLiteral("Bus seed"));
        QVERIFY(cpg && delay && loss && seed);
        // a central CPG has no bus to set
        QCOMPARE(cpg->currentData().toInt(), int(model::CpgMode::Central));
        QVERIFY(!delay->isEnabled() && !loss->isEnabled() && !seed->isEnabled());
        cpg->setCurrentIndex(cpg->findData(int(model::CpgMode::Distributed)));
        QVERIFY(delay->isEnabled() && loss->isEnabled() && seed->isEnabled());
        delay->setValue(20);
        loss->setValue(10);
        seed->setValue(5);
        model::SimulationSettings s = dialog.settings();
        QCOMPARE(s.cpg, model::CpgMode::Distributed);
        QCOMPARE(s.busDelay, 0.02);
        QCOMPARE(s.busLoss, 0.1);
        QCOMPARE(s.busSeed, 5);
        QVERIFY(dialog.problems().isEmpty());
        // back to central: the bus goes with it, and the file's rules hold
        cpg->setCurrentIndex(cpg->findData(int(model::CpgMode::Central)));
        s = dialog.settings();
        QCOMPARE(s.busDelay, 0.0);
        QCOMPARE(s.busLoss, 0.0);
        QVERIFY(s == file);
        QVERIFY(okButton(&dialog)->isEnabled());
    }

    void documentChangesThemAsOneUndoStep() {
        widgets::DesignDocument doc;
        doc.reset(quadruped(), QString());
        QSignalSpy changed(&doc, &widgets::DesignDocument::simulationChanged);
        model::SimulationSettings s = doc.config().simulation;
        // the same settings: nothing to undo
        QVERIFY(doc.editSimulation(s).isEmpty());
        QCOMPARE(doc.undoStack()->count(), 0);
        s.timeStep = 0.002;
        s.trials = 3;
        QVERIFY(doc.editSimulation(s).isEmpty());
        QCOMPARE(doc.config().simulation.timeStep, 0.002);
        QCOMPARE(doc.config().simulation.trials, 3);
        QVERIFY(doc.isModified());
        QCOMPARE(changed.count(), 1);
        doc.undoStack()->undo();
        QCOMPARE(doc.config().simulation, quadruped().simulation);
        QVERIFY(!doc.isModified());
        doc.undoStack()->redo();
        QCOMPARE(doc.config().simulation.trials, 3);
        // what breaks the file's rules is refused and changes nothing
        model::SimulationSettings bad = s;
        bad.timeStep = 0.004;
        QCOMPARE(doc.editSimulation(bad).size(), 1);
        QCOMPARE(doc.config().simulation.timeStep, 0.002);
        QCOMPARE(doc.undoStack()->count(), 1);
    }

    void theMenuEditsAndSaveWritesThem() {
        widgets::MainWindow w;
        w.document()->reset(quadruped(), QString());
        QAction* action = w.findChild<QAction*>(QStringLiteral("simulationSettingsAction"));
        QVERIFY(action);
        QVERIFY(w.menuBar()->actions().size() > 1);
        // the user sets 2 ms and 20 iterations, and presses OK
        bool answered = false;
        QTimer::singleShot(0, this, [&] {
            auto* dialog = qobject_cast<QDialog*>(QApplication::activeModalWidget());
            QVERIFY(dialog);
            field<QDoubleSpinBox>(dialog, QStringLiteral("ODE time step [ms]"))->setValue(2);
            field<QSpinBox>(dialog, QStringLiteral("Solver iterations"))->setValue(20);
            answered = true;
            okButton(dialog)->click();
        });
        action->trigger();
        QVERIFY(answered);
        QCOMPARE(w.document()->config().simulation.timeStep, 0.002);
        QCOMPARE(w.document()->config().simulation.solverIterations, 20);
        QVERIFY(w.document()->isModified());
        // saved, the file holds them
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("q.xml"));
        QVERIFY(w.saveFile(path));
        const auto r = model::readConfigFile(path);
        QVERIFY(r.config);
        QCOMPARE(r.config->simulation.timeStep, 0.002);
        QCOMPARE(r.config->simulation.solverIterations, 20);
        // Cancel changes nothing
        QTimer::singleShot(0, this, [&] {
            auto* dialog = qobject_cast<QDialog*>(QApplication::activeModalWidget());
            QVERIFY(dialog);
            field<QDoubleSpinBox>(dialog, QStringLiteral("ODE time step [ms]"))->setValue(5);
            dialog->reject();
        });
        action->trigger();
        QCOMPARE(w.document()->config().simulation.timeStep, 0.002);
    }
};

QTEST_MAIN(TestSimulationSettings)
#include "test_simulation_settings.moc"
