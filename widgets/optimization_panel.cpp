#include "widgets/optimization_panel.h"

#include "core/model/parameters.h"
#include "core/util/error.h"
#include "sim/convergence.h"
#include "sim/gait_evaluation.h"
#include "sim/optimization_session.h"
#include "sim/remote_run.h"
#include "widgets/objective_view.h"
#include "widgets/optimization_forms.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QStackedWidget>
#include <QTabWidget>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

namespace roombots::widgets {

namespace {
// a duration as "1 h 02 min", "3 min 05 s" or "12 s"
QString formatDuration(double seconds) {
    const qint64 s = static_cast<qint64>(std::llround(seconds));
    if (s >= 3600)
        return QStringLiteral("%1 h %2 min")
            .arg(s / 3600)
            .arg((s / 60) % 60, 2, 10, QLatin1Char('0'));
    if (s >= 60)
        return QStringLiteral("%1 min %2 s").arg(s / 60).arg(s % 60, 2, 10, QLatin1Char('0'));
    return QStringLiteral("%1 s").arg(s);
}

// the curve goes to the chart at most this often [ms]
constexpr int kRefreshMs = 40;
}  // namespace

OptimizationPanel::OptimizationPanel(QWidget* parent) : QWidget(parent) {
    // the two forms: a local run's settings, and a server's run
    local_ = new LocalRunForm(this);
    server_ = new ServerForm(this);
    auto* localPage = local_;
    auto* serverPage = server_;
    mode_ = new QTabWidget(this);
    mode_->setDocumentMode(true);
    mode_->setTabPosition(QTabWidget::West);  // (no height taken from the 3D view)
    mode_->addTab(localPage, tr("Local"));
    mode_->addTab(serverPage, tr("Server"));
    mode_->setTabToolTip(0, tr("Optimize on the threads of this computer"));
    mode_->setTabToolTip(1, tr("Watch a 'roombots serve' run, and contribute threads to it"));

    // the buttons: the mode's, then the best parameters'
    start_ = new QPushButton(tr("Start"), this);
    pause_ = new QPushButton(tr("Pause"), this);
    pause_->setCheckable(true);
    pause_->setToolTip(tr("Hand out no new evaluations until continued (the run stays the same)"));
    stop_ = new QPushButton(tr("Stop"), this);
    resume_ = new QPushButton(tr("Resume"), this);
    resume_->setToolTip(tr("Go on with the run saved in the checkpoint file"));
    learn_ = new QPushButton(tr("Learn to walk"), this);
    learn_->setToolTip(
        tr("Design a CPG from the structure (at most 10 open parameters), put the robot on "
           "the ground, optimize its gait from rest (%1 evaluations), check it from 8 starts, "
           "then apply it to the design as one undo step and play it")
            .arg(kLearnBudget));
    connect_ = new QPushButton(tr("Connect"), this);
    connect_->setToolTip(tr("Watch the server's run (and contribute threads when checked)"));
    disconnect_ = new QPushButton(tr("Disconnect"), this);
    apply_ = new QPushButton(tr("Apply best"), this);
    watch_ = new QPushButton(tr("Watch best gait"), this);
    // (Pause takes Start's place while a run goes on)
    startPause_ = new QStackedWidget(this);
    startPause_->addWidget(start_);
    startPause_->addWidget(pause_);
    auto* localButtons = new QWidget(this);
    auto* localRow = new QHBoxLayout(localButtons);
    localRow->setContentsMargins(0, 0, 0, 0);
    localRow->addWidget(startPause_);
    localRow->addWidget(stop_);
    localRow->addWidget(resume_);
    localRow->addWidget(learn_);
    engine_ = new QComboBox(this);
    engine_->setObjectName(QStringLiteral("optimizationEngine"));
    // (narrow docks: the box shrinks, its choices stay readable in the drop-down)
    engine_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    engine_->setMinimumContentsLength(3);
    engine_->addItem(tr("ODE"), static_cast<int>(model::Engine::Ode));
    engine_->addItem(tr("MuJoCo"), static_cast<int>(model::Engine::Mujoco));
    engine_->setToolTip(
        tr("The physics engine the runs simulate in (a setting of the design: "
           "Undo reverts it)"));
    auto* serverButtons = new QWidget(this);
    auto* serverRow = new QHBoxLayout(serverButtons);
    serverRow->setContentsMargins(0, 0, 0, 0);
    serverRow->addWidget(connect_);
    serverRow->addWidget(disconnect_);
    runButtons_ = new QStackedWidget(this);
    runButtons_->addWidget(localButtons);
    runButtons_->addWidget(serverButtons);
    auto* buttons = new QGridLayout;
    buttons->addWidget(runButtons_, 0, 0, 1, 2);
    buttons->addWidget(apply_, 1, 0);
    buttons->addWidget(watch_, 1, 1);
    auto* engineRow = new QHBoxLayout;
    engineRow->addWidget(new QLabel(tr("Engine:"), this));
    engineRow->addWidget(engine_, 1);
    buttons->addLayout(engineRow, 2, 0, 1, 2);

    // the chart and the best parameters
    results_ = new ObjectiveView(this);
    // one line that never widens the dock (the whole text as tool tip)
    progress_ = new QLabel(this);
    progress_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);

