#include "widgets/optimization_panel.h"

#include "core/net/observer_client.h"
#include "core/optim/factory.h"
#include "core/util/error.h"
#include "sim/gait_evaluation.h"
#include "sim/optimization_session.h"
#include "sim/remote_run.h"
#include "widgets/chart_support.h"

#include <QCheckBox>
#include <QComboBox>
#include <QFileDialog>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QStackedWidget>
#include <QTabWidget>
#include <QTableWidget>
#include <QThread>
#include <QTimer>
#include <QVBoxLayout>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>
#include <algorithm>
#include <cmath>
#include <limits>

namespace roombots::widgets {

using namespace QtCharts;

namespace {
// settings the panel sets itself, not shown in the table
bool ownSetting(const QString& name) {
    return name == QLatin1String("max_iterations") || name == QLatin1String("max_evaluations");
}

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
    // a local run's settings
    algorithm_ = new QComboBox(this);
    algorithm_->addItems(optim::algorithmNames());
    iterations_ = new QSpinBox(this);
    iterations_->setRange(1, 1000000);
    iterations_->setValue(50);
    threads_ = new QSpinBox(this);
    threads_->setRange(1, 256);
    threads_->setValue(std::max(1, QThread::idealThreadCount()));
    seed_ = new QSpinBox(this);
    seed_->setRange(0, std::numeric_limits<int>::max());
    seed_->setValue(1);
    // (narrower than their largest values when the dock is narrow)
    for (QSpinBox* box : {iterations_, seed_}) {
        box->setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Fixed);
        box->setMinimumWidth(box->fontMetrics().horizontalAdvance(QStringLiteral("0000000")) + 30);
    }
    checkpoint_ = new QLineEdit(this);
    checkpoint_->setPlaceholderText(
        tr("checkpoint file (written every iteration; read by Resume)"));
    settings_ = new QTableWidget(0, 2, this);
    settings_->setHorizontalHeaderLabels({tr("Setting"), tr("Value")});
    // (both columns readable: names as wide as they are, the values in the rest)
    settings_->horizontalHeader()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
    settings_->horizontalHeader()->setSectionResizeMode(1, QHeaderView::Stretch);
    settings_->verticalHeader()->hide();
    auto* localPage = new QWidget(this);
    auto* form = new QGridLayout;
    form->addWidget(new QLabel(tr("Algorithm:"), localPage), 0, 0);
    form->addWidget(algorithm_, 0, 1);
    form->addWidget(new QLabel(tr("Iterations:"), localPage), 0, 2);
    form->addWidget(iterations_, 0, 3);
    form->addWidget(new QLabel(tr("Threads:"), localPage), 1, 0);
    form->addWidget(threads_, 1, 1);
    form->addWidget(new QLabel(tr("Seed:"), localPage), 1, 2);
    form->addWidget(seed_, 1, 3);
    form->addWidget(new QLabel(tr("Checkpoint:"), localPage), 2, 0);
    form->addWidget(checkpoint_, 2, 1, 1, 3);
    auto* localLayout = new QVBoxLayout(localPage);
    localLayout->setContentsMargins(2, 2, 2, 2);
    localLayout->addLayout(form);
    localLayout->addWidget(settings_, 1);

    // a server's run: where, the shared secret, and threads to contribute
    auto* serverPage = new QWidget(this);
    server_ = new QLineEdit(QStringLiteral("127.0.0.1:7447"), serverPage);
    server_->setPlaceholderText(tr("host:port of 'roombots serve'"));
    tokenKind_ = new QComboBox(serverPage);
    tokenKind_->addItems({tr("Token file:"), tr("Token:")});
    token_ = new QLineEdit(serverPage);
    browseToken_ = new QPushButton(tr("\u2026"), serverPage);
    browseToken_->setToolTip(tr("Choose the token file"));
    browseToken_->setMaximumWidth(32);
    contribute_ = new QCheckBox(tr("Contribute threads:"), serverPage);
    contribute_->setToolTip(
        tr("Also evaluate the server's jobs on this computer (the design's simulation)"));
    contributeThreads_ = new QSpinBox(serverPage);
    contributeThreads_->setRange(1, 256);
    contributeThreads_->setValue(1);
    contribution_ = new QLabel(serverPage);
    contribution_->setWordWrap(true);
    auto* serverForm = new QGridLayout(serverPage);
    serverForm->setContentsMargins(2, 2, 2, 2);
    serverForm->addWidget(new QLabel(tr("Server:"), serverPage), 0, 0);
    serverForm->addWidget(server_, 0, 1, 1, 2);
    serverForm->addWidget(tokenKind_, 1, 0);
    serverForm->addWidget(token_, 1, 1);
    serverForm->addWidget(browseToken_, 1, 2);
    serverForm->addWidget(contribute_, 2, 0);
    serverForm->addWidget(contributeThreads_, 2, 1, 1, 2, Qt::AlignLeft);
    serverForm->addWidget(contribution_, 3, 0, 1, 3);
    serverForm->setRowStretch(4, 1);
    serverForm->setColumnStretch(1, 1);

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

