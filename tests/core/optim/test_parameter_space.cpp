// ParameterSpace: validation, normalization, targets (shared groups), serialization.
#include "core/optim/parameter_space.h"
#include "core/util/error.h"

#include <QtTest>
#include <limits>

using roombots::Error;
using roombots::optim::Dimension;
using roombots::optim::ParameterSpace;

class TestParameterSpace : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void invalidDimensionsAreRejected_data() {
        QTest::addColumn<QString>("name");
        QTest::addColumn<double>("min");
        QTest::addColumn<double>("max");
        QTest::addColumn<QString>("message");
        const double inf = std::numeric_limits<double>::infinity();
        QTest::newRow("min = max") << "a" << 1.0 << 1.0 << "min (1) must be smaller than max (1)";
        QTest::newRow("min > max") << "a" << 2.0 << 1.0 << "must be smaller";
        QTest::newRow("infinite") << "a" << 0.0 << inf << "finite";
        QTest::newRow("nan") << "a" << std::numeric_limits<double>::quiet_NaN() << 1.0 << "finite";
        QTest::newRow("empty name") << "  " << 0.0 << 1.0 << "name is empty";
        QTest::newRow("duplicate") << "first" << 0.0 << 1.0 << "used twice";
    }

    void invalidDimensionsAreRejected() {
        QFETCH(QString, name);
        QFETCH(double, min);
        QFETCH(double, max);
        QFETCH(QString, message);
        ParameterSpace space;
        space.add({QStringLiteral("first"), 0.0, 1.0, {}});
        try {
            space.add({name, min, max, {}});
            QFAIL("no error");
        } catch (const Error& e) {
            QVERIFY2(e.message().contains(message), qPrintable(e.message()));
        }
        QCOMPARE(space.size(), 1);
    }

    void normalizationRoundTrips() {
        const ParameterSpace space({{QStringLiteral("amplitude"), 0.1, 1.2, {}},
                                    {QStringLiteral("phase"), -3.0, 3.0, {}}});
        const Eigen::Vector2d u(0.25, 1.0);
        const Eigen::VectorXd x = space.toReal(u);
        QCOMPARE(x[0], 0.1 + 0.25 * 1.1);
        QCOMPARE(x[1], 3.0);  // exactly the upper bound
        QVERIFY((space.toNormalized(x) - u).norm() < 1e-15);
        // outside the cube is clamped to the bounds
        const Eigen::VectorXd clamped = space.toReal(Eigen::Vector2d(-1.0, 2.0));
        QCOMPARE(clamped[0], 0.1);
        QCOMPARE(clamped[1], 3.0);
        QCOMPARE(space.lower()[1], -3.0);
        QCOMPARE(space.upper()[0], 1.2);
    }

    void sharedTargets() {
        // one open parameter drives the amplitude of four symmetric legs
        const QStringList legs{"leg_lf.amplitude", "leg_rf.amplitude", "leg_lh.amplitude",
                               "leg_rh.amplitude"};
        const ParameterSpace space({{QStringLiteral("leg_amplitude"), 0.0, 1.0, legs},
                                    {QStringLiteral("offset"), -1, 1, {}}});
        QCOMPARE(space.dimension(1).targets, QStringList{"offset"});
        const auto values = space.targetValues(Eigen::Vector2d(0.5, -0.25));
        QCOMPARE(values.size(), size_t(5));
        QCOMPARE(values[2].first, QStringLiteral("leg_lh.amplitude"));
        QCOMPARE(values[2].second, 0.5);
        QCOMPARE(values[4].second, -0.25);
        QCOMPARE(space.indexOf(QStringLiteral("offset")), 1);
        QCOMPARE(space.indexOf(QStringLiteral("none")), -1);
    }

    void serializationRoundTrips() {
        const ParameterSpace space(
            {{QStringLiteral("a"), -1.0, 2.0, {"t1", "t2"}}, {QStringLiteral("b"), 0.0, 5.0, {}}});
        QByteArray bytes;
        {
            QDataStream out(&bytes, QIODevice::WriteOnly);
            out << space;
        }
        ParameterSpace read;
        QDataStream in(bytes);
        in >> read;
        QCOMPARE(in.status(), QDataStream::Ok);
        QVERIFY(read == space);
        QCOMPARE(ParameterSpace::box(3, -5, 5).names(), (QStringList{"x0", "x1", "x2"}));
    }
};

QTEST_GUILESS_MAIN(TestParameterSpace)
#include "test_parameter_space.moc"