    auto* right = new QVBoxLayout;
    right->addLayout(buttons);
    right->addWidget(results_, 1);
    // the settings and the results side by side, the progress line below both
    auto* columns = new QHBoxLayout;
    columns->addWidget(mode_, 1);
    columns->addLayout(right, 2);
    auto* layout = new QVBoxLayout(this);
    layout->addLayout(columns, 1);
    layout->addWidget(progress_);
    starts_ = new QLabel(this);
    starts_->setObjectName(QStringLiteral("startsCheck"));
    starts_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    starts_->hide();
    layout->addWidget(starts_);

    connect(local_, &LocalRunForm::problem, this, &OptimizationPanel::fail);
    connect(checkpointEdit(), &QLineEdit::textChanged, this, &OptimizationPanel::updateButtons);
    connect(mode_, &QTabWidget::currentChanged, runButtons_, &QStackedWidget::setCurrentIndex);
    connect(start_, &QPushButton::clicked, this, &OptimizationPanel::start);
    connect(pause_, &QPushButton::clicked, this, [this](bool checked) {
        if (checked)
            pause();
        else
            continueRun();
    });
    connect(stop_, &QPushButton::clicked, this, &OptimizationPanel::stop);
    connect(resume_, &QPushButton::clicked, this, &OptimizationPanel::resume);
    connect(learn_, &QPushButton::clicked, this, &OptimizationPanel::learnRequested);
    connect(engine_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
        emit engineChosen(static_cast<model::Engine>(engine_->currentData().toInt()));
    });
    connect(connect_, &QPushButton::clicked, this, &OptimizationPanel::connectToServer);
    connect(disconnect_, &QPushButton::clicked, this, &OptimizationPanel::disconnectFromServer);
    connect(server_, &ServerForm::contributeToggled, this, [this](bool on, int threads) {
        if (on)
            remote_->startContributing(threads);
        else
            remote_->stopContributing();
        updateButtons();
    });
    connect(apply_, &QPushButton::clicked, this, [this] {
        if (bestX_.size() == 0)
            return;
        if (const std::optional<model::RobotConfig> robot = serversLearnedRobot())
            Q_EMIT learned(*robot);
        else if (bestFitsDesign())
            Q_EMIT applyBestRequested(bestX_);
    });
    connect(watch_, &QPushButton::clicked, this, [this] {
        if (bestX_.size() == 0)
            return;
        if (const std::optional<model::RobotConfig> robot = serversLearnedRobot())
            Q_EMIT watchRobotRequested(*robot);
        else if (bestFitsDesign())
            Q_EMIT watchBestRequested(bestX_);
    });

    // the server's run, shown as it comes
    remote_ = new sim::RemoteRun(this);
    connect(remote_, &sim::RemoteRun::connected, this, [this] {
        names_ = remote_->parameterNames();
        const QString parameters =
            remote_->config()
                ? (names_.size() == 1 ? tr(" (1 open parameter)")
                                      : tr(" (%1 open parameters)").arg(names_.size()))
                : QString();
        showProgress(tr("Watching the run of %1%2\u2026").arg(remote_->address(), parameters) +
                     (remote_->learnsGaitOf(config_)
                          ? tr(" It learns a gait for this robot with a CPG of its own: Apply "
                               "best takes that CPG and gait into the design.")
                          : QString()));
        updateButtons();
        Q_EMIT remoteConnected();
    });
    connect(remote_, &sim::RemoteRun::progressed, this, [this](const sim::RemoteProgress& p) {
        showRow(p.row);
        showRemoteProgress(p);
    });
    connect(remote_, &sim::RemoteRun::finished, this, [this](const net::RunSummary& summary) {
        flushCurve();
        showProgress(tr("The run of %1 finished (%2): best %3 after %4 evaluations.")
                         .arg(remote_->address(), summary.stopReason)
                         .arg(summary.bestValue, 0, 'g', 8)
                         .arg(summary.evaluations));
        updateButtons();
        Q_EMIT remoteFinished(summary);
    });
    connect(remote_, &sim::RemoteRun::failed, this, [this](const QString& message) {
        flushCurve();
        fail(message);
        updateButtons();
        Q_EMIT remoteFailed(message);
    });
    connect(remote_, &sim::RemoteRun::contributionChanged, this,
            [this](const sim::Contribution& c) {
                server_->showContribution(c);
                updateButtons();
            });
    refresh_ = new QTimer(this);
    refresh_->setSingleShot(true);
    refresh_->setInterval(kRefreshMs);
    connect(refresh_, &QTimer::timeout, this, &OptimizationPanel::flushCurve);

    updateButtons();
}

