#pragma once
// The two forms of the Optimization dock, which hold what the user typed and turn it into the
// settings of a run; they start nothing.
//   LocalRunForm   a local run: algorithm and its settings (optim::defaultSettings, the
//                  file's for its own algorithm), iterations, threads, seed, checkpoint file
//   ServerForm     a server's run: host:port, a token file or the token itself, and threads
//                  of this studio to contribute; shows what the contribution does

#include "core/model/config.h"
#include "sim/optimization_session.h"

#include <QWidget>

class QCheckBox;
class QComboBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace roombots::sim {
struct Contribution;
}

namespace roombots::widgets {

class LocalRunForm : public QWidget {
    Q_OBJECT
public:
    explicit LocalRunForm(QWidget* parent = nullptr);

    /// Shows the file's optimizer: its algorithm, iterations, seed and settings.
    void setSpec(const model::OptimizerSpec& spec);
    /// The settings of a new run as typed (the session checks them).
    sim::SessionSettings newRun() const;
    /// The settings that resume the checkpoint file shown (and keep writing it).
    sim::SessionSettings resumedRun() const;
    /// Sets a setting of the table by name (e.g. "swarm_size"); false when it has none.
    bool setSetting(const QString& name, const QString& value);
    /// Disables what a running session cannot change.
    void setRunning(bool running);

    QComboBox* algorithmBox() const { return algorithm_; }
    QSpinBox* iterationsBox() const { return iterations_; }
    QSpinBox* threadsBox() const { return threads_; }
    QSpinBox* seedBox() const { return seed_; }
    QTableWidget* settingsTable() const { return settings_; }
    QLineEdit* checkpointEdit() const { return checkpoint_; }

Q_SIGNALS:
    /// The algorithm's defaults could not be shown (an unknown algorithm in the file).
    void problem(const QString& message);

private:
    void fillSettings();

    model::OptimizerSpec spec_;
    QComboBox* algorithm_ = nullptr;
    QSpinBox* iterations_ = nullptr;
    QSpinBox* threads_ = nullptr;
    QSpinBox* seed_ = nullptr;
    QLineEdit* checkpoint_ = nullptr;
    QTableWidget* settings_ = nullptr;
};

class ServerForm : public QWidget {
    Q_OBJECT
public:
    explicit ServerForm(QWidget* parent = nullptr);

    /// The server and its secret as typed; false with *error saying what is wrong (not
    /// HOST:PORT, a token file that cannot be read).
    bool target(QString* host, quint16* port, QByteArray* secret, QString* error) const;
    /// Threads to contribute, 0 when Contribute is not checked.
    int contributedThreads() const;
    /// Locks the address and secret while connected, and the thread count while contributing.
    void setConnected(bool connected, bool contributing);
    /// Shows what this studio's worker does.
    void showContribution(const sim::Contribution& contribution);

    QLineEdit* serverEdit() const { return server_; }
    QComboBox* tokenKindBox() const { return tokenKind_; }
    QLineEdit* tokenEdit() const { return token_; }
    QCheckBox* contributeBox() const { return contribute_; }
    QSpinBox* contributeThreadsBox() const { return contributeThreads_; }
    QLabel* contributionLabel() const { return contribution_; }

Q_SIGNALS:
    /// Contribute was checked or unchecked (threads: the count to contribute).
    void contributeToggled(bool on, int threads);

private:
    QLineEdit* server_ = nullptr;
    QComboBox* tokenKind_ = nullptr;
    QLineEdit* token_ = nullptr;
    QPushButton* browseToken_ = nullptr;
    QCheckBox* contribute_ = nullptr;
    QSpinBox* contributeThreads_ = nullptr;
    QLabel* contribution_ = nullptr;
};

}  // namespace roombots::widgets