    // the chart and the best parameters
    best_ = new QLineSeries(this);
    best_->setName(tr("best"));
    mean_ = new QLineSeries(this);
    mean_->setName(tr("mean"));
    // compact: the title as tool tip, the legend on the right
    auto* chart = new QChart;
    chart->setToolTip(tr("Objective 1/(1+D) per iteration"));
    chart->setMargins(QMargins(2, 2, 2, 2));
    chart->legend()->setAlignment(Qt::AlignRight);
    x_ = new QValueAxis(chart);
    x_->setTitleText(tr("iteration"));
    niceAxisRange(x_, 0, 1, true);
    y_ = new QValueAxis(chart);
    y_->setTitleText(tr("objective"));
    y_->setRange(0, 1);
    chart->addAxis(x_, Qt::AlignBottom);
    chart->addAxis(y_, Qt::AlignLeft);
    for (QLineSeries* s : {best_, mean_}) {
        chart->addSeries(s);
        s->attachAxis(x_);
        s->attachAxis(y_);
    }
    chart_ = new QChartView(chart, this);
    chart_->setRenderHint(QPainter::Antialiasing);
    chart_->setMinimumSize(220, 150);
    bestTable_ = new QTableWidget(0, 2, this);
    bestTable_->setHorizontalHeaderLabels({tr("Parameter"), tr("Best value")});
    bestTable_->horizontalHeader()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
    bestTable_->horizontalHeader()->setSectionResizeMode(1, QHeaderView::Stretch);
    bestTable_->verticalHeader()->hide();
    bestTable_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    // one line that never widens the dock (the whole text as tool tip)
    progress_ = new QLabel(this);
    progress_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);

    auto* results = new QHBoxLayout;
    results->addWidget(chart_, 2);
    results->addWidget(bestTable_, 1);
    auto* right = new QVBoxLayout;
    right->addLayout(buttons);
    right->addLayout(results, 1);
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

    connect(algorithm_, &QComboBox::currentTextChanged, this, &OptimizationPanel::fillSettings);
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
    connect(connect_, &QPushButton::clicked, this, &OptimizationPanel::connectToServer);
    connect(disconnect_, &QPushButton::clicked, this, &OptimizationPanel::disconnectFromServer);
    connect(tokenKind_, QOverload<int>::of(&QComboBox::currentIndexChanged), this, [this](int i) {
        // a token typed in is not shown
        token_->setEchoMode(i == 1 ? QLineEdit::Password : QLineEdit::Normal);
        token_->setPlaceholderText(i == 1 ? tr("the shared secret (empty: none)")
                                          : tr("file holding the shared secret (empty: none)"));
        browseToken_->setVisible(i == 0);
    });
    tokenKind_->setCurrentIndex(1);
    tokenKind_->setCurrentIndex(0);
    connect(browseToken_, &QPushButton::clicked, this, [this] {
        const QString path = QFileDialog::getOpenFileName(this, tr("Token file"), token_->text());
        if (!path.isEmpty())
            token_->setText(path);
    });
    connect(contribute_, &QCheckBox::toggled, this, [this](bool on) {
        if (on)
            remote_->startContributing(contributeThreads_->value());
        else
            remote_->stopContributing();
        updateButtons();
    });
    connect(apply_, &QPushButton::clicked, this, [this] {
        if (bestX_.size() > 0 && bestFitsDesign())
            Q_EMIT applyBestRequested(bestX_);
    });
    connect(watch_, &QPushButton::clicked, this, [this] {
        if (bestX_.size() > 0 && bestFitsDesign())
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
        showProgress(tr("Watching the run of %1%2\u2026").arg(remote_->address(), parameters));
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
            &OptimizationPanel::showContribution);
    refresh_ = new QTimer(this);
    refresh_->setSingleShot(true);
    refresh_->setInterval(kRefreshMs);
    connect(refresh_, &QTimer::timeout, this, &OptimizationPanel::flushCurve);

    fillSettings();
    showContribution(remote_->contribution());
    updateButtons();
}

OptimizationPanel::~OptimizationPanel() {
    shutDown();
}

void OptimizationPanel::setConfig(const model::RobotConfig& config) {
    // the file's optimizer when it changes
    const bool newSpec = !(config.optimizer == config_.optimizer);
    config_ = config;
    if (!newSpec || isRunning())
        return;
    const QSignalBlocker blocker(algorithm_);
    const int index = algorithm_->findText(config.optimizer.algorithm);
    if (index >= 0)
        algorithm_->setCurrentIndex(index);
    iterations_->setValue(config.optimizer.iterations);
    seed_->setValue(static_cast<int>(config.optimizer.seed));
    fillSettings();
}