OptimizationPanel::~OptimizationPanel() {
    shutDown();
}

void OptimizationPanel::setConfig(const model::RobotConfig& config) {
    // the file's optimizer when it changes
    const bool newSpec = !(config.optimizer == config_.optimizer);
    config_ = config;
    {
        const QSignalBlocker blocker(engine_);
        engine_->setCurrentIndex(
            std::max(0, engine_->findData(static_cast<int>(config.simulation.engine))));
    }
    if (newSpec && !isRunning())
        local_->setSpec(config.optimizer);
    // the last local run's results stay (an undo may bring their parameters back), its best
    // applies only to a design with its open parameters
    if (isRunning() || isRemote() || remoteRows_ || rows_.empty())
        return;
    const bool fitted = resultsFit_;
    resultsFit_ = designHasRunsParameters();
    if (resultsFit_ != fitted)
        showProgress(resultsFit_
                         ? tr("The last run's best applies to the design again.")
                         : tr("The design's open parameters changed: the last run's best does "
                              "not apply to it (Undo brings them back)."));
    updateButtons();
}

bool OptimizationPanel::designHasRunsParameters() const {
    try {
        return model::parameterSpace(config_).names() == names_;
    } catch (const Error&) {
        return false;
    }
}

void OptimizationPanel::forgetResults() {
    // (a server's run stays: its best applies to the server's file, once opened)
    if (isRunning() || isRemote() || remoteRows_)
        return;
    clearCurve();
    names_.clear();
    showProgress(QString());
    updateButtons();
}

bool OptimizationPanel::setSetting(const QString& name, const QString& value) {
    return local_->setSetting(name, value);
}

void OptimizationPanel::fail(const QString& message) {
    lastError_ = message;
    showProgress(message);
}

void OptimizationPanel::showProgress(const QString& text) {
    // (the line may be cut at the dock's edge: the whole of it as tool tip)
    progress_->setText(text);
    progress_->setToolTip(text);
}

// ------------------------------------------------------------------------------------------------
// a local run

bool OptimizationPanel::isRunning() const {
    return session_ && session_->isActive();
}

bool OptimizationPanel::isPauseRequested() const {
    return isRunning() && (session_->state() == sim::SessionState::Pausing ||
                           session_->state() == sim::SessionState::Paused);
}

bool OptimizationPanel::isPaused() const {
    return isRunning() && session_->state() == sim::SessionState::Paused;
}

bool OptimizationPanel::canRunLocally() {
    if (isRunning()) {
        fail(tr("An optimization is running."));
        return false;
    }
    if (isRemote()) {
        fail(tr("Disconnect from the server first."));
        return false;
    }
    return true;
}

bool OptimizationPanel::start() {
    if (!canRunLocally())
        return false;
    try {
        if (model::parameterSpace(config_).size() == 0) {
            fail(
                tr("The design has no open parameters to optimize: open some in the CPG dock "
                   "(Generate makes a CPG from the structure), or press Learn to walk."));
            return false;
        }
        auto session =
            std::make_unique<sim::OptimizationSession>(sim::gaitProblem(config_), local_->newRun());
        clearCurve();
        return launch(std::move(session));
    } catch (const Error& e) {
        fail(e.message());
        return false;
    }
}

