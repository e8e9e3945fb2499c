#pragma once
// ConvergenceJob: runConvergenceStudy() (convergence.h) in a thread of its own, for a caller
// that must not wait for it (the studio). It reports progress and the result by signals,
// emitted in its thread (queued to receivers in other threads). stop() returns at once: no
// run starts after it and the result is empty; the runs under way finish in the background,
// and the destructor waits for them.

#include "sim/convergence.h"

#include <QMetaType>
#include <QObject>
#include <atomic>

class QThread;

namespace roombots::sim {

class ConvergenceJob : public QObject {
    Q_OBJECT
public:
    /// A study of config at settings from `headings` starts each, on `threads` threads.
    ConvergenceJob(model::RobotConfig config, std::vector<SolverSetting> settings, int headings,
                   int threads, QObject* parent = nullptr);
    /// Stops the study and waits for the runs under way.
    ~ConvergenceJob() override;

    /// Starts the study; once only.
    void start();
    /// No more runs start; finished() then comes with an empty result.
    void stop();
    /// Whether the thread is going (also while stopped runs finish).
    bool isRunning() const;
    /// The starts of each setting.
    int headings() const { return headings_; }

Q_SIGNALS:
    /// After each run: done of total runs.
    void progressed(int done, int total);
    /// The study's rows (the last setting the reference), or empty when it was stopped.
    void finished(const std::vector<roombots::sim::SettingResult>& rows);

private:
    model::RobotConfig config_;
    std::vector<SolverSetting> settings_;
    int headings_ = 1;
    int threads_ = 1;
    std::atomic<bool> stop_{false};
    QThread* thread_ = nullptr;
};

}  // namespace roombots::sim

Q_DECLARE_METATYPE(std::vector<roombots::sim::SettingResult>)
