#include "widgets/optimization_panel.h"

#include "core/model/config_xml.h"
#include "core/net/observer_client.h"
#include "core/optim/checkpoint.h"
#include "core/optim/factory.h"
#include "core/optim/run.h"
#include "core/optim/thread_pool_evaluator.h"
#include "core/util/error.h"
#include "sim/convergence.h"
#include "sim/gait_evaluation.h"
#include "widgets/remote_worker.h"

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

// rows arriving this soon after the one before come in a burst (the server's history sent to
// an observer that joins), not as live progress [ms]
constexpr qint64 kBurstMs = 20;

// "host:port" (IPv6 in brackets) into its parts; false when it is not one
bool parseServerAddress(const QString& text, QString* host, quint16* port) {
    const int colon = text.lastIndexOf(QLatin1Char(':'));
    bool ok = false;
    const int p = colon > 0 ? text.mid(colon + 1).toInt(&ok) : 0;
    if (!ok || p < 1 || p > 65535)
        return false;
    QString h = text.left(colon).trimmed();
    if (h.startsWith(QLatin1Char('[')) && h.endsWith(QLatin1Char(']')))
        h = h.mid(1, h.size() - 2);
    if (h.isEmpty())
        return false;
    *host = h;
    *port = static_cast<quint16>(p);
    return true;
}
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
    settings_->horizontalHeader()->setStretchLastSection(true);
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
    x_->setLabelFormat(QStringLiteral("%d"));
    x_->setRange(0, 1);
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
    chart_->setMinimumHeight(100);
    bestTable_ = new QTableWidget(0, 2, this);
    bestTable_->setHorizontalHeaderLabels({tr("Parameter"), tr("Best value")});
    bestTable_->horizontalHeader()->setStretchLastSection(true);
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
        if (!isRemote())
            return;
        if (on)
            startContributing();
        else
            stopContributing();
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
    fillSettings();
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

bool OptimizationPanel::isRunning() const {
    return thread_ != nullptr;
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
    // the settings of the table, the iterations and an unlimited budget
    optim::SettingsMap settings;
    for (int row = 0; row < settings_->rowCount(); ++row)
        settings[settings_->item(row, 0)->text()] = settings_->item(row, 1)->text().trimmed();
    settings[QStringLiteral("max_iterations")] = QString::number(iterations_->value());
    settings[QStringLiteral("max_evaluations")] = QString::number(std::numeric_limits<int>::max());
    std::unique_ptr<optim::Optimizer> optimizer;
    try {
        const optim::ParameterSpace space = sim::parameterSpace(config_);
        if (space.size() == 0) {
            fail(tr("The design has no open parameters to optimize."));
            return false;
        }
        optimizer = optim::makeOptimizer(algorithm_->currentText(), space, settings,
                                         static_cast<quint64>(seed_->value()));
    } catch (const Error& e) {
        fail(e.message());
        return false;
    }
    clearCurve();
    return launch(std::move(optimizer));
}

bool OptimizationPanel::resume() {
    if (!canRunLocally())
        return false;
    const QString path = checkpoint_->text().trimmed();
    if (path.isEmpty()) {
        fail(tr("Name the checkpoint file to resume from."));
        return false;
    }
    std::unique_ptr<optim::Optimizer> optimizer;
    try {
        optimizer = optim::loadCheckpoint(path);
        if (optimizer->space() != sim::parameterSpace(config_)) {
            fail(tr("%1 was made for other open parameters (%2).")
                     .arg(path, optimizer->space().names().join(QStringLiteral(", "))));
            return false;
        }
    } catch (const Error& e) {
        fail(e.message());
        return false;
    }
    // the curve so far comes from the checkpoint's log
    clearCurve();
    names_ = optimizer->space().names();
    for (const optim::LogRow& row : optimizer->log())
        showRow(row);
    return launch(std::move(optimizer));
}

