#include "widgets/simulation_panel.h"

#include "sim/convergence.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QThread>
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

// a chart with time on x, the given series, and its two axes
QChartView* makeChart(const QString& title, const std::vector<QLineSeries*>& series, QValueAxis** x,
                      QValueAxis** y, const QString& yTitle, QWidget* parent) {
    // compact: the title as tool tip, the legend on the right
    auto* chart = new QChart;
    chart->setToolTip(title);
    chart->setMargins(QMargins(2, 2, 2, 2));
    chart->legend()->setAlignment(Qt::AlignRight);
    chart->legend()->setVisible(series.size() > 1);
    *x = new QValueAxis(chart);
    (*x)->setTitleText(QObject::tr("time [s]"));
    (*x)->setRange(0, kTraceWindow);
    (*x)->setLabelFormat(QStringLiteral("%.0f"));
    (*x)->setTickCount(5);
    *y = new QValueAxis(chart);
    (*y)->setTitleText(yTitle);
    chart->addAxis(*x, Qt::AlignBottom);
    chart->addAxis(*y, Qt::AlignLeft);
    for (QLineSeries* s : series) {
        chart->addSeries(s);
        s->attachAxis(*x);
        s->attachAxis(*y);
    }
    auto* view = new QChartView(chart, parent);
    view->setRenderHint(QPainter::Antialiasing);
    view->setMinimumHeight(100);
    return view;
}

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
    speed_->addItems({tr("\u00d71 (real time)"), tr("\u00d74"), tr("As fast as possible")});
    joint_ = new QComboBox(this);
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
    traceView_ = makeChart(tr("Neuron output and servo angle"), {output_, target_, angle_},
                           &traceX_, &traceY_, tr("angle [\u00b0]"), this);
    distanceView_ = makeChart(tr("Distance covered by the centre of mass [m]"), {distance_},
                              &distanceX_, &distanceY_, tr("distance [m]"), this);
    auto* charts = new QHBoxLayout;
    charts->addWidget(traceView_, 2);
    charts->addWidget(distanceView_, 1);

    auto* layout = new QVBoxLayout(this);
    layout->addLayout(controls);
    layout->addLayout(charts, 1);
    layout->addWidget(status_);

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
    thread_->start();

    // the buttons
    connect(play_, &QPushButton::clicked, this, [this] { playing_ ? pause() : play(); });
    connect(step_, &QPushButton::clicked, this, &SimulationPanel::step);
    connect(reset_, &QPushButton::clicked, this, &SimulationPanel::reset);
    connect(check_, &QPushButton::clicked, this,
            [this] { isCheckingConvergence() ? stopConvergenceCheck() : checkConvergence(); });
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
    if (checkThread_)
        return;
    stopCheck_ = std::make_shared<std::atomic<bool>>(false);
    convergenceReport_.clear();
    checkProgress_ = tr("checking convergence\u2026");
    check_->setText(tr("Stop check"));
    const model::RobotConfig config = config_;
    const int threads = std::max(1, QThread::idealThreadCount());
    const int generation = ++checkGeneration_;
    checkThread_ = QThread::create([this, config, headings, threads, generation,
                                    stop = stopCheck_] {
        const std::vector<sim::SettingResult> rows = sim::runConvergenceStudy(
            config, sim::defaultStudySettings(config.simulation), headings, threads, 0,
            [this, generation](int done, int total) {
                const QString text = tr("checking convergence: %1 of %2 runs").arg(done).arg(total);
                QMetaObject::invokeMethod(
                    this,
                    [this, text, generation] {
                        if (generation == checkGeneration_ && checkThread_)
                            checkProgress_ = text;
                        updateStatus();
                    },
                    Qt::QueuedConnection);
            },
            stop.get());
        const QString report = rows.empty()
                                   ? QString()
                                   : tr("mean distance over %1 turned starts:\n").arg(headings) +
                                         sim::convergenceReport(rows, 5).trimmed();
        QMetaObject::invokeMethod(
            this,
            [this, report, generation] {
                // a study stopped before it finished has been reported already
                if (generation == checkGeneration_)
                    convergenceFinished(report);
            },
            Qt::QueuedConnection);
    });
    checkThread_->setObjectName(QStringLiteral("convergence"));
    checkThread_->start();
    updateStatus();
}

void SimulationPanel::convergenceFinished(const QString& report) {
    if (!checkThread_)
        return;
    checkThread_->wait();
    delete checkThread_;
    checkThread_ = nullptr;
    checkProgress_.clear();
    convergenceReport_ = report;
    check_->setText(tr("Check convergence"));
    updateStatus();
    Q_EMIT convergenceChecked(report);
}

void SimulationPanel::stopConvergenceCheck() {
    if (!checkThread_)
        return;
    *stopCheck_ = true;
    ++checkGeneration_;  // its queued result is dropped
    // the runs under way finish in the background; the thread goes when it ends
    connect(checkThread_, &QThread::finished, checkThread_, &QObject::deleteLater);
    stoppedChecks_.emplace_back(checkThread_);
    checkThread_ = nullptr;
    checkProgress_.clear();
    check_->setText(tr("Check convergence"));
    updateStatus();
    Q_EMIT convergenceChecked(QString());
}

