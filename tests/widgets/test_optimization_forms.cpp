// The Optimization dock's parts on their own: the local form turns its fields into a
// session's settings (the file's settings over the algorithm's defaults), the server form its
// address and secret (refusing what cannot be used) and shows the contribution's state; the
// results view draws the rows it is given with round ticks.
#include "sim/remote_run.h"
#include "widgets/objective_view.h"
#include "widgets/optimization_forms.h"

#include <QCheckBox>
#include <QComboBox>
#include <QLabel>
#include <QLineEdit>
#include <QSpinBox>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>
#include <QtTest>

using namespace roombots;
using widgets::LocalRunForm;
using widgets::ObjectiveView;
using widgets::ServerForm;

class TestOptimizationForms : public QObject {
    Q_OBJECT
private Q_SLOTS:
    // the fields as a session's settings; the file's own algorithm keeps its settings
    void localFormGivesTheSessionSettings() {
        LocalRunForm form;
        model::OptimizerSpec spec;
        spec.algorithm = QStringLiteral("pso");
        spec.iterations = 12;
        spec.seed = 9;
        spec.settings = {{QStringLiteral("swarm_size"), QStringLiteral("7")}};
        form.setSpec(spec);
        sim::SessionSettings s = form.newRun();
        QCOMPARE(s.algorithm, QStringLiteral("pso"));
        QCOMPARE(s.iterations, 12);
        QCOMPARE(s.seed, quint64(9));
        QCOMPARE(s.settings.value(QStringLiteral("swarm_size")), QStringLiteral("7"));
        QVERIFY(!s.settings.contains(QStringLiteral("max_iterations")));
        QVERIFY(s.resumePath.isEmpty());
        // another algorithm: its defaults, none of the file's
        form.algorithmBox()->setCurrentText(QStringLiteral("cmaes"));
        s = form.newRun();
        QCOMPARE(s.algorithm, QStringLiteral("cmaes"));
        QVERIFY(!s.settings.contains(QStringLiteral("swarm_size")));
        QVERIFY(!form.setSetting(QStringLiteral("swarm_size"), QStringLiteral("3")));
        // resuming: the checkpoint shown, written on
        form.checkpointEdit()->setText(QStringLiteral(" run.ckpt "));
        const sim::SessionSettings r = form.resumedRun();
        QCOMPARE(r.resumePath, QStringLiteral("run.ckpt"));
        QCOMPARE(r.checkpointPath, QStringLiteral("run.ckpt"));
        form.setRunning(true);
        QVERIFY(!form.algorithmBox()->isEnabled());
        QVERIFY(!form.settingsTable()->isEnabled());
        QVERIFY(!form.iterationsBox()->isEnabled());
        QVERIFY(!form.threadsBox()->isEnabled());
        QVERIFY(!form.seedBox()->isEnabled());
        QVERIFY(!form.checkpointEdit()->isEnabled());
        form.setRunning(false);
        QVERIFY(form.iterationsBox()->isEnabled() && form.algorithmBox()->isEnabled());
    }