bool OptimizationPanel::launch(std::unique_ptr<optim::Optimizer> optimizer) {
    mode_->setCurrentIndex(0);
    remoteRows_ = false;
    runConfig_ = config_;
    names_ = optimizer->space().names();
    bestX_ = Eigen::VectorXd();
    if (!rows_.empty())
        bestX_ = rows_.back().bestX;
    startEvaluations_ = optimizer->evaluations();
    startIterations_ = optimizer->iteration();
    maxIterations_ = optimizer->settings().maxIterations;
    cancel_ = false;
    pauseRequested_ = false;
    pausedNow_ = false;
    pausedMs_ = 0;
    cancelled_ = false;
    stopReason_.clear();
    lastError_.clear();
    clock_.start();
    showProgress(tr("Running\u2026"));

    // the run in its thread; progress comes back by queued calls to this panel
    const model::RobotConfig config = runConfig_;
    const int threads = threads_->value();
    const QString checkpoint = checkpoint_->text().trimmed();
    std::shared_ptr<optim::Optimizer> shared(std::move(optimizer));
    thread_ = QThread::create([this, shared, config, threads, checkpoint] {
        sim::GaitCalculator calculator(config);
        optim::ThreadPoolEvaluator evaluator(calculator, threads);
        optim::RunCallbacks callbacks;
        callbacks.onIteration = [this](const optim::LogRow& row) {
            QMetaObject::invokeMethod(
                this, [this, row] { showRow(row); }, Qt::QueuedConnection);
        };
        callbacks.cancelRequested = [this] { return cancel_.load(); };
        callbacks.pauseRequested = [this] { return pauseRequested_.load(); };
        callbacks.onPaused = [this] {
            QMetaObject::invokeMethod(
                this, [this] { showPaused(); }, Qt::QueuedConnection);
        };
        optim::RunOptions options;
        options.checkpointPath = checkpoint;
        bool cancelled = false;
        QString reason, error, check;
        try {
            const optim::RunResult r =
                optim::runOptimization(*shared, evaluator, callbacks, options);
            cancelled = r.cancelled;
            reason = r.stopReason;
            // the best gait from 8 starts: the best of many single runs is often a lucky one
            if (!cancelled && std::isfinite(r.bestValue) &&
                r.bestParameters.size() == sim::parameterSpace(config).size()) {
                QMetaObject::invokeMethod(
                    this,
                    [this] { showStartsCheck(tr("Checking the best gait from 8 starts\u2026")); },
                    Qt::QueuedConnection);
                const std::optional<sim::StartsCheck> c = sim::checkFromStarts(
                    sim::withParameters(config, r.bestParameters), 8, threads, &cancel_);
                if (c)
                    check = tr("Best gait %1").arg(c->summary()) +
                            (c->dependsOnStart
                                 ? tr(" \u2014 its distance depends on its start: the best "
                                      "may be a lucky run (Check convergence tells more)")
                                 : QString());
            }
        } catch (const Error& e) {
            error = e.message();
        } catch (const std::exception& e) {
            error = QString::fromLocal8Bit(e.what());
        }
        QMetaObject::invokeMethod(
            this,
            [this, cancelled, reason, error, check] { finish(cancelled, reason, error, check); },
            Qt::QueuedConnection);
    });
    thread_->setObjectName(QStringLiteral("optimization"));
    thread_->start();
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
}

