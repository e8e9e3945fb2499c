#include "widgets/simulation_settings_dialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGuiApplication>
#include <QLabel>
#include <QPushButton>
#include <QScreen>
#include <QScrollArea>
#include <QScrollBar>
#include <QSpinBox>
#include <QVBoxLayout>
#include <algorithm>

namespace roombots::widgets {

using model::SimulationSettings;

SimulationSettingsDialog::SimulationSettingsDialog(const SimulationSettings& settings,
                                                   QWidget* parent)
    : QDialog(parent), original_(settings) {
    setWindowTitle(tr("Simulation Settings"));
    auto* layout = new QVBoxLayout(this);
    // the fields scroll where the screen is shorter than they are (a 1024x700 screen); the hint
    // and the buttons stay in view
    auto* fields = new QWidget;
    form_ = new QFormLayout(fields);
    auto* scroll = new QScrollArea(this);
    scroll->setWidget(fields);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    layout->addWidget(scroll, 1);

    addNumber(tr("Duration [s]"), &SimulationSettings::duration, 1, 0.001, 1e5, 3,
              tr("Simulated time of one evaluation"));
    addNumber(tr("Settle time [s]"), &SimulationSettings::settleTime, 1, 0, 1e5, 3,
              tr("Time before the distance is measured"));
    fromRest_ = new QCheckBox(tr("Let the robot come to rest first"), this);
    fromRest_->setChecked(settings.settleAuto);
    fromRest_->setToolTip(
        tr("Hold the robot still until it rests on the ground (at most %1 s), then start the "
           "gait and measure the distance from there: falling is not walking")
            .arg(model::kMaxRestTime));
    form_->addRow(tr("Start from rest"), fromRest_);
    engine_ = new QComboBox(this);
    engine_->setObjectName(QStringLiteral("engine"));
    engine_->addItem(tr("ODE (the report's)"), static_cast<int>(model::Engine::Ode));
    engine_->addItem(tr("MuJoCo"), static_cast<int>(model::Engine::Mujoco));
    engine_->setCurrentIndex(std::max(0, engine_->findData(static_cast<int>(settings.engine))));
    engine_->setToolTip(
        tr("The physics engine of every simulation and optimization of this design. A gait "
           "that walks in both engines is a better candidate for a real robot."));
    form_->addRow(tr("Engine"), engine_);
    addNumber(tr("ODE time step [ms]"), &SimulationSettings::timeStep, 1e3, 0.01, 100, 3,
              tr("ODE's physics step; it must divide the control step"));
    addNumber(tr("MuJoCo time step [ms]"), &SimulationSettings::mujocoTimeStep, 1e3, 0.01, 100, 3,
              tr("MuJoCo's physics step; it must divide the control step"));
    addNumber(tr("Control step [ms]"), &SimulationSettings::controlStep, 1e3, 0.01, 1000, 3,
              tr("Period of the CPG and of the servo commands"));

    solver_ = new QComboBox(this);
    solver_->addItem(tr("QuickStep (iterative)"), static_cast<int>(model::Solver::QuickStep));
    solver_->addItem(tr("Exact (ODE's LCP, slow)"), static_cast<int>(model::Solver::Exact));
    solver_->setCurrentIndex(std::max(0, solver_->findData(static_cast<int>(settings.solver))));
    form_->addRow(tr("ODE solver"), solver_);
    iterations_ = new QSpinBox(this);
    iterations_->setRange(1, 10000);
    iterations_->setValue(settings.solverIterations);
    iterations_->setToolTip(tr("Iterations of QuickStep per step"));
    form_->addRow(tr("Solver iterations"), iterations_);

    idleJoints_ = new QComboBox(this);
    idleJoints_->addItem(tr("Held by their servos"), static_cast<int>(model::IdleJoints::Servo));
    idleJoints_->addItem(tr("Rigid (no hinge)"), static_cast<int>(model::IdleJoints::Rigid));
    idleJoints_->setCurrentIndex(
        std::max(0, idleJoints_->findData(static_cast<int>(settings.idleJoints))));
    idleJoints_->setToolTip(tr("Joints no neuron drives"));
    form_->addRow(tr("Idle joints"), idleJoints_);
    trials_ = new QSpinBox(this);
    trials_->setRange(1, 1000);
    trials_->setValue(settings.trials);
    trials_->setToolTip(
        tr("Runs per evaluation from starts turned 360/trials degrees apart; the distance is "
           "their mean"));
    form_->addRow(tr("Trials per evaluation"), trials_);
    robustness_ = new QSpinBox(this);
    robustness_->setRange(0, model::kMaxRobustness);
    robustness_->setValue(settings.robustness);
    robustness_->setSpecialValueText(tr("None"));
    robustness_->setToolTip(
        tr("The robust objective: every evaluation on this many models perturbed within the "
           "physical model's uncertainty (friction \u00b130%, contact stiffness \u00d7/\u00f73, "
           "servo gain \u00b120%, module mass \u00b110%, start heading); the distance is their "
           "mean"));
    form_->addRow(tr("Perturbed models per evaluation"), robustness_);

    addNumber(tr("Gravity [m/s\u00b2]"), &SimulationSettings::gravity, 1, 0, 100, 3, QString());
    addNumber(tr("Friction"), &SimulationSettings::friction, 1, 0, 100, 3,
              tr("Coulomb friction coefficient with the ground and between parts"));
    addNumber(tr("Contact stiffness [N/m]"), &SimulationSettings::contactStiffness, 1, 1, 1e9, 0,
              QString());
    addNumber(tr("Contact damping [N s/m]"), &SimulationSettings::contactDamping, 1, 0, 1e7, 1,
              QString());
    addNumber(tr("Friction creep [mm/s per N]"), &SimulationSettings::frictionCreep, 1e3, 0, 1e3, 3,
              tr("How fast a sticking contact creeps per newton of friction it holds"));

    cpg_ = new QComboBox(this);
    cpg_->addItem(tr("One network for the robot"), static_cast<int>(model::CpgMode::Central));
    cpg_->addItem(tr("Each module its own, over a bus"),
                  static_cast<int>(model::CpgMode::Distributed));
    cpg_->setCurrentIndex(std::max(0, cpg_->findData(static_cast<int>(settings.cpg))));
    cpg_->setToolTip(
        tr("Distributed: every module integrates its own neurons and hears of the others' "
           "states only through messages passed between neighbouring modules, as on the real "
           "robot"));
    form_->addRow(tr("CPG"), cpg_);
    addNumber(tr("Bus delay per hop [ms]"), &SimulationSettings::busDelay, 1e3, 0, 10000, 1,
              tr("Latency of a message between neighbouring modules, rounded up to control "
                 "steps"));
    addNumber(tr("Bus loss per hop [%]"), &SimulationSettings::busLoss, 100, 0, 100, 1,
              tr("Share of the messages a hop loses"));
    busSeed_ = new QSpinBox(this);
    busSeed_->setRange(0, 2147483647);
    busSeed_->setValue(settings.busSeed);
    busSeed_->setToolTip(tr("Seed of the losses: the same seed, the same run"));
    form_->addRow(tr("Bus seed"), busSeed_);
    const QScreen* screen = parent ? parent->screen() : QGuiApplication::primaryScreen();
    const int room = screen ? screen->availableGeometry().height() - 240 : 480;
    scroll->setMinimumWidth(fields->sizeHint().width() +
                            scroll->verticalScrollBar()->sizeHint().width());
    scroll->setMinimumHeight(std::max(200, std::min(fields->sizeHint().height(), room)));

    auto* hint = new QLabel(tr("A gait's distance depends on the time step and the solver: "
                               "after changing them, use Check convergence in the Simulation "
                               "panel."),
                            this);
    hint->setWordWrap(true);
    layout->addWidget(hint);
    problem_ = new QLabel(this);
    problem_->setObjectName(QStringLiteral("problem"));
    problem_->setStyleSheet(QStringLiteral("color: #b00020"));
    problem_->setWordWrap(true);
    layout->addWidget(problem_);
    buttons_ = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
    layout->addWidget(buttons_);
    connect(buttons_, &QDialogButtonBox::accepted, this, &QDialog::accept);
    connect(buttons_, &QDialogButtonBox::rejected, this, &QDialog::reject);
    connect(solver_, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
            &SimulationSettingsDialog::check);
    connect(cpg_, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
            &SimulationSettingsDialog::check);
    connect(engine_, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
            &SimulationSettingsDialog::check);
    connect(fromRest_, &QCheckBox::toggled, this, &SimulationSettingsDialog::check);
    check();
}

void SimulationSettingsDialog::addNumber(const QString& label, double SimulationSettings::*member,
                                         double scale, double min, double max, int decimals,
                                         const QString& tip) {
    auto* box = new QDoubleSpinBox(this);
    box->setDecimals(decimals);
    box->setRange(min, max);
    box->setValue(original_.*member * scale);
    box->setToolTip(tip);
    form_->addRow(label, box);
    numbers_.push_back({box, scale, member, box->value()});
    connect(box, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
            &SimulationSettingsDialog::check);
}

SimulationSettings SimulationSettingsDialog::settings() const {
    SimulationSettings s = original_;
    for (const NumberField& f : numbers_) {
        // what the box showed at first stands for the original value
        if (f.box->value() != f.shown)
            s.*f.member = f.box->value() / f.scale;
    }
    s.engine = static_cast<model::Engine>(engine_->currentData().toInt());
    s.solver = static_cast<model::Solver>(solver_->currentData().toInt());
    s.solverIterations = iterations_->value();
    s.idleJoints = static_cast<model::IdleJoints>(idleJoints_->currentData().toInt());
    s.trials = trials_->value();
    s.robustness = robustness_->value();
    s.settleAuto = fromRest_->isChecked();
    if (s.settleAuto)
        s.settleTime = 0;
    s.cpg = static_cast<model::CpgMode>(cpg_->currentData().toInt());
    s.busSeed = busSeed_->value();
    if (s.cpg == model::CpgMode::Central) {
        // (a central CPG has no bus)
        s.busDelay = s.busLoss = 0;
        s.busSeed = 1;
    }
    return s;
}

QStringList SimulationSettingsDialog::problems() const {
    return model::simulationSettingsProblems(settings());
}

void SimulationSettingsDialog::check() {
    const bool ode = engine_->currentData().toInt() == static_cast<int>(model::Engine::Ode);
    solver_->setEnabled(ode);
    iterations_->setEnabled(ode && solver_->currentData().toInt() ==
                                       static_cast<int>(model::Solver::QuickStep));
    numberBox(&SimulationSettings::timeStep)->setEnabled(ode);
    numberBox(&SimulationSettings::mujocoTimeStep)->setEnabled(!ode);
    const bool bus = cpg_->currentData().toInt() == static_cast<int>(model::CpgMode::Distributed);
    numberBox(&SimulationSettings::busDelay)->setEnabled(bus);
    numberBox(&SimulationSettings::busLoss)->setEnabled(bus);
    busSeed_->setEnabled(bus);
    numberBox(&SimulationSettings::settleTime)->setEnabled(!fromRest_->isChecked());
    const QStringList p = problems();
    problem_->setText(p.join(QLatin1Char('\n')));
    problem_->setVisible(!p.isEmpty());
    buttons_->button(QDialogButtonBox::Ok)->setEnabled(p.isEmpty());
}

QDoubleSpinBox* SimulationSettingsDialog::numberBox(double SimulationSettings::*member) const {
    for (const NumberField& f : numbers_)
        if (f.member == member)
            return f.box;
    return nullptr;
}

}  // namespace roombots::widgets
