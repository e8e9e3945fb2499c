#include "widgets/optimization_panel.h"

#include "core/optim/checkpoint.h"
#include "core/optim/factory.h"
#include "core/optim/run.h"
#include "core/optim/thread_pool_evaluator.h"
#include "core/util/error.h"
#include "sim/gait_evaluation.h"

#include <QComboBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QThread>
#include <QVBoxLayout>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>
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
}  // namespace

OptimizationPanel::OptimizationPanel(QWidget* parent) : QWidget(parent) {
    // the run's settings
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
    checkpoint_ = new QLineEdit(this);
    checkpoint_->setPlaceholderText(
        tr("checkpoint file (written every iteration; read by Resume)"));
    settings_ = new QTableWidget(0, 2, this);
    settings_->setHorizontalHeaderLabels({tr("Setting"), tr("Value")});
    settings_->horizontalHeader()->setStretchLastSection(true);
    settings_->verticalHeader()->hide();
    auto* form = new QGridLayout;
    form->addWidget(new QLabel(tr("Algorithm:"), this), 0, 0);
    form->addWidget(algorithm_, 0, 1);
    form->addWidget(new QLabel(tr("Iterations:"), this), 0, 2);
    form->addWidget(iterations_, 0, 3);
    form->addWidget(new QLabel(tr("Threads:"), this), 1, 0);
    form->addWidget(threads_, 1, 1);
    form->addWidget(new QLabel(tr("Seed:"), this), 1, 2);
    form->addWidget(seed_, 1, 3);
    form->addWidget(new QLabel(tr("Checkpoint:"), this), 2, 0);
    form->addWidget(checkpoint_, 2, 1, 1, 3);

    // the buttons
    start_ = new QPushButton(tr("Start"), this);
    stop_ = new QPushButton(tr("Stop"), this);
    resume_ = new QPushButton(tr("Resume"), this);
    apply_ = new QPushButton(tr("Apply best"), this);
    watch_ = new QPushButton(tr("Watch best gait"), this);
    auto* buttons = new QGridLayout;
    buttons->addWidget(start_, 0, 0);
    buttons->addWidget(stop_, 0, 1);
    buttons->addWidget(resume_, 0, 2);
    buttons->addWidget(apply_, 1, 0);
    buttons->addWidget(watch_, 1, 1, 1, 2);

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
    progress_ = new QLabel(this);

    auto* left = new QVBoxLayout;
    left->addLayout(form);
    left->addWidget(settings_, 1);
    auto* results = new QHBoxLayout;
    results->addWidget(chart_, 2);
    results->addWidget(bestTable_, 1);
    auto* right = new QVBoxLayout;
    right->addLayout(buttons);
    right->addLayout(results, 1);
    right->addWidget(progress_);
    auto* layout = new QHBoxLayout(this);
    layout->addLayout(left, 1);
    layout->addLayout(right, 2);

    connect(algorithm_, &QComboBox::currentTextChanged, this, &OptimizationPanel::fillSettings);
    connect(start_, &QPushButton::clicked, this, &OptimizationPanel::start);
    connect(stop_, &QPushButton::clicked, this, &OptimizationPanel::stop);
    connect(resume_, &QPushButton::clicked, this, &OptimizationPanel::resume);
    connect(apply_, &QPushButton::clicked, this, [this] {
        if (bestX_.size() > 0)
            Q_EMIT applyBestRequested(bestX_);
    });
    connect(watch_, &QPushButton::clicked, this, [this] {
        if (bestX_.size() > 0)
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
    progress_->setText(message);
}

bool OptimizationPanel::start() {
    if (isRunning()) {
        fail(tr("An optimization is running."));
        return false;
    }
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
    rows_.clear();
    best_->clear();
    mean_->clear();
    return launch(std::move(optimizer));
}

bool OptimizationPanel::resume() {
    if (isRunning()) {
        fail(tr("An optimization is running."));
        return false;
    }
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
    rows_.clear();
    best_->clear();
    mean_->clear();
    for (const optim::LogRow& row : optimizer->log())
        showRow(row);
    return launch(std::move(optimizer));
}

bool OptimizationPanel::launch(std::unique_ptr<optim::Optimizer> optimizer) {
    runConfig_ = config_;
    names_ = optimizer->space().names();
    bestX_ = Eigen::VectorXd();
    if (!rows_.empty())
        bestX_ = rows_.back().bestX;
    startEvaluations_ = optimizer->evaluations();
    startIterations_ = optimizer->iteration();
    maxIterations_ = optimizer->settings().maxIterations;
    cancel_ = false;
    cancelled_ = false;
    stopReason_.clear();
    lastError_.clear();
    clock_.start();
    progress_->setText(tr("Running\u2026"));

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
        optim::RunOptions options;
        options.checkpointPath = checkpoint;
        bool cancelled = false;
        QString reason, error;
        try {
            const optim::RunResult r =
                optim::runOptimization(*shared, evaluator, callbacks, options);
            cancelled = r.cancelled;
            reason = r.stopReason;
        } catch (const Error& e) {
            error = e.message();
        } catch (const std::exception& e) {
            error = QString::fromLocal8Bit(e.what());
        }
        QMetaObject::invokeMethod(
            this, [this, cancelled, reason, error] { finish(cancelled, reason, error); },
            Qt::QueuedConnection);
    });
    thread_->setObjectName(QStringLiteral("optimization"));
    thread_->start();
    updateButtons();
    return true;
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
        bestTable_->setItem(i, 0, new QTableWidgetItem(names_.value(i)));
        bestTable_->setItem(i, 1, new QTableWidgetItem(QString::number(row.bestX[i], 'g', 6)));
    }

    // progress of this run: evaluations per second and the time left
    if (isRunning() && clock_.isValid()) {
        const double seconds = static_cast<double>(clock_.elapsed()) / 1000.0;
        const double rate =
            seconds > 0 ? static_cast<double>(row.evaluations - startEvaluations_) / seconds : 0;
        const qint64 done = row.iteration - startIterations_;
        QString eta = tr("unknown");
        if (maxIterations_ > 0 && done > 0)
            eta = formatDuration(
                seconds / static_cast<double>(done) *
                static_cast<double>(std::max<qint64>(0, maxIterations_ - row.iteration)));
        progress_->setText(tr("Iteration %1: best %2, mean %3 \u2014 %4 evaluations/s, ETA %5")
                               .arg(row.iteration)
                               .arg(row.best, 0, 'g', 5)
                               .arg(row.mean, 0, 'g', 5)
                               .arg(rate, 0, 'f', 1)
                               .arg(eta));
    }
    updateButtons();
    Q_EMIT iterationShown(row);
}

void OptimizationPanel::finish(bool cancelled, const QString& reason, const QString& error) {
    if (thread_) {
        thread_->wait();
        delete thread_;
        thread_ = nullptr;
    }
    cancelled_ = cancelled;
    stopReason_ = reason;
    if (!error.isEmpty())
        fail(error);
    else
        progress_->setText(progress_->text() + QStringLiteral(" \u2014 ") +
                           (cancelled ? tr("stopped") : tr("finished (%1)").arg(reason)));
    updateButtons();
    Q_EMIT runFinished(cancelled);
}

void OptimizationPanel::stop() {
    cancel_ = true;
}

void OptimizationPanel::shutDown() {
    if (!thread_)
        return;
    cancel_ = true;
    thread_->wait();
    delete thread_;
    thread_ = nullptr;
    updateButtons();
}

void OptimizationPanel::updateButtons() {
    const bool running = isRunning();
    start_->setEnabled(!running);
    resume_->setEnabled(!running);
    stop_->setEnabled(running);
    algorithm_->setEnabled(!running);
    settings_->setEnabled(!running);
    apply_->setEnabled(bestX_.size() > 0);
    watch_->setEnabled(bestX_.size() > 0);
}

}  // namespace roombots::widgets
