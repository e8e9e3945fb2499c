// Test functions: value 0 at the shifted optimum, positive elsewhere, and the optimum global.
#include "core/optim/test_functions.h"
#include "core/util/error.h"

#include <QtTest>

using namespace roombots::optim;

class TestTestFunctions : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void zeroAtTheShiftedOptimum() {
        for (const QString& name : testFunctionNames()) {
            for (int d : {1, 2, 10, 30}) {
                if (d == 1 && name == QLatin1String("rosenbrock"))
                    continue;
                const TestFunction f = TestFunction::byName(name, d);
                QCOMPARE(f.optimum().size(), Eigen::Index(d));
                QVERIFY(f.optimum().cwiseAbs().maxCoeff() <= 4.0);
                QVERIFY2(f.value(f.optimum()) < 1e-9, qPrintable(name));
                // a step away from the optimum costs something
                Eigen::VectorXd x = f.optimum();
                x[0] += 0.01;
                QVERIFY2(f.value(x) > 0.0, qPrintable(name));
            }
        }
    }

    void shiftDependsOnDimensionAndInstanceOnly() {
        const TestFunction a(TestFunctionKind::Sphere, 10);
        const TestFunction b(TestFunctionKind::Rastrigin, 10);
        const TestFunction c(TestFunctionKind::Sphere, 10, 2);
        QCOMPARE(a.optimum(), b.optimum());
        QVERIFY(a.optimum() != c.optimum());
        // not at the centre of the domain
        QVERIFY(a.optimum().norm() > 1.0);
    }

    void knownValues() {
        // at x_opt + 1 in every coordinate
        const int d = 10;
        const TestFunction sphere(TestFunctionKind::Sphere, d);
        const Eigen::VectorXd x = sphere.optimum().array() + 1.0;
        QCOMPARE(sphere.value(x), 10.0);
        const TestFunction rastrigin(TestFunctionKind::Rastrigin, d);
        QVERIFY(std::abs(rastrigin.value(x) - 10.0) < 1e-9);  // cos(2 pi) = 1
        const TestFunction ellipsoid(TestFunctionKind::Ellipsoid, d);
        double expected = 0;
        for (int i = 0; i < d; ++i)
            expected += std::pow(10.0, 6.0 * i / (d - 1));
        QVERIFY(std::abs(ellipsoid.value(x) - expected) < 1e-6 * expected);
    }

    void schwefelOptimumIsGlobal() {
        // the function is a sum over coordinates: scan one coordinate over the whole domain
        const TestFunction f(TestFunctionKind::Schwefel, 1);
        Eigen::VectorXd x(1);
        for (int i = 0; i <= 200000; ++i) {
            x[0] = -5.0 + 10.0 * i / 200000.0;
            QVERIFY2(f.value(x) >= -1e-9, qPrintable(QString::number(x[0])));
        }
        x[0] = f.optimum()[0] + 0.5;  // the nearest other basins are much worse
        QVERIFY(f.value(x) > 1.0);
    }

    void badArgumentsAreRejected() {
        QVERIFY_EXCEPTION_THROWN(TestFunction::byName(QStringLiteral("banana"), 2),
                                 roombots::Error);
        QVERIFY_EXCEPTION_THROWN(TestFunction(TestFunctionKind::Sphere, 0), roombots::Error);
        QVERIFY_EXCEPTION_THROWN(TestFunction(TestFunctionKind::Rosenbrock, 1), roombots::Error);
        QVERIFY(testFunctionHelp().contains(QStringLiteral("rosenbrock")));
    }
};

QTEST_GUILESS_MAIN(TestTestFunctions)
#include "test_test_functions.moc"