bool OptimizationPanel::startLearning(const model::RobotConfig& prepared, qint64 budget) {
    if (!canRunLocally())
        return false;
    try {
        sim::SessionSettings s = local_->newRun();
        s.iterations = 0;
        s.budget = budget;
        s.checkpointPath.clear();  // (a learning run is not one to resume)
        auto session = std::make_unique<sim::OptimizationSession>(sim::gaitProblem(prepared), s);
        clearCurve();
        learning_ = prepared;
        if (launch(std::move(session)))
            return true;
        learning_.reset();
        return false;
    } catch (const Error& e) {
        learning_.reset();
        fail(e.message());
        return false;
    }
}

bool OptimizationPanel::resume() {
    if (!canRunLocally())
        return false;
    const sim::SessionSettings s = local_->resumedRun();
    if (s.resumePath.isEmpty()) {
        fail(tr("Name the checkpoint file to resume from."));
        return false;
    }
    try {
        auto session = std::make_unique<sim::OptimizationSession>(sim::gaitProblem(config_), s);
        // the curve so far comes from the checkpoint's log
        clearCurve();
        names_ = session->problem().space.names();
        for (const optim::LogRow& row : session->optimizer().log())
            showRow(row);
        flushCurve();
        return launch(std::move(session));
    } catch (const Error& e) {
        fail(e.message().contains(s.resumePath) ? e.message()
                                                : tr("%1: %2").arg(s.resumePath, e.message()));
        return false;
    }
}

bool OptimizationPanel::launch(std::unique_ptr<sim::OptimizationSession> session) {
    mode_->setCurrentIndex(0);
    remoteRows_ = false;
    session_ = std::move(session);
    names_ = session_->problem().space.names();
    bestX_ = rows_.empty() ? Eigen::VectorXd() : rows_.back().bestX;
    resultsFit_ = true;
    cancelled_ = false;
    stopReason_.clear();
    lastError_.clear();
    const std::optional<model::RobotConfig>& robot = session_->problem().config;
    showProgress(robot ? tr("%1 the first iteration (each evaluation simulates %2 s)\u2026")
                             .arg(learning_ ? tr("Learning to walk:") : tr("Running"))
                             .arg(robot->simulation.duration)
                       : tr("Running\u2026"));
    connect(session_.get(), &sim::OptimizationSession::iterationCompleted, this,
            [this](const sim::SessionProgress& p) {
                showRow(p.row);
                showLocalProgress(p);
            });
    connect(session_.get(), &sim::OptimizationSession::stateChanged, this,
            &OptimizationPanel::showSessionState);
    connect(session_.get(), &sim::OptimizationSession::finished, this,
            &OptimizationPanel::showResult);
    session_->start();
    updateButtons();
    return true;
}

void OptimizationPanel::clearCurve() {
    showStartsCheck(QString());
    rows_.clear();
    results_->clear();
    bestX_ = Eigen::VectorXd();
    curveDirty_ = false;
}

void OptimizationPanel::showRow(const optim::LogRow& row) {
    rows_.push_back(row);
    bestX_ = row.bestX;
    curveDirty_ = true;
    if (!refresh_->isActive())
        refresh_->start();
    updateButtons();
    Q_EMIT iterationShown(row);
}

void OptimizationPanel::flushCurve() {
    // the rows since the last refresh, in one replace() per series
    refresh_->stop();
    if (!curveDirty_)
        return;
    curveDirty_ = false;
    results_->showRows(rows_, names_);
}

void OptimizationPanel::showLocalProgress(const sim::SessionProgress& p) {
    const QString eta = p.secondsLeft >= 0 ? formatDuration(p.secondsLeft) : tr("unknown");
    // evaluations of the budget, and a gait's best as the distance it stands for
    const qint64 budget = session_ ? session_->optimizer().settings().maxEvaluations : 0;
    const QString evaluations = budget > 0 && budget < optim::kMaxEvaluationsLimit
                                    ? tr("%1 of %2 evaluations").arg(p.row.evaluations).arg(budget)
                                    : tr("%1 evaluations").arg(p.row.evaluations);
    const bool gait = session_ && session_->problem().config && p.row.best > 0;
    const QString best =
        gait ? tr("%1 (%2 m)").arg(p.row.best, 0, 'g', 5).arg(1.0 / p.row.best - 1.0, 0, 'f', 3)
             : QString::number(p.row.best, 'g', 5);
    QString text = tr("Iteration %1 (%2): best %3, mean %4 \u2014 %5 evaluations/s, ETA %6")
                       .arg(p.row.iteration)
                       .arg(evaluations, best)
                       .arg(p.row.mean, 0, 'g', 5)
                       .arg(p.evaluationsPerSecond, 0, 'f', 1)
                       .arg(eta);
    if (isPauseRequested() && !isPaused())
        text += tr(" \u2014 pausing\u2026");
    showProgress(text);
}

