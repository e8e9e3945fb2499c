#include "widgets/optimization_forms.h"

#include "core/net/protocol.h"
#include "core/optim/factory.h"
#include "core/util/error.h"
#include "sim/remote_run.h"

#include <QCheckBox>
#include <QComboBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QGridLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QThread>
#include <QVBoxLayout>
#include <initializer_list>
#include <limits>

namespace roombots::widgets {

namespace {
// settings the form sets itself, not shown in the table
bool ownSetting(const QString& name) {
    return name == QLatin1String("max_iterations") || name == QLatin1String("max_evaluations");
}
}  // namespace

// ------------------------------------------------------------------------------------------------
// a local run

LocalRunForm::LocalRunForm(QWidget* parent) : QWidget(parent) {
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
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->addLayout(form);
    layout->addWidget(settings_, 1);
    connect(algorithm_, &QComboBox::currentTextChanged, this, &LocalRunForm::fillSettings);
    fillSettings();
}

void LocalRunForm::setSpec(const model::OptimizerSpec& spec) {
    spec_ = spec;
    const QSignalBlocker blocker(algorithm_);
    const int index = algorithm_->findText(spec.algorithm);
    if (index >= 0)
        algorithm_->setCurrentIndex(index);
    iterations_->setValue(spec.iterations);
    seed_->setValue(static_cast<int>(spec.seed));
    fillSettings();
}

void LocalRunForm::fillSettings() {
    // the algorithm's defaults, overridden by the file's settings for its own algorithm
    settings_->setRowCount(0);
    optim::SettingsMap values;
    try {
        values = optim::defaultSettings(algorithm_->currentText());
    } catch (const Error& e) {
        Q_EMIT problem(e.message());
        return;
    }
    if (spec_.algorithm == algorithm_->currentText())
        for (const auto& [name, value] : spec_.settings)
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

bool LocalRunForm::setSetting(const QString& name, const QString& value) {
    for (int row = 0; row < settings_->rowCount(); ++row)
        if (settings_->item(row, 0)->text() == name) {
            settings_->item(row, 1)->setText(value);
            return true;
        }
    return false;
}

sim::SessionSettings LocalRunForm::newRun() const {
    sim::SessionSettings s;
    s.algorithm = algorithm_->currentText();
    for (int row = 0; row < settings_->rowCount(); ++row)
        s.settings[settings_->item(row, 0)->text()] = settings_->item(row, 1)->text().trimmed();
    s.iterations = iterations_->value();
    s.seed = static_cast<quint64>(seed_->value());
    s.threads = threads_->value();
    s.checkpointPath = checkpoint_->text().trimmed();
    // the best gait in both engines: one that walks in both suits a real robot better
    s.checkOtherEngine = true;
    return s;
}

sim::SessionSettings LocalRunForm::resumedRun() const {
    sim::SessionSettings s;
    s.resumePath = checkpoint_->text().trimmed();
    s.checkpointPath = s.resumePath;
    s.threads = threads_->value();
    s.checkOtherEngine = true;
    return s;
}

void LocalRunForm::setRunning(bool running) {
    // (a run takes its settings when it starts: none of them changes it afterwards)
    for (QWidget* w : std::initializer_list<QWidget*>{algorithm_, settings_, iterations_, threads_,
                                                      seed_, checkpoint_})
        w->setEnabled(!running);
}

// ------------------------------------------------------------------------------------------------
// a server's run

ServerForm::ServerForm(QWidget* parent) : QWidget(parent) {
    server_ = new QLineEdit(QStringLiteral("127.0.0.1:7447"), this);
    server_->setPlaceholderText(tr("host:port of 'roombots serve'"));
    tokenKind_ = new QComboBox(this);
    tokenKind_->addItems({tr("Token file:"), tr("Token:")});
    token_ = new QLineEdit(this);
    browseToken_ = new QPushButton(tr("\u2026"), this);
    browseToken_->setToolTip(tr("Choose the token file"));
    browseToken_->setMaximumWidth(32);
    contribute_ = new QCheckBox(tr("Contribute threads:"), this);
    contribute_->setToolTip(
        tr("Also evaluate the server's jobs on this computer (the design's simulation)"));
    contributeThreads_ = new QSpinBox(this);
    contributeThreads_->setRange(1, 256);
    contributeThreads_->setValue(1);
    contribution_ = new QLabel(this);
    contribution_->setWordWrap(true);
    auto* form = new QGridLayout(this);
    form->setContentsMargins(2, 2, 2, 2);
    form->addWidget(new QLabel(tr("Server:"), this), 0, 0);
    form->addWidget(server_, 0, 1, 1, 2);
    form->addWidget(tokenKind_, 1, 0);
    form->addWidget(token_, 1, 1);
    form->addWidget(browseToken_, 1, 2);
    form->addWidget(contribute_, 2, 0);
    form->addWidget(contributeThreads_, 2, 1, 1, 2, Qt::AlignLeft);
    form->addWidget(contribution_, 3, 0, 1, 3);
    form->setRowStretch(4, 1);
    form->setColumnStretch(1, 1);

    connect(tokenKind_, QOverload<int>::of(&QComboBox::currentIndexChanged), this, [this](int i) {
        // a token typed in is not shown
        token_->setEchoMode(i == 1 ? QLineEdit::Password : QLineEdit::Normal);
        // (the field is narrow: what empty means first, the whole of it as tool tip)
        token_->setPlaceholderText(i == 1 ? tr("empty: none") : tr("empty: your token file"));
        token_->setToolTip(i == 1 ? tr("The shared secret of the server (empty: none)")
                                  : tr("The file holding the server's shared secret (empty: "
                                       "this user's, %1)")
                                        .arg(net::defaultTokenPath()));
        browseToken_->setVisible(i == 0);
    });
    tokenKind_->setCurrentIndex(1);
    tokenKind_->setCurrentIndex(0);
    connect(browseToken_, &QPushButton::clicked, this, [this] {
        const QString path = QFileDialog::getOpenFileName(this, tr("Token file"), token_->text());
        if (!path.isEmpty())
            token_->setText(path);
    });
    connect(contribute_, &QCheckBox::toggled, this,
            [this](bool on) { Q_EMIT contributeToggled(on, contributeThreads_->value()); });
    showContribution(sim::Contribution());
}

bool ServerForm::target(QString* host, quint16* port, QByteArray* secret, QString* error) const {
    const QString address = server_->text().trimmed();
    if (!sim::parseServerAddress(address, host, port)) {
        *error =
            tr("Expected the server as HOST:PORT, e.g. 127.0.0.1:7447, got '%1'.").arg(address);
        return false;
    }
    secret->clear();
    const QString token = token_->text().trimmed();
    if (tokenKind_->currentIndex() == 1) {
        *secret = token.toUtf8();
        return true;
    }
    // no file named: this user's token file, when there is one
    const QString path = token.isEmpty() ? net::defaultTokenPath() : token;
    if (token.isEmpty() && !QFileInfo::exists(path))
        return true;
    try {
        *secret = net::readTokenFile(path);
    } catch (const Error& e) {
        *error = e.message();
        return false;
    }
    return true;
}

int ServerForm::contributedThreads() const {
    return contribute_->isChecked() ? contributeThreads_->value() : 0;
}

void ServerForm::setConnected(bool connected, bool contributing) {
    for (QWidget* w : std::initializer_list<QWidget*>{server_, tokenKind_, token_, browseToken_})
        w->setEnabled(!connected);
    contributeThreads_->setEnabled(!contributing);
}

void ServerForm::showContribution(const sim::Contribution& c) {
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
}

}  // namespace roombots::widgets