void OptimizationPanel::showRow(const optim::LogRow& row) {
    rows_.push_back(row);
    bestX_ = row.bestX;
    const double x = static_cast<double>(row.iteration);
    if (std::isfinite(row.best))
        best_->append(x, row.best);
    if (std::isfinite(row.mean))
        mean_->append(x, row.mean);
    // the axes hold every point
    double lo = 1, hi = 0;
    for (QLineSeries* s : {best_, mean_})
        for (const QPointF& p : s->points()) {
            lo = std::min(lo, p.y());
            hi = std::max(hi, p.y());
        }
    if (lo <= hi) {
        const double pad = std::max(1e-3, (hi - lo) * 0.1);
        y_->setRange(lo - pad, hi + pad);
    }
    x_->setRange(0, std::max<double>(1, x));

    // the best parameters
    bestTable_->setRowCount(static_cast<int>(row.bestX.size()));
    for (int i = 0; i < row.bestX.size(); ++i) {
        const QString name = i < names_.size() ? names_[i] : QStringLiteral("x%1").arg(i + 1);
        bestTable_->setItem(i, 0, new QTableWidgetItem(name));
        bestTable_->setItem(i, 1, new QTableWidgetItem(QString::number(row.bestX[i], 'g', 6)));
    }

    if (remoteRows_)
        showRemoteProgress(row);
    else if (isRunning() && clock_.isValid())
        showLocalProgress(row);
    updateButtons();
    Q_EMIT iterationShown(row);
}

double OptimizationPanel::activeSeconds() const {
    // the run's time, without its pauses
    qint64 ms = clock_.elapsed() - pausedMs_;
    if (pausedNow_)
        ms -= pausedClock_.elapsed();
    return static_cast<double>(std::max<qint64>(0, ms)) / 1000.0;
}

void OptimizationPanel::showLocalProgress(const optim::LogRow& row) {
    // evaluations per second and the time left of this run
    const double seconds = activeSeconds();
    const double rate =
        seconds > 0 ? static_cast<double>(row.evaluations - startEvaluations_) / seconds : 0;
    const qint64 done = row.iteration - startIterations_;
    QString eta = tr("unknown");
    if (maxIterations_ > 0 && done > 0)
        eta = formatDuration(
            seconds / static_cast<double>(done) *
            static_cast<double>(std::max<qint64>(0, maxIterations_ - row.iteration)));
    QString text = tr("Iteration %1: best %2, mean %3 \u2014 %4 evaluations/s, ETA %5")
                       .arg(row.iteration)
                       .arg(row.best, 0, 'g', 5)
                       .arg(row.mean, 0, 'g', 5)
                       .arg(rate, 0, 'f', 1)
                       .arg(eta);
    if (pauseRequested_)
        text += tr(" \u2014 pausing\u2026");
    showProgress(text);
}

void OptimizationPanel::pause() {
    if (!isRunning() || pauseRequested_)
        return;
    // the driver lets the evaluations running now finish, then waits (showPaused())
    pauseRequested_ = true;
    showProgress(tr("Pausing after the evaluations running now\u2026"));
    updateButtons();
}

void OptimizationPanel::showPaused() {
    // (a pause already continued is not shown)
    if (!isRunning() || !pauseRequested_ || pausedNow_)
        return;
    pausedNow_ = true;
    pausedClock_.start();
    if (rows_.empty())
        showProgress(
            tr("Paused before the first iteration ended \u2014 Continue goes on "
               "with the same run."));
    else
        showProgress(tr("Paused after iteration %1 (best %2) \u2014 Continue goes on "
                        "with the same run.")
                         .arg(rows_.back().iteration)
                         .arg(rows_.back().best, 0, 'g', 5));
    updateButtons();
    Q_EMIT runPaused();
}

void OptimizationPanel::continueRun() {
    if (!isRunning() || !pauseRequested_)
        return;
    if (pausedNow_)
        pausedMs_ += pausedClock_.elapsed();
    pausedNow_ = false;
    pauseRequested_ = false;
    showProgress(tr("Running\u2026"));
    updateButtons();
}

void OptimizationPanel::showStartsCheck(const QString& text) {
    starts_->setText(text);
    starts_->setToolTip(text);
    starts_->setVisible(!text.isEmpty());
}