void OptimizationPanel::fillSettings() {
    // the algorithm's defaults, overridden by the file's settings for its own algorithm
    settings_->setRowCount(0);
    optim::SettingsMap values;
    try {
        values = optim::defaultSettings(algorithm_->currentText());
    } catch (const Error& e) {
        fail(e.message());
        return;
    }
    if (config_.optimizer.algorithm == algorithm_->currentText())
        for (const auto& [name, value] : config_.optimizer.settings)
            if (values.contains(name))
                values[name] = value;
    for (auto it = values.constBegin(); it != values.constEnd(); ++it) {
        if (ownSetting(it.key()))
            continue;
        const int row = settings_->rowCount();
        settings_->insertRow(row);
        auto* name = new QTableWidgetItem(it.key());
        name->setFlags(name->flags() & ~Qt::ItemIsEditable);
        settings_->setItem(row, 0, name);
        settings_->setItem(row, 1, new QTableWidgetItem(it.value()));
    }
}

bool OptimizationPanel::setSetting(const QString& name, const QString& value) {
    for (int row = 0; row < settings_->rowCount(); ++row)
        if (settings_->item(row, 0)->text() == name) {
            settings_->item(row, 1)->setText(value);
            return true;
        }
    return false;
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
    // the fields as the session's settings
    sim::SessionSettings s;
    s.algorithm = algorithm_->currentText();
    for (int row = 0; row < settings_->rowCount(); ++row)
        s.settings[settings_->item(row, 0)->text()] = settings_->item(row, 1)->text().trimmed();
    s.iterations = iterations_->value();
    s.seed = static_cast<quint64>(seed_->value());
    s.threads = threads_->value();
    s.checkpointPath = checkpoint_->text().trimmed();
    try {
        auto session = std::make_unique<sim::OptimizationSession>(sim::gaitProblem(config_), s);
        clearCurve();
        return launch(std::move(session));
    } catch (const Error& e) {
        fail(e.message());
        return false;
    }
}

bool OptimizationPanel::resume() {
    if (!canRunLocally())
        return false;
    sim::SessionSettings s;
    s.resumePath = checkpoint_->text().trimmed();
    s.checkpointPath = s.resumePath;
    s.threads = threads_->value();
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
    cancelled_ = false;
    stopReason_.clear();
    lastError_.clear();
    showProgress(tr("Running\u2026"));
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
    best_->clear();
    mean_->clear();
    bestTable_->setRowCount(0);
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
    QVector<QPointF> best, mean;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const optim::LogRow& r : rows_) {
        const double x = static_cast<double>(r.iteration);
        for (auto [v, points] : {std::pair{r.best, &best}, std::pair{r.mean, &mean}})
            if (std::isfinite(v)) {
                points->append(QPointF(x, v));
                lo = std::min(lo, v);
                hi = std::max(hi, v);
            }
    }
    best_->replace(best);
    mean_->replace(mean);
    if (lo <= hi)
        niceAxisRange(y_, lo, hi);
    niceAxisRange(x_, 0, rows_.empty() ? 1.0 : std::max<double>(1, rows_.back().iteration), true);

    // the best parameters
    const Eigen::VectorXd& x = bestX_;
    bestTable_->setRowCount(static_cast<int>(x.size()));
    for (int i = 0; i < x.size(); ++i) {
        const QString name = i < names_.size() ? names_[i] : QStringLiteral("x%1").arg(i + 1);
        bestTable_->setItem(i, 0, new QTableWidgetItem(name));
        bestTable_->setItem(i, 1, new QTableWidgetItem(QString::number(x[i], 'g', 6)));
    }
}

