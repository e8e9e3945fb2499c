#include "widgets/simulation_panel.h"

#include "sim/convergence_job.h"
#include "widgets/chart_support.h"

#include <QCheckBox>
#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QThread>
#include <QTimer>
#include <QVBoxLayout>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>
#include <algorithm>
#include <cmath>

namespace roombots::widgets {

using namespace QtCharts;

namespace {
// the trace plot shows this many seconds of simulated time
constexpr double kTraceWindow = 20.0;
// the charts and the 3D view are refreshed at most this often [ms] (about 30 Hz)
constexpr int kRefreshMs = 33;
// points a trace keeps (older ones are thinned out)
constexpr int kMaxPoints = 800;

// radians to degrees
double degrees(double radians) {
    return radians * 180.0 / M_PI;
}
}  // namespace

SimulationPanel::SimulationPanel(QWidget* parent) : QWidget(parent) {
    // the controls
    play_ = new QPushButton(tr("Play"), this);
    step_ = new QPushButton(tr("Step"), this);
    reset_ = new QPushButton(tr("Reset"), this);
    check_ = new QPushButton(tr("Check convergence"), this);
    check_->setToolTip(
        tr("Simulate the gait from 4 turned starts at its time step, at half of it, and at a "
           "quarter with 4x the solver iterations, and compare the mean distances"));
    speed_ = new QComboBox(this);
    joint_ = new QComboBox(this);
    speed_->addItems({tr("\u00d71 (real time)"), tr("\u00d74"), tr("Fastest")});
    // (narrow docks: the boxes shrink, their choices stay readable in the drop-down)
    for (QComboBox* box : {speed_, joint_})
        box->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    speed_->setMinimumContentsLength(8);
    joint_->setMinimumContentsLength(8);
    engine_ = new QComboBox(this);
    engine_->setObjectName(QStringLiteral("simulationEngine"));
    // (narrow docks: the box shrinks, its choices stay readable in the drop-down)
    engine_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    engine_->setMinimumContentsLength(3);
    engine_->addItem(tr("ODE"), static_cast<int>(model::Engine::Ode));
    engine_->addItem(tr("MuJoCo"), static_cast<int>(model::Engine::Mujoco));
    engine_->setToolTip(
        tr("The physics engine of the design's simulations and optimizations "
           "(a setting of the design: Undo reverts it)"));
    loop_ = new QCheckBox(tr("Loop"), this);
    loop_->setToolTip(tr("Start again from the design when the run reaches its duration"));
    status_ = new QLabel(this);
    status_->setObjectName(QStringLiteral("simulationStatus"));
    // a convergence verdict is one long line: wrapped, it does not widen the dock
    status_->setWordWrap(true);
    auto* controls = new QHBoxLayout;
    controls->addWidget(play_);
    controls->addWidget(step_);
    controls->addWidget(reset_);
    controls->addWidget(new QLabel(tr("Speed:"), this));
    controls->addWidget(speed_);
    controls->addWidget(new QLabel(tr("Joint:"), this));
    controls->addWidget(joint_, 1);
    controls->addWidget(loop_);
    controls->addWidget(check_);

    // the plots
    output_ = new QLineSeries(this);
    output_->setName(tr("neuron output"));
    target_ = new QLineSeries(this);
    target_->setName(tr("servo target"));
    angle_ = new QLineSeries(this);
    angle_->setName(tr("servo angle"));
    distance_ = new QLineSeries(this);
    distance_->setName(tr("distance"));
    traceView_ =
        makeLineChart(tr("Neuron output and servo angle [\u00b0]"), {output_, target_, angle_},
                      tr("time [s]"), tr("angle [\u00b0]"), &traceX_, &traceY_, this);
    distanceView_ =
        makeLineChart(tr("Distance covered by the centre of mass [m]"), {distance_}, tr("time [s]"),
                      tr("distance [m]"), &distanceX_, &distanceY_, this);
    niceAxisRange(traceX_, 0, kTraceWindow);
    niceAxisRange(distanceX_, 0, kTraceWindow);
    outputPoints_ = std::make_unique<SeriesBuffer>(output_, kMaxPoints);
    targetPoints_ = std::make_unique<SeriesBuffer>(target_, kMaxPoints);
    anglePoints_ = std::make_unique<SeriesBuffer>(angle_, kMaxPoints);
    distancePoints_ = std::make_unique<SeriesBuffer>(distance_, kMaxPoints);
    refresh_ = new QTimer(this);
    refresh_->setSingleShot(true);
    refresh_->setInterval(kRefreshMs);
    connect(refresh_, &QTimer::timeout, this, &SimulationPanel::refresh);
    auto* charts = new QHBoxLayout;
    charts->addWidget(traceView_, 2);
    charts->addWidget(distanceView_, 1);

    auto* layout = new QVBoxLayout(this);
    layout->addLayout(controls);
    layout->addLayout(charts, 1);
    // the status line, and the engine beside it
    auto* statusRow = new QHBoxLayout;
    statusRow->addWidget(status_, 1);
    statusRow->addWidget(new QLabel(tr("Engine:"), this));
    statusRow->addWidget(engine_);
    layout->addLayout(statusRow);

    // the worker in its thread, deleted there when the thread ends
    thread_ = new QThread(this);
    thread_->setObjectName(QStringLiteral("simulation"));
    worker_ = new SimulationWorker;
    worker_->moveToThread(thread_);
    connect(thread_, &QThread::finished, worker_, &QObject::deleteLater);
    connect(worker_, &SimulationWorker::snapshotReady, this, &SimulationPanel::receive);
    connect(worker_, &SimulationWorker::playingChanged, this, [this](bool playing) {
        playing_ = playing;
        play_->setText(playing ? tr("Pause") : tr("Play"));
        updateStatus();
    });
    connect(worker_, &SimulationWorker::failed, this, [this](const QString& message) {
        lastError_ = message;
        updateStatus();
    });
    connect(worker_, &SimulationWorker::reachedEnd, this, [this](double time) {
        // (the end of a simulation since replaced does not count)
        if (awaitingLoad_)
            return;
        atEnd_ = true;
        refresh();
        Q_EMIT runEnded(time, last_ ? last_->distance : 0.0);
        if (loop_->isChecked()) {
            reset();
            play();
        }
    });
    thread_->start();

    // the buttons
    connect(play_, &QPushButton::clicked, this, [this] { playing_ ? pause() : play(); });
    connect(step_, &QPushButton::clicked, this, &SimulationPanel::step);
    connect(reset_, &QPushButton::clicked, this, &SimulationPanel::reset);
    connect(check_, &QPushButton::clicked, this,
            [this] { isCheckingConvergence() ? stopConvergenceCheck() : checkConvergence(); });
    connect(engine_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
        emit engineChosen(static_cast<model::Engine>(engine_->currentData().toInt()));
    });
    connect(speed_, qOverload<int>(&QComboBox::currentIndexChanged), this,
            [this](int index) { setSpeed(static_cast<Speed>(index)); });
    connect(joint_, qOverload<int>(&QComboBox::currentIndexChanged), this,
            [this](int index) { setTraceJoint(joint_->itemData(index).toInt()); });
    updateStatus();
}