void OptimizationPanel::finish(bool cancelled, const QString& reason, const QString& error,
                               const QString& startsCheck) {
    if (thread_) {
        thread_->wait();
        delete thread_;
        thread_ = nullptr;
    }
    cancelled_ = cancelled;
    stopReason_ = reason;
    showStartsCheck(startsCheck);
    pauseRequested_ = false;
    pausedNow_ = false;
    if (!error.isEmpty())
        fail(error);
    else
        showProgress(progress_->text() + QStringLiteral(" \u2014 ") +
                     (cancelled ? tr("stopped") : tr("finished (%1)").arg(reason)));
    updateButtons();
    Q_EMIT runFinished(cancelled);
}

void OptimizationPanel::stop() {
    cancel_ = true;
}

void OptimizationPanel::shutDown() {
    // the server connection and this studio's workers (waiting for their evaluations)
    if (observer_) {
        observer_->disconnect(this);
        delete observer_;
        observer_ = nullptr;
    }
    contributing_ = nullptr;
    workers_.clear();
    for (RemoteWorker* w : findChildren<RemoteWorker*>(QString(), Qt::FindDirectChildrenOnly)) {
        w->disconnect(this);
        delete w;
    }
    // the local run
    if (thread_) {
        cancel_ = true;
        thread_->wait();
        delete thread_;
        thread_ = nullptr;
    }
    pauseRequested_ = false;
    pausedNow_ = false;
    updateButtons();
}

// ------------------------------------------------------------------------------------------------
// a server's run

