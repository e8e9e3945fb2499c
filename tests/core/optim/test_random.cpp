// Random: the standard mt19937_64 sequence, portable distributions, state round trip.
#include "core/optim/random.h"

#include <QtTest>
#include <cmath>

using roombots::optim::Random;

class TestRandom : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void followsTheStandardSequence() {
        // the C++ standard fixes the 10000th output of mt19937_64 seeded with 5489
        Random r(5489);
        quint64 v = 0;
        for (int i = 0; i < 10000; ++i)
            v = r.next();
        QCOMPARE(v, Q_UINT64_C(9981545732273789042));
    }

    void uniformStaysInTheUnitInterval() {
        Random r(1);
        double sum = 0;
        for (int i = 0; i < 100000; ++i) {
            const double u = r.uniform();
            QVERIFY(u >= 0.0 && u < 1.0);
            sum += u;
        }
        QVERIFY(std::abs(sum / 100000 - 0.5) < 0.01);
    }

    void belowIsUnbiased() {
        Random r(2);
        int counts[3] = {0, 0, 0};
        for (int i = 0; i < 30000; ++i) {
            const quint64 k = r.below(3);
            QVERIFY(k < 3);
            ++counts[k];
        }
        for (int c : counts)
            QVERIFY(std::abs(c - 10000) < 400);
    }

    void normalHasUnitVariance() {
        Random r(3);
        double sum = 0, squares = 0;
        const int n = 200000;
        for (int i = 0; i < n; ++i) {
            const double z = r.normal();
            sum += z;
            squares += z * z;
        }
        QVERIFY(std::abs(sum / n) < 0.01);
        QVERIFY(std::abs(squares / n - 1.0) < 0.02);
    }

    void sameSeedSameNumbers() {
        Random a(42), b(42), c(43);
        for (int i = 0; i < 100; ++i)
            QCOMPARE(a.normal(), b.normal());
        QVERIFY(a.next() != c.next());
    }

    void saveAndLoadContinueTheSequence() {
        // an odd number of normals leaves a cached variate, which must be saved too
        Random a(7);
        for (int i = 0; i < 11; ++i)
            a.normal();
        QByteArray bytes;
        {
            QDataStream out(&bytes, QIODevice::WriteOnly);
            a.save(out);
        }
        Random b(999);
        QDataStream in(bytes);
        b.load(in);
        QCOMPARE(in.status(), QDataStream::Ok);
        QVERIFY(a == b);
        for (int i = 0; i < 50; ++i)
            QCOMPARE(a.normal(), b.normal());
    }

    void corruptStateIsRejected() {
        QByteArray bytes;
        {
            QDataStream out(&bytes, QIODevice::WriteOnly);
            out << QByteArray("not an engine state") << false << 0.0;
        }
        Random r(1);
        const Random before = r;
        QDataStream in(bytes);
        r.load(in);
        QVERIFY(in.status() != QDataStream::Ok);
        QVERIFY(r == before);
    }
};

QTEST_GUILESS_MAIN(TestRandom)
#include "test_random.moc"