void SimulationPanel::shutDown() {
    stopConvergenceCheck();
    // the threads post to this panel: they must end before it does
    for (const QPointer<QThread>& t : stoppedChecks_)
        if (t)
            t->wait();
    stoppedChecks_.clear();
    if (!thread_->isRunning())
        return;
    // the timer stops with the event loop; the worker is deleted in its thread
    thread_->quit();
    thread_->wait();
    worker_ = nullptr;
    playing_ = false;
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
    config_ = config;
    fillJointBox();
    reset();
}

void SimulationPanel::fillJointBox() {
    // the driven joints first, named by module and joint
    const QSignalBlocker blocker(joint_);
    joint_->clear();
    int first = -1;
    const model::RobotDesign& d = config_.design;
    for (int m = 0; m < d.moduleCount(); ++m)
        for (int j = 0; j < model::kJointCount; ++j) {
            const model::Module& module = d.modules()[static_cast<size_t>(m)];
            joint_->addItem(QStringLiteral("%1 J%2").arg(module.id).arg(j),
                            m * model::kJointCount + j);
        }
    if (joint_->count() > 0)
        first = 0;
    joint_->setCurrentIndex(first);
    traceJoint_ = joint_->count() > 0 ? joint_->itemData(0).toInt() : -1;
}

void SimulationPanel::play() {
    if (worker_)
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
    last_.reset();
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
    output_->clear();
    target_->clear();
    angle_->clear();
    yMin_ = yMax_ = 0;
}

void SimulationPanel::clearTraces() {
    output_->clear();
    target_->clear();
    angle_->clear();
    distance_->clear();
    yMin_ = yMax_ = dMax_ = 0;
    traceX_->setRange(0, kTraceWindow);
    distanceX_->setRange(0, kTraceWindow);
    traceY_->setRange(-1, 1);
    distanceY_->setRange(0, 0.1);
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
    last_ = snapshot;

    // the traces of the chosen joint, in degrees
    QList<QPointF> output, target, angle, distance;
    const size_t j = static_cast<size_t>(traceJoint_);
    for (const TraceSample& s : snapshot.samples) {
        distance.append(QPointF(s.time, s.distance));
        dMax_ = std::max(dMax_, s.distance);
        if (traceJoint_ < 0 || j >= s.angles.size())
            continue;
        const double t = degrees(s.targets[j]), a = degrees(s.angles[j]);
        target.append(QPointF(s.time, t));
        angle.append(QPointF(s.time, a));
        yMin_ = std::min({yMin_, t, a});
        yMax_ = std::max({yMax_, t, a});
        if (!std::isnan(s.outputs[j])) {
            const double o = degrees(s.outputs[j]);
            output.append(QPointF(s.time, o));
            yMin_ = std::min(yMin_, o);
            yMax_ = std::max(yMax_, o);
        }
    }
    output_->append(output);
    target_->append(target);
    angle_->append(angle);
    distance_->append(distance);

    // only the last window of the traces is kept
    const double from = snapshot.time - kTraceWindow;
    for (QLineSeries* s : {output_, target_, angle_}) {
        int old = 0;
        while (old < s->count() && s->at(old).x() < from)
            ++old;
        if (old > 0)
            s->removePoints(0, old);
    }
    traceX_->setRange(std::max(0.0, from), std::max(kTraceWindow, snapshot.time));
    traceY_->setRange(yMin_ - 5, yMax_ + 5);
    distanceX_->setRange(0, std::max(kTraceWindow, snapshot.time));
    distanceY_->setRange(0, std::max(0.1, dMax_ * 1.1));

    // the 3D view follows once the robot has moved
    if (snapshot.steps > 0) {
        showing_ = true;
        Q_EMIT posesChanged(snapshot.partPoses);
    }
    if (!snapshot.instability.isEmpty())
        lastError_ = snapshot.instability;
    updateStatus();
    Q_EMIT snapshotReceived(snapshot);
}

void SimulationPanel::updateStatus() {
    QString text = last_ ? tr("t = %1 s, distance %2 m")
                               .arg(last_->time, 0, 'f', 2)
                               .arg(last_->distance, 0, 'f', 3)
                         : tr("t = 0 s");
    if (!lastError_.isEmpty())
        text += QStringLiteral(" \u2014 ") + lastError_;
    if (!checkProgress_.isEmpty())
        text += QStringLiteral(" \u2014 ") + checkProgress_;
    else if (!convergenceReport_.isEmpty())
        // the verdict (the report's last line) keeps the dock short; the table is the tooltip
        text += QLatin1Char('\n') + convergenceReport_.section(QLatin1Char('\n'), -1).trimmed();
    status_->setText(text);
    status_->setToolTip(convergenceReport_);
}

}  // namespace roombots::widgets
