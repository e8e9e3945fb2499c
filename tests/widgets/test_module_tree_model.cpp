// ModuleTreeModel mirrors the design's tree and passes Qt's model consistency checks.
#include "core/model/config_xml.h"
#include "widgets/module_tree_model.h"

#include <QAbstractItemModelTester>
#include <QSignalSpy>
#include <QtTest>

using namespace roombots;

class TestModuleTreeModel : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void mirrorsTheQuadruped() {
        const auto r = model::readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml"));
        QVERIFY(r.config);
        widgets::ModuleTreeModel m;
        QAbstractItemModelTester tester(&m, QAbstractItemModelTester::FailureReportingMode::QtTest);
        m.setDesign(r.config->design);
        QCOMPARE(m.rowCount(), 1);
        const QModelIndex root = m.index(0, 0);
        QCOMPARE(m.data(root).toString(), QStringLiteral("body"));
        QCOMPARE(m.rowCount(root), 4);
        const QModelIndex leg = m.index(2, widgets::ModuleTreeModel::ConnectionColumn, root);
        QCOMPARE(m.data(leg).toString(), QStringLiteral("B-y <> A-y, 270\u00b0"));
        QCOMPARE(m.parent(leg), root);
        QCOMPARE(m.moduleId(m.indexOfModule(QStringLiteral("leg_d"))), QStringLiteral("leg_d"));
        QVERIFY(!m.indexOfModule(QStringLiteral("nobody")).isValid());
    }

    void followsEdits() {
        widgets::ModuleTreeModel m;
        QAbstractItemModelTester tester(&m, QAbstractItemModelTester::FailureReportingMode::QtTest);
        model::RobotDesign d(QStringLiteral("a"));
        QVERIFY(d.addModule(QStringLiteral("a"), model::Face::BpX, QStringLiteral("b"),
                            model::Face::AmX, 0)
                    .ok());
        QVERIFY(d.addModule(QStringLiteral("b"), model::Face::BpX, QStringLiteral("c"),
                            model::Face::AmX, 1)
                    .ok());
        QSignalSpy reset(&m, &QAbstractItemModel::modelReset);
        m.setDesign(d);
        QCOMPARE(reset.count(), 1);
        const QModelIndex c = m.indexOfModule(QStringLiteral("c"));
        QCOMPARE(m.parent(m.parent(c)), m.index(0, 0));
        QVERIFY(d.removeModule(QStringLiteral("b")).ok());
        m.setDesign(d);
        QCOMPARE(m.rowCount(m.index(0, 0)), 0);
    }
};

QTEST_MAIN(TestModuleTreeModel)
#include "test_module_tree_model.moc"