void OptimizationPanel::showSessionState(sim::SessionState state) {
    switch (state) {
        case sim::SessionState::Pausing:
            showProgress(tr("Pausing after the evaluations running now\u2026"));
            break;
        case sim::SessionState::Paused:
            if (rows_.empty())
                showProgress(
                    tr("Paused before the first iteration ended \u2014 Continue goes on "
                       "with the same run."));
            else
                showProgress(tr("Paused after iteration %1 (best %2) \u2014 Continue goes on "
                                "with the same run.")
                                 .arg(rows_.back().iteration)
                                 .arg(rows_.back().best, 0, 'g', 5));
            Q_EMIT runPaused();
            break;
        case sim::SessionState::Running:
            if (progress_->text().startsWith(tr("Paus")))
                showProgress(tr("Running\u2026"));
            break;
        case sim::SessionState::Checking:
            showStartsCheck(tr("Checking the best gait from %1 starts\u2026")
                                .arg(session_->settings().checkStarts));
            break;
        default:
            break;
    }
    updateButtons();
}

void OptimizationPanel::showResult(const sim::SessionResult& r) {
    flushCurve();
    cancelled_ = r.run.cancelled;
    stopReason_ = r.run.stopReason;
    QString check;
    const bool mujoco = config_.simulation.engine == model::Engine::Mujoco;
    const QString engine = mujoco ? tr("MuJoCo") : tr("ODE");
    if (r.starts)
        check = tr("Best gait in %1 %2").arg(engine, r.starts->summary()) +
                (r.starts->dependsOnStart ? tr(" \u2014 its distance depends on its start: the "
                                               "best may be a lucky run (Check convergence "
                                               "tells more)")
                                          : QString());
    if (r.starts && r.otherEngine) {
        check += tr("; in %1 %2")
                     .arg(mujoco ? tr("ODE") : tr("MuJoCo"),
                          r.otherEngine->runs.failures == 0
                              ? tr("%1 m").arg(r.otherEngine->runs.mean, 0, 'f', 3)
                              : r.otherEngine->summary());
        if (!sim::enginesAgree(*r.starts, *r.otherEngine))
            check += tr(" \u2014 warning: the engines disagree by more than %1%: the gait may "
                        "exploit one engine's model rather than walk")
                         .arg(std::lround(100 * sim::kEnginesAgree));
    }
    showStartsCheck(check);
    if (!r.error.isEmpty())
        fail(r.error);
    else if (rows_.empty())
        showProgress(cancelled_ ? tr("Stopped before the first iteration ended.")
                                : tr("Finished (%1) before the first iteration.").arg(stopReason_));
    else
        showProgress(progress_->text() + QStringLiteral(" \u2014 ") +
                     (cancelled_ ? tr("stopped") : tr("finished (%1)").arg(stopReason_)));
    std::optional<model::RobotConfig> prepared = std::move(learning_);
    learning_.reset();
    const bool applies = prepared && !cancelled_ && r.error.isEmpty() && r.hasBest();
    // (a learning run that does not reach the design leaves a best of other parameters)
    if (!applies)
        resultsFit_ = designHasRunsParameters();
    updateButtons();
    Q_EMIT runFinished(cancelled_);
    if (applies) {
        try {
            Q_EMIT learned(model::withParameters(*prepared, r.run.bestParameters));
        } catch (const Error& e) {
            fail(e.message());
        }
    }
}

void OptimizationPanel::showStartsCheck(const QString& text) {
    starts_->setText(text);
    starts_->setToolTip(text);
    starts_->setVisible(!text.isEmpty());
}

void OptimizationPanel::pause() {
    if (isRunning())
        session_->pause();
}

void OptimizationPanel::continueRun() {
    if (isRunning())
        session_->continueRun();
}

void OptimizationPanel::stop() {
    if (session_)
        session_->stop();
}

void OptimizationPanel::shutDown() {
    // the server connection and this studio's workers (waiting for their evaluations)
    remote_->shutDown();
    // the local run
    if (session_) {
        session_->disconnect(this);
        session_->stop();
        session_->wait();
    }
    updateButtons();
}

// ------------------------------------------------------------------------------------------------
// a server's run

bool OptimizationPanel::isRemote() const {
    return remote_->isOpen();
}