    // the server and its secret as typed, or what is wrong with them
    void serverFormReadsTheTarget() {
        // (no token file of this user: none is read)
        QTemporaryDir home;
        qputenv("ROOMBOTS_TOKEN_FILE", QFile::encodeName(home.filePath(QStringLiteral("none"))));
        ServerForm form;
        QString host, error;
        quint16 port = 0;
        QByteArray secret;
        form.serverEdit()->setText(QStringLiteral("[::1]:7500"));
        QVERIFY(form.target(&host, &port, &secret, &error));
        QCOMPARE(host, QStringLiteral("::1"));
        QCOMPARE(port, quint16(7500));
        QVERIFY(secret.isEmpty());
        form.serverEdit()->setText(QStringLiteral("host only"));
        QVERIFY(!form.target(&host, &port, &secret, &error));
        QVERIFY(error.contains(QStringLiteral("HOST:PORT")));
        form.serverEdit()->setText(QStringLiteral("127.0.0.1:7447"));
        // a token file that is not there; then the token itself
        form.tokenEdit()->setText(QStringLiteral("/nonexistent/token"));
        QVERIFY(!form.target(&host, &port, &secret, &error));
        QVERIFY(error.contains(QStringLiteral("/nonexistent/token")));
        form.tokenKindBox()->setCurrentIndex(1);
        QCOMPARE(form.tokenEdit()->echoMode(), QLineEdit::Password);
        form.tokenEdit()->setText(QStringLiteral("lab secret"));
        QVERIFY(form.target(&host, &port, &secret, &error));
        QCOMPARE(secret, QByteArray("lab secret"));
        // contributing: only when checked
        QCOMPARE(form.contributedThreads(), 0);
        form.contributeThreadsBox()->setValue(3);
        form.contributeBox()->setChecked(true);
        QCOMPARE(form.contributedThreads(), 3);
        form.setConnected(true, true);
        QVERIFY(!form.serverEdit()->isEnabled());
        QVERIFY(!form.contributeThreadsBox()->isEnabled());
    }

    // the contribution's state in words, with the jobs evaluated here
    void serverFormShowsTheContribution() {
        ServerForm form;
        sim::Contribution c;
        form.showContribution(c);
        QVERIFY(form.contributionLabel()->text().startsWith(QStringLiteral("Contribute:")));
        c.threads = 2;
        c.state = sim::ContributionState::Retrying;
        c.reason = QStringLiteral("connection refused");
        c.retryMs = 1500;
        c.jobs = 1;
        form.showContribution(c);
        QCOMPARE(form.contributionLabel()->text(),
                 QStringLiteral("Contributing 2 threads: connection refused; retrying in 1.5 s "
                                "\u2014 this studio evaluated 1 job."));
        c.state = sim::ContributionState::Ended;
        c.jobs = 20;
        form.showContribution(c);
        QVERIFY(form.contributionLabel()->text().contains(QStringLiteral("until the end")));
        QVERIFY(form.contributionLabel()->text().contains(QStringLiteral("20 jobs")));
    }

    // the results view: a point per row, round ticks, the last row's best point by name
    void resultsViewDrawsTheRows() {
        ObjectiveView view;
        std::vector<optim::LogRow> rows;
        for (int i = 1; i <= 7; ++i) {
            optim::LogRow r;
            r.iteration = i;
            r.evaluations = 5 * i;
            r.best = 0.5 / i;
            r.mean = i == 3 ? std::nan("") : 0.8 / i;
            r.bestX = Eigen::VectorXd::Constant(2, i);
            rows.push_back(r);
        }
        view.showRows(rows, {QStringLiteral("amplitude"), QStringLiteral("phase")});
        QCOMPARE(view.bestSeries()->count(), 7);
        QCOMPARE(view.meanSeries()->count(), 6);  // (no mean where every evaluation failed)
        QCOMPARE(view.bestTable()->rowCount(), 2);
        QCOMPARE(view.bestTable()->item(1, 0)->text(), QStringLiteral("phase"));
        QCOMPARE(view.bestTable()->item(1, 1)->text(), QStringLiteral("7"));
        // the axes hold every point, with round ends
        auto* y = qobject_cast<QtCharts::QValueAxis*>(view.bestSeries()->attachedAxes().value(1));
        auto* x = qobject_cast<QtCharts::QValueAxis*>(view.bestSeries()->attachedAxes().value(0));
        QVERIFY(x && y);
        QVERIFY(y->min() <= 0.5 / 7 && y->max() >= 0.8);
        QCOMPARE(x->min(), 1.0);
        QVERIFY(x->max() >= 7);
        QCOMPARE(x->labelFormat(), QStringLiteral("%.0f"));
        view.clear();
        QCOMPARE(view.bestSeries()->count(), 0);
        QCOMPARE(view.bestTable()->rowCount(), 0);
    }
};

QTEST_MAIN(TestOptimizationForms)
#include "test_optimization_forms.moc"