SimulationPanel::~SimulationPanel() {
    shutDown();
}

void SimulationPanel::checkConvergence(int headings) {
    if (study_)
        return;
    dropStoppedStudies();
    convergenceReport_.clear();
    convergenceVerdict_.clear();
    checkProgress_ = tr("checking convergence\u2026");
    check_->setText(tr("Stop check"));
    study_ = std::make_unique<sim::ConvergenceJob>(
        config_, sim::defaultStudySettings(config_.simulation), headings,
        std::max(1, QThread::idealThreadCount()));
    connect(study_.get(), &sim::ConvergenceJob::progressed, this, [this](int done, int total) {
        checkProgress_ = tr("checking convergence: %1 of %2 runs").arg(done).arg(total);
        updateStatus();
    });
    connect(study_.get(), &sim::ConvergenceJob::finished, this,
            &SimulationPanel::convergenceFinished);
    study_->start();
    updateStatus();
}

void SimulationPanel::convergenceFinished(const std::vector<sim::SettingResult>& rows) {
    if (!study_)
        return;
    const int headings = study_->headings();
    study_.reset();
    checkProgress_.clear();
    convergenceReport_ = rows.empty() ? QString()
                                      : tr("mean distance over %1 turned starts:\n").arg(headings) +
                                            sim::convergenceReport(rows, 5).trimmed();
    convergenceVerdict_.clear();
    if (!rows.empty()) {
        // the verdict in words, with the two distances it compares
        const sim::ConvergenceVerdict v = sim::convergenceVerdict(rows, 5);
        const sim::SettingResult& file = rows.front();
        const sim::SettingResult& finest = rows.back();
        convergenceVerdict_ =
            v.failed
                ? tr("Convergence: some runs failed (hover for the table)")
                : tr("%1: %2 m at the file's setting (%3), %4 m at the finest (%5), %6% apart "
                     "(tolerance 5%)%7 \u2014 hover for the table")
                      .arg(v.converged ? tr("Converged") : tr("Not converged"))
                      .arg(file.mean, 0, 'f', 3)
                      .arg(file.setting.label())
                      .arg(finest.mean, 0, 'f', 3)
                      .arg(finest.setting.label())
                      .arg(100 * file.relativeError, 0, 'f', 1)
                      .arg((v.split ? tr("; of it the solver iterations %1%, the time step %2%")
                                          .arg(100 * v.iterationError, 0, 'f', 1)
                                          .arg(100 * v.stepError, 0, 'f', 1)
                                    : QString()) +
                           (v.significant ? QString()
                                          : tr("; the gap is within the spread over the %1 "
                                               "starts")
                                                .arg(headings)));
    }
    check_->setText(tr("Check convergence"));
    updateStatus();
    Q_EMIT convergenceChecked(convergenceReport_);
}