void OptimizationPanel::showLocalProgress(const sim::SessionProgress& p) {
    const QString eta = p.secondsLeft >= 0 ? formatDuration(p.secondsLeft) : tr("unknown");
    QString text = tr("Iteration %1: best %2, mean %3 \u2014 %4 evaluations/s, ETA %5")
                       .arg(p.row.iteration)
                       .arg(p.row.best, 0, 'g', 5)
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
    if (r.starts)
        check = tr("Best gait %1").arg(r.starts->summary()) +
                (r.starts->dependsOnStart ? tr(" \u2014 its distance depends on its start: the "
                                               "best may be a lucky run (Check convergence "
                                               "tells more)")
                                          : QString());
    showStartsCheck(check);
    if (!r.error.isEmpty())
        fail(r.error);
    else
        showProgress(progress_->text() + QStringLiteral(" \u2014 ") +
                     (cancelled_ ? tr("stopped") : tr("finished (%1)").arg(stopReason_)));
    updateButtons();
    Q_EMIT runFinished(cancelled_);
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
    const QString address = server_->text().trimmed();
    QString host;
    quint16 port = 0;
    if (!sim::parseServerAddress(address, &host, &port)) {
        fail(tr("Expected the server as HOST:PORT, e.g. 127.0.0.1:7447, got '%1'.").arg(address));
        return false;
    }
    QByteArray secret;
    const QString token = token_->text().trimmed();
    if (tokenKind_->currentIndex() == 0) {
        if (!token.isEmpty()) {
            try {
                secret = net::readTokenFile(token);
            } catch (const Error& e) {
                fail(e.message());
                return false;
            }
        }
    } else {
        secret = token.toUtf8();
    }

    // a new curve, filled by the observer
    mode_->setCurrentIndex(1);
    clearCurve();
    names_.clear();
    remoteRows_ = true;
    lastError_.clear();
    showProgress(tr("Connecting to %1\u2026").arg(address));
    remote_->connectToServer(host, port, secret,
                             contribute_->isChecked() ? contributeThreads_->value() : 0);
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
        text += tr(", ETA %1 if %2 iterations")
                    .arg(formatDuration(p.secondsLeft))
                    .arg(p.plannedIterations);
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

void OptimizationPanel::showContribution(const sim::Contribution& c) {
    const QString threads = c.threads == 1 ? tr("1 thread") : tr("%1 threads").arg(c.threads);
    QString state;
    switch (c.state) {
        case sim::ContributionState::Off:
            if (c.threads == 0) {
                contribution_->setText(
                    tr("Contribute: evaluate jobs of the server's run on this computer too."));
                return;
            }
            state = tr("Not contributing");
            break;
        case sim::ContributionState::Connecting:
            state = tr("Contributing %1: connecting\u2026").arg(threads);
            break;
        case sim::ContributionState::Contributing:
            state = tr("Contributing %1 to %2").arg(threads, c.address);
            break;
        case sim::ContributionState::Retrying:
            state = tr("Contributing %1: %2; retrying in %3 s")
                        .arg(threads, c.reason)
                        .arg(c.retryMs / 1000.0, 0, 'f', 1);
            break;
        case sim::ContributionState::Ended:
            state = tr("Contributed %1 until the end of the run").arg(threads);
            break;
        case sim::ContributionState::Refused:
            state = tr("Not contributing: %1").arg(c.reason);
            break;
    }
    const QString count = c.jobs == 1 ? tr("this studio evaluated 1 job")
                                      : tr("this studio evaluated %1 jobs").arg(c.jobs);
    contribution_->setText(QStringLiteral("%1 \u2014 %2.").arg(state, count));
    updateButtons();
}

// ------------------------------------------------------------------------------------------------
// the best parameters and the buttons

bool OptimizationPanel::bestFitsDesign() {
    // a server's run: only for a design with the same open parameters
    if (!remoteRows_)
        return true;
    if (!remote_->config()) {
        fail(
            tr("The server's config could not be read here: its best parameters cannot be "
               "used."));
        return false;
    }
    try {
        const optim::ParameterSpace remote = sim::parameterSpace(*remote_->config());
        const optim::ParameterSpace local = sim::parameterSpace(config_);
        if (remote != local) {
            const QString none = tr("none");
            fail(tr("The server's run optimizes other open parameters (%1) than the design "
                    "(%2); open the server's file to use its best parameters.")
                     .arg(remote.size() ? remote.names().join(QStringLiteral(", ")) : none,
                          local.size() ? local.names().join(QStringLiteral(", ")) : none));
            return false;
        }
    } catch (const Error& e) {
        fail(e.message());
        return false;
    }
    return true;
}

void OptimizationPanel::updateButtons() {
    const bool running = isRunning();
    const bool remote = isRemote();
    const bool pausing = isPauseRequested();
    start_->setEnabled(!running && !remote);
    resume_->setEnabled(!running && !remote);
    stop_->setEnabled(running);
    pause_->setEnabled(running && session_->state() != sim::SessionState::Checking);
    startPause_->setCurrentWidget(running ? pause_ : start_);
    pause_->setChecked(pausing);
    pause_->setText(pausing ? tr("Continue") : tr("Pause"));
    algorithm_->setEnabled(!running);
    settings_->setEnabled(!running);
    connect_->setEnabled(!running && !remote);
    disconnect_->setEnabled(remote);
    for (QWidget* w : std::initializer_list<QWidget*>{server_, tokenKind_, token_, browseToken_})
        w->setEnabled(!remote);
    contributeThreads_->setEnabled(!isContributing());
    // one source for the curve at a time
    mode_->setTabEnabled(0, !remote);
    mode_->setTabEnabled(1, !running);
    apply_->setEnabled(bestX_.size() > 0);
    watch_->setEnabled(bestX_.size() > 0);
}

}  // namespace roombots::widgets