bool OptimizationPanel::connectToServer() {
    if (isRunning()) {
        fail(tr("Stop the local optimization first."));
        return false;
    }
    if (isRemote()) {
        fail(tr("Already connected to %1.").arg(remoteAddress_));
        return false;
    }
    // where, and the shared secret
    const QString address = server_->text().trimmed();
    QString host;
    quint16 port = 0;
    if (!parseServerAddress(address, &host, &port)) {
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
    remoteHost_ = host;
    remotePort_ = port;
    remoteAddress_ = address;
    remoteSecret_ = secret;
    clearCurve();
    names_.clear();
    remoteConfig_.reset();
    remoteSummary_.reset();
    remoteRows_ = true;
    connectedMs_ = -1;
    rateReference_.reset();
    lastRowMs_ = -kBurstMs;
    lastError_.clear();
    workers_.clear();  // (workers of an earlier connection still stopping count no more)
    jobsOfStoppedWorkers_ = 0;
    contributionState_.clear();

    net::ObserverSettings settings;
    settings.host = host;
    settings.port = port;
    settings.secret = secret;
    observer_ = new net::ObserverClient(settings, this);
    connect(observer_, &net::ObserverClient::connected, this,
            &OptimizationPanel::onRemoteConnected);
    connect(observer_, &net::ObserverClient::rowReceived, this, &OptimizationPanel::showRow);
    connect(observer_, &net::ObserverClient::runFinished, this,
            &OptimizationPanel::onRemoteFinished);
    connect(observer_, &net::ObserverClient::failed, this, &OptimizationPanel::onRemoteFailed);
    remoteClock_.start();
    showProgress(tr("Connecting to %1\u2026").arg(address));
    observer_->connectToServer();
    if (contribute_->isChecked())
        startContributing();
    updateContribution();
    updateButtons();
    return true;
}

bool OptimizationPanel::isWatching() const {
    return observer_ && observer_->isConnected();
}

void OptimizationPanel::onRemoteConnected() {
    connectedMs_ = remoteClock_.elapsed();
    // the run's open parameters, from the config the server sent
    QString parameters;
    const model::ConfigReadResult r =
        model::parseConfig(observer_->config(), tr("config of %1").arg(remoteAddress_));
    try {
        if (r.config) {
            names_ = sim::parameterSpace(*r.config).names();
            remoteConfig_ = *r.config;
            parameters = names_.size() == 1 ? tr(" (1 open parameter)")
                                            : tr(" (%1 open parameters)").arg(names_.size());
        }
    } catch (const Error&) {
        remoteConfig_.reset();
    }
    showProgress(tr("Watching the run of %1%2\u2026").arg(remoteAddress_, parameters));
    updateButtons();
    Q_EMIT remoteConnected();
}

void OptimizationPanel::showRemoteProgress(const optim::LogRow& row) {
    QString text = tr("Server iteration %1: best %2, mean %3")
                       .arg(row.iteration)
                       .arg(row.best, 0, 'g', 5)
                       .arg(row.mean, 0, 'g', 5);
    const qint64 now = remoteClock_.elapsed();
    const bool burst = now - lastRowMs_ < kBurstMs;
    lastRowMs_ = now;
    // the run's history comes at once: rates start after it
    if (!rateReference_ || burst) {
        rateReference_ = row;
        rateReferenceMs_ = now;
    } else {
        const double seconds = static_cast<double>(now - rateReferenceMs_) / 1000.0;
        const qint64 done = row.iteration - rateReference_->iteration;
        const double rate =
            seconds > 0
                ? static_cast<double>(row.evaluations - rateReference_->evaluations) / seconds
                : 0;
        text += tr(" \u2014 %1 evaluations/s").arg(rate, 0, 'f', 1);
        // the server does not say how long it runs: the file's iterations, if it keeps them
        const qint64 planned = remoteConfig_ ? remoteConfig_->optimizer.iterations : 0;
        if (planned > row.iteration && done > 0 && seconds > 0)
            text += tr(", ETA %1 if %2 iterations")
                        .arg(formatDuration(seconds / static_cast<double>(done) *
                                            static_cast<double>(planned - row.iteration)))
                        .arg(planned);
    }
    showProgress(text);
}

void OptimizationPanel::onRemoteFinished(const net::RunSummary& summary) {
    remoteSummary_ = summary;
    closeRemote();
    showProgress(tr("The run of %1 finished (%2): best %3 after %4 evaluations.")
                     .arg(remoteAddress_, summary.stopReason)
                     .arg(summary.bestValue, 0, 'g', 8)
                     .arg(summary.evaluations));
    Q_EMIT remoteFinished(summary);
}

void OptimizationPanel::onRemoteFailed(const QString& reason) {
    const QString message = connectedMs_ >= 0
                                ? tr("Lost the server at %1: %2.").arg(remoteAddress_, reason)
                                : tr("Cannot watch the run of %1: %2.").arg(remoteAddress_, reason);
    closeRemote();
    fail(message);
    Q_EMIT remoteFailed(message);
}

void OptimizationPanel::disconnectFromServer() {
    if (!isRemote())
        return;
    closeRemote();
    showProgress(tr("Disconnected from %1.").arg(remoteAddress_));
}

void OptimizationPanel::closeRemote() {
    // (called from the observer's signals: it goes later)
    if (observer_) {
        observer_->disconnect(this);
        observer_->disconnectFromServer();
        observer_->deleteLater();
        observer_ = nullptr;
    }
    stopContributing();
    updateButtons();
}

void OptimizationPanel::startContributing() {
    if (contributing_ || !isRemote())
        return;
    net::WorkerSettings settings;
    settings.host = remoteHost_;
    settings.port = remotePort_;
    settings.secret = remoteSecret_;
    settings.threads = contributeThreads_->value();
    auto* w = new RemoteWorker(settings, this);
    contributing_ = w;
    workers_.push_back(w);
    const QString threads = w->threads() == 1 ? tr("1 thread") : tr("%1 threads").arg(w->threads());
    // what it does, while it belongs to this connection
    auto current = [this, w] {
        return std::find(workers_.begin(), workers_.end(), w) != workers_.end();
    };
    connect(w, &RemoteWorker::connected, this, [this, w, current, threads](const QString& at) {
        if (current() && w == contributing_)
            contributionState_ = tr("Contributing %1 to %2").arg(threads, at);
        updateContribution();
    });
    connect(w, &RemoteWorker::disconnected, this,
            [this, w, current, threads](const QString& reason, int retryMs) {
                if (current() && w == contributing_)
                    contributionState_ = tr("Contributing %1: %2; retrying in %3 s")
                                             .arg(threads, reason)
                                             .arg(retryMs / 1000.0, 0, 'f', 1);
                updateContribution();
            });
    connect(w, &RemoteWorker::finished, this, [this, current, threads] {
        if (current())
            contributionState_ = tr("Contributed %1 until the end of the run").arg(threads);
        updateContribution();
    });
    connect(w, &RemoteWorker::failed, this, [this, current](const QString& message) {
        if (current())
            contributionState_ = tr("Not contributing: %1").arg(message);
        updateContribution();
    });
    connect(w, &RemoteWorker::resultsSentChanged, this, &OptimizationPanel::updateContribution);
    connect(w, &RemoteWorker::stopped, this, [this, w] {
        // its jobs stay counted for this connection
        auto it = std::find(workers_.begin(), workers_.end(), w);
        if (it != workers_.end()) {
            jobsOfStoppedWorkers_ += w->resultsSent();
            workers_.erase(it);
        }
        if (contributing_ == w)
            contributing_ = nullptr;
        w->deleteLater();
        updateContribution();
        updateButtons();
    });
    contributionState_ = tr("Contributing %1: connecting\u2026").arg(threads);
    w->start();
    updateContribution();
}

void OptimizationPanel::stopContributing() {
    if (!contributing_)
        return;
    // it stops once its running evaluations are done (stopped())
    RemoteWorker* w = contributing_;
    contributing_ = nullptr;
    if (!contributionState_.startsWith(tr("Contributed")) &&
        !contributionState_.startsWith(tr("Not contributing")))
        contributionState_ = tr("Not contributing");
    w->stop();
    updateContribution();
}

qint64 OptimizationPanel::jobsContributed() const {
    qint64 n = jobsOfStoppedWorkers_;
    for (const RemoteWorker* w : workers_)
        n += w->resultsSent();
    return n;
}

void OptimizationPanel::updateContribution() {
    if (contributionState_.isEmpty()) {
        contribution_->setText(
            tr("Contribute: evaluate jobs of the server's run on this computer too."));
        return;
    }
    const qint64 jobs = jobsContributed();
    const QString count = jobs == 1 ? tr("this studio evaluated 1 job")
                                    : tr("this studio evaluated %1 jobs").arg(jobs);
    contribution_->setText(QStringLiteral("%1 \u2014 %2.").arg(contributionState_, count));
}

// ------------------------------------------------------------------------------------------------
// the best parameters and the buttons

bool OptimizationPanel::bestFitsDesign() {
    // a server's run: only for a design with the same open parameters
    if (!remoteRows_)
        return true;
    if (!remoteConfig_) {
        fail(
            tr("The server's config could not be read here: its best parameters cannot be "
               "used."));
        return false;
    }
    try {
        const optim::ParameterSpace remote = sim::parameterSpace(*remoteConfig_);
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
    start_->setEnabled(!running && !remote);
    resume_->setEnabled(!running && !remote);
    stop_->setEnabled(running);
    pause_->setEnabled(running);
    startPause_->setCurrentWidget(running ? pause_ : start_);
    pause_->setChecked(running && pauseRequested_);
    pause_->setText(running && pauseRequested_ ? tr("Continue") : tr("Pause"));
    algorithm_->setEnabled(!running);
    settings_->setEnabled(!running);
    connect_->setEnabled(!running && !remote);
    disconnect_->setEnabled(remote);
    for (QWidget* w : std::initializer_list<QWidget*>{server_, tokenKind_, token_, browseToken_})
        w->setEnabled(!remote);
    contributeThreads_->setEnabled(!contributing_);
    // one source for the curve at a time
    mode_->setTabEnabled(0, !remote);
    mode_->setTabEnabled(1, !running);
    apply_->setEnabled(bestX_.size() > 0);
    watch_->setEnabled(bestX_.size() > 0);
}

}  // namespace roombots::widgets