void SimulationPanel::stopConvergenceCheck() {
    if (!study_)
        return;
    // the runs under way finish in the background; the job goes once they have
    study_->disconnect(this);
    study_->stop();
    stoppedStudies_.push_back(std::move(study_));
    dropStoppedStudies();
    checkProgress_.clear();
    check_->setText(tr("Check convergence"));
    updateStatus();
    Q_EMIT convergenceChecked(QString());
}

void SimulationPanel::dropStoppedStudies() {
    stoppedStudies_.erase(std::remove_if(stoppedStudies_.begin(), stoppedStudies_.end(),
                                         [](const auto& job) { return !job->isRunning(); }),
                          stoppedStudies_.end());
}

void SimulationPanel::shutDown() {
    stopConvergenceCheck();
    // (each waits for its runs)
    stoppedStudies_.clear();
    if (!thread_->isRunning())
        return;
    // the timer stops with the event loop; the worker is deleted in its thread
    thread_->quit();
    thread_->wait();
    worker_ = nullptr;
    playing_ = false;
    refresh_->stop();
    play_->setEnabled(false);
    step_->setEnabled(false);
    reset_->setEnabled(false);
}

bool SimulationPanel::isWorkerRunning() const {
    return thread_->isRunning();
}

void SimulationPanel::setConfig(const model::RobotConfig& config) {
    // a study or report of the previous configuration would be taken for this one's
    stopConvergenceCheck();
    convergenceReport_.clear();
    convergenceVerdict_.clear();
    config_ = config;
    {
        const QSignalBlocker blocker(engine_);
        engine_->setCurrentIndex(
            std::max(0, engine_->findData(static_cast<int>(config.simulation.engine))));
    }
    fillJointBox();
    step_->setToolTip(tr("Advance one control step (%1 ms of simulated time)")
                          .arg(config.simulation.controlStep * 1000, 0, 'g', 4));
    reset();
}