bool OptimizationPanel::isWatching() const {
    return remote_->isWatching();
}

bool OptimizationPanel::isContributing() const {
    return remote_->isContributing();
}

qint64 OptimizationPanel::jobsContributed() const {
    return remote_->contribution().jobs;
}

const std::optional<net::RunSummary>& OptimizationPanel::remoteSummary() const {
    return remote_->summary();
}

bool OptimizationPanel::connectToServer() {
    if (isRunning()) {
        fail(tr("Stop the local optimization first."));
        return false;
    }
    if (isRemote()) {
        fail(tr("Already connected to %1.").arg(remote_->address()));
        return false;
    }
    // where, and the shared secret
    QString host, error;
    quint16 port = 0;
    QByteArray secret;
    if (!server_->target(&host, &port, &secret, &error)) {
        fail(error);
        return false;
    }
    const QString address = QStringLiteral("%1:%2").arg(host).arg(port);

    // a new curve, filled by the observer
    mode_->setCurrentIndex(1);
    clearCurve();
    names_.clear();
    remoteRows_ = true;
    lastError_.clear();
    showProgress(tr("Connecting to %1\u2026").arg(address));
    remote_->connectToServer(host, port, secret, server_->contributedThreads());
    updateButtons();
    return true;
}

void OptimizationPanel::showRemoteProgress(const sim::RemoteProgress& p) {
    QString text = tr("Server iteration %1: best %2, mean %3")
                       .arg(p.row.iteration)
                       .arg(p.row.best, 0, 'g', 5)
                       .arg(p.row.mean, 0, 'g', 5);
    if (p.evaluationsPerSecond >= 0)
        text += tr(" \u2014 %1 evaluations/s").arg(p.evaluationsPerSecond, 0, 'f', 1);
    if (p.secondsLeft >= 0)
        text += p.plannedIterations > 0 ? tr(", ETA %1 (%2 iterations)")
                                              .arg(formatDuration(p.secondsLeft))
                                              .arg(p.plannedIterations)
                                        : tr(", ETA %1 (%2 evaluations)")
                                              .arg(formatDuration(p.secondsLeft))
                                              .arg(p.plannedEvaluations);
    showProgress(text);
}

void OptimizationPanel::disconnectFromServer() {
    if (!isRemote())
        return;
    remote_->disconnectFromServer();
    flushCurve();
    showProgress(tr("Disconnected from %1.").arg(remote_->address()));
    updateButtons();
}

// ------------------------------------------------------------------------------------------------
// the best parameters and the buttons

std::optional<model::RobotConfig> OptimizationPanel::serversLearnedRobot() {
    if (!remoteRows_ || !remote_->learnsGaitOf(config_))
        return std::nullopt;
    try {
        return model::withParameters(*remote_->config(), bestX_);
    } catch (const Error& e) {
        fail(e.message());
        return std::nullopt;
    }
}

bool OptimizationPanel::bestFitsDesign() {
    // a server's run: only for a design with the same open parameters
    const std::optional<QString> why = remoteRows_ ? remote_->unusableFor(config_) : std::nullopt;
    if (why)
        fail(*why);
    return !why;
}

void OptimizationPanel::updateButtons() {
    const bool running = isRunning();
    const bool remote = isRemote();
    const bool pausing = isPauseRequested();
    start_->setEnabled(!running && !remote);
    learn_->setEnabled(!running && !remote);
    engine_->setEnabled(!running);
    resume_->setEnabled(!running && !remote && !checkpointEdit()->text().trimmed().isEmpty());
    stop_->setEnabled(running);
    pause_->setEnabled(running && session_->state() != sim::SessionState::Checking);
    startPause_->setCurrentWidget(running ? pause_ : start_);
    pause_->setChecked(pausing);
    pause_->setText(pausing ? tr("Continue") : tr("Pause"));
    local_->setRunning(running);
    connect_->setEnabled(!running && !remote);
    disconnect_->setEnabled(remote);
    server_->setConnected(remote, isContributing());
    // one source for the curve at a time
    mode_->setTabEnabled(0, !remote);
    mode_->setTabEnabled(1, !running);
    // (a learning run's best belongs to the robot it prepared, not yet the design's; a local
    // run's to a design with its open parameters)
    const bool usable = bestX_.size() > 0 && !learning_ && (remoteRows_ || resultsFit_);
    apply_->setEnabled(usable);
    watch_->setEnabled(usable);
}

}  // namespace roombots::widgets