void SimulationPanel::fillJointBox() {
    // every joint, named by module and joint, those no neuron drives marked (their traces are
    // flat); the joint shown stays when it is still there, else the first driven one
    const QString shown = joint_->currentText().section(QLatin1Char(' '), 0, 1);
    const QSignalBlocker blocker(joint_);
    joint_->clear();
    const model::RobotDesign& d = config_.design;
    int keep = -1, firstDriven = -1;
    for (int m = 0; m < d.moduleCount(); ++m)
        for (int j = 0; j < model::kJointCount; ++j) {
            const model::Module& module = d.modules()[static_cast<size_t>(m)];
            const bool driven = std::any_of(
                d.network().neurons.begin(), d.network().neurons.end(),
                [&](const cpg::NeuronSpec& n) { return n.module == module.id && n.joint == j; });
            const QString name = QStringLiteral("%1 J%2").arg(module.id).arg(j);
            joint_->addItem(driven ? name : tr("%1 (no neuron)").arg(name),
                            m * model::kJointCount + j);
            if (name == shown)
                keep = joint_->count() - 1;
            if (driven && firstDriven < 0)
                firstDriven = joint_->count() - 1;
        }
    const int index = keep >= 0 ? keep : std::max(firstDriven, joint_->count() > 0 ? 0 : -1);
    joint_->setCurrentIndex(index);
    traceJoint_ = index >= 0 ? joint_->itemData(index).toInt() : -1;
}

void SimulationPanel::setLoop(bool on) {
    loop_->setChecked(on);
}

void SimulationPanel::play() {
    if (!worker_)
        return;
    // at the end: from the start again
    if (atEnd_)
        reset();
    QMetaObject::invokeMethod(worker_, &SimulationWorker::play, Qt::QueuedConnection);
}

void SimulationPanel::pause() {
    if (worker_)
        QMetaObject::invokeMethod(worker_, &SimulationWorker::pause, Qt::QueuedConnection);
}

void SimulationPanel::step() {
    if (worker_)
        QMetaObject::invokeMethod(worker_, &SimulationWorker::stepOnce, Qt::QueuedConnection);
}

void SimulationPanel::reset() {
    if (!worker_)
        return;
    // snapshots of the old simulation still on their way are dropped
    awaitingLoad_ = true;
    atEnd_ = false;
    last_.reset();
    pendingPoses_.reset();
    lastError_.clear();
    clearTraces();
    const model::RobotConfig config = config_;
    QMetaObject::invokeMethod(
        worker_, [w = worker_, config] { w->load(config); }, Qt::QueuedConnection);
    if (showing_) {
        showing_ = false;
        Q_EMIT designShown();
    }
    updateStatus();
}

void SimulationPanel::setSpeed(Speed speed) {
    if (speed_->currentIndex() != static_cast<int>(speed))
        speed_->setCurrentIndex(static_cast<int>(speed));
    const double factor = speed == Speed::RealTime ? 1.0 : speed == Speed::Times4 ? 4.0 : 0.0;
    if (worker_)
        QMetaObject::invokeMethod(
            worker_, [w = worker_, factor] { w->setSpeed(factor); }, Qt::QueuedConnection);
}

void SimulationPanel::setTraceJoint(int joint) {
    traceJoint_ = joint;
    const int index = joint_->findData(joint);
    if (index >= 0 && joint_->currentIndex() != index)
        joint_->setCurrentIndex(index);
    for (SeriesBuffer* b : {outputPoints_.get(), targetPoints_.get(), anglePoints_.get()}) {
        b->clear();
        b->flush();
    }
}

void SimulationPanel::clearTraces() {
    for (SeriesBuffer* b :
         {outputPoints_.get(), targetPoints_.get(), anglePoints_.get(), distancePoints_.get()}) {
        b->clear();
        b->flush();
    }
    niceAxisRange(traceX_, 0, kTraceWindow);
    niceAxisRange(distanceX_, 0, kTraceWindow);
    niceAxisRange(traceY_, -1, 1, false, 3);
    niceAxisRange(distanceY_, 0, 0.1, false, 3);
}

void SimulationPanel::receive(const SimulationSnapshot& snapshot) {
    if (worker_)
        --worker_->inFlight();
    // a new simulation starts with step 0
    if (awaitingLoad_) {
        if (snapshot.steps != 0)
            return;
        awaitingLoad_ = false;
    }
    // the points go to the buffers; the charts take them at the next refresh
    const size_t j = static_cast<size_t>(traceJoint_);
    for (const TraceSample& s : snapshot.samples) {
        distancePoints_->append(QPointF(s.time, s.distance));
        if (traceJoint_ < 0 || j >= s.angles.size())
            continue;
        targetPoints_->append(QPointF(s.time, degrees(s.targets[j])));
        anglePoints_->append(QPointF(s.time, degrees(s.angles[j])));
        if (!std::isnan(s.outputs[j]))
            outputPoints_->append(QPointF(s.time, degrees(s.outputs[j])));
    }
    // the view draws the latest poses only, once the robot has moved
    if (snapshot.steps > 0)
        pendingPoses_ = snapshot.partPoses;
    if (!snapshot.instability.isEmpty())
        lastError_ = snapshot.instability;
    last_ = snapshot;
    last_->samples.clear();
    if (!refresh_->isActive())
        refresh_->start();
}

void SimulationPanel::refresh() {
    refresh_->stop();
    if (!last_)
        return;
    // only the last window of the traces is kept
    const double now = last_->time;
    const double from = now - kTraceWindow;
    for (SeriesBuffer* b : {outputPoints_.get(), targetPoints_.get(), anglePoints_.get()})
        b->trimBefore(from);
    for (SeriesBuffer* b :
         {outputPoints_.get(), targetPoints_.get(), anglePoints_.get(), distancePoints_.get()})
        b->flush();
    double lo = 0, hi = 0;
    bool any = false;
    for (const SeriesBuffer* b : {outputPoints_.get(), targetPoints_.get(), anglePoints_.get()}) {
        double a, c;
        if (b->yRange(&a, &c)) {
            lo = any ? std::min(lo, a) : a;
            hi = any ? std::max(hi, c) : c;
            any = true;
        }
    }
    niceAxisRange(traceX_, std::max(0.0, from), std::max(kTraceWindow, now));
    niceAxisRange(traceY_, any ? lo - 2 : -1, any ? hi + 2 : 1, false, 3);
    double dLo = 0, dHi = 0;
    distancePoints_->yRange(&dLo, &dHi);
    niceAxisRange(distanceX_, 0, std::max(kTraceWindow, now));
    niceAxisRange(distanceY_, 0, std::max(0.1, dHi * 1.1), false, 3);
    if (pendingPoses_) {
        showing_ = true;
        Q_EMIT posesChanged(*pendingPoses_);
        pendingPoses_.reset();
    }
    updateStatus();
}

void SimulationPanel::updateStatus() {
    // the gait's time: with a start from rest, counted from the moment the robot rested
    QString text;
    if (!last_)
        text = tr("t = 0 s");
    else if (last_->gaitStart < 0 && last_->time <= 0)
        text =
            tr("t = 0 s: on Play the robot first comes to rest, then the gait and its "
               "distance start");
    else if (last_->gaitStart < 0)
        text = tr("coming to rest: %1 s (the gait and its distance start once it rests)")
                   .arg(last_->time, 0, 'f', 2);
    else
        text = tr("t = %1 s of %2 s, distance %3 m")
                   .arg(last_->time - last_->gaitStart, 0, 'f', 2)
                   .arg(config_.simulation.duration, 0, 'g', 4)
                   .arg(last_->distance, 0, 'f', 3) +
               (last_->gaitStart > 0
                    ? tr(" (after %1 s coming to rest)").arg(last_->gaitStart, 0, 'f', 2)
                    : QString());
    if (atEnd_)
        text += tr(" \u2014 finished: the run reached its duration (Play starts again)");
    if (!lastError_.isEmpty())
        text += QStringLiteral(" \u2014 ") + lastError_;
    if (!checkProgress_.isEmpty())
        text += QStringLiteral(" \u2014 ") + checkProgress_;
    else if (!convergenceVerdict_.isEmpty())
        // the verdict keeps the dock short; the table is the tooltip
        text += QLatin1Char('\n') + convergenceVerdict_;
    status_->setText(text);
    status_->setToolTip(convergenceReport_);
}

}  // namespace roombots::widgets
