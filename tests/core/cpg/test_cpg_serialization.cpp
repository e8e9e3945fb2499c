// Serialization of State, Link and Param: round trips, rejection of truncated and garbled data,
// and the report's purpose: a network split in two parts that exchange serialized States every
// step follows the trajectory of the whole network.
#include "core/cpg/serialization.h"

#include "core/cpg/network.h"
#include "core/util/error.h"
#include "cpg_test_util.h"

#include <QDataStream>
#include <QtTest>
#include <cstring>
#include <functional>

using namespace cpgtest;
using roombots::Error;

namespace {

const QString kPhase = QStringLiteral("phase");

std::vector<State> sampleStates() {
    return {{0, 1.25, {0.1, -2.5, 3e-300, 1e300, -0.0}}, {6, 1.25, {1, 2, 3, 4, 5}}, {3, 0, {}}};
}

// true when reading `bytes` throws an Error (and nothing else)
bool rejected(const std::function<void()>& read) {
    try {
        read();
    } catch (const Error&) {
        return true;
    }
    return false;
}

// the bytes with a QDataStream-written value at `offset` replaced
template <typename T>
QByteArray patched(QByteArray bytes, int offset, T value) {
    QByteArray v;
    QDataStream out(&v, QIODevice::WriteOnly);
    out.setByteOrder(QDataStream::BigEndian);
    out.setFloatingPointPrecision(QDataStream::DoublePrecision);
    out << value;
    bytes.replace(offset, v.size(), v);
    return bytes;
}

// runs the whole network and the two parts for `steps` steps and compares every state bit for
// bit; `feedback` feeds the same measured angles to both
void compareSplit(const NetworkSpec& spec, const QStringList& partA, int steps, bool feedback) {
    const NetworkSettings settings{Coupling::StartOfStep};
    Network whole(spec, settings), a(spec, settings), b(spec, settings);
    std::vector<int> inA, inB;
    for (int i = 0; i < whole.neuronCount(); ++i)
        (partA.contains(whole.neuron(i).id) ? inA : inB).push_back(i);
    a.setLocalNeurons(inA);
    b.setLocalNeurons(inB);
    const QString model = spec.model;
    const double dt = 0.01;
    for (int k = 0; k < steps; ++k) {
        if (feedback) {
            // a servo lagging 50 ms behind, the same for every part
            std::vector<double> measured(size_t(whole.neuronCount()));
            for (int i = 0; i < whole.neuronCount(); ++i)
                measured[size_t(i)] = 0.8 * whole.servoTarget(i);
            whole.setMeasuredServoAngles(measured);
            a.setMeasuredServoAngles(measured);
            b.setMeasuredServoAngles(measured);
        }
        whole.step(dt);
        a.step(dt);
        b.step(dt);
        // exchange: each part sends its local states as bytes
        const QByteArray fromA = serializeStates(model, a.localStates());
        const QByteArray fromB = serializeStates(model, b.localStates());
        b.setStates(deserializeStates(fromA, model));
        a.setStates(deserializeStates(fromB, model));
        for (int i = 0; i < whole.neuronCount(); ++i) {
            const std::vector<double> expected = whole.state(i).values;
            const std::vector<double> got = (a.isLocal(i) ? a : b).state(i).values;
            QVERIFY(std::memcmp(expected.data(), got.data(), expected.size() * sizeof(double)) ==
                    0);
            QCOMPARE(a.state(i).values, expected);  // after the exchange, both parts agree
            QCOMPARE(b.state(i).values, expected);
            QCOMPARE(a.servoTarget(i), whole.servoTarget(i));
        }
    }
}

}  // namespace

class TestCpgSerialization : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void roundTrip() {
        const std::vector<State> states = sampleStates();
        QCOMPARE(deserializeStates(serializeStates(kPhase, states), kPhase), states);
        const std::vector<Link> links = {{0, 1, {1.5, -0.25}}, {4, 2, {0.0, 3.0}}};
        QCOMPARE(deserializeLinks(serializeLinks(kPhase, links), kPhase), links);
        const std::vector<Param> ps = {{2, {6.28, 0.5, 0.1, 20, 20, 0, 1, -1}}};
        QCOMPARE(deserializeParams(serializeParams(kPhase, ps), kPhase), ps);
        QVERIFY(deserializeStates(serializeStates(kPhase, {}), kPhase).empty());
        // a real network's data, into a second network: same trajectory
        const NetworkSpec spec = quadrupedSpec(false);
        Network source(spec), copy(spec);
        source.setParam(2, QStringLiteral("amplitude"), 44.0);
        Link l = source.neuron(4).links[0];
        l.values[1] = 1.0;
        source.setLink(l);
        for (int k = 0; k < 50; ++k)
            source.step(0.01);
        for (const Param& p : deserializeParams(serializeParams(kPhase, source.params()), kPhase))
            copy.setParam(p);
        for (const Link& x : deserializeLinks(serializeLinks(kPhase, source.links()), kPhase))
            copy.setLink(x);
        copy.setStates(deserializeStates(serializeStates(kPhase, source.states()), kPhase));
        for (int k = 0; k < 100; ++k) {
            source.step(0.01);
            copy.step(0.01);
        }
        QCOMPARE(copy.states().front().values, source.states().front().values);
        QCOMPARE(copy.outputs(), source.outputs());
    }

    // every strict prefix of valid data is rejected with an Error
    void truncatedRejected() {
        const QByteArray s = serializeStates(kPhase, sampleStates());
        const QByteArray l = serializeLinks(kPhase, {{0, 1, {1.5, -0.25}}});
        const QByteArray p = serializeParams(kPhase, {{2, {1, 2, 3}}});
        for (int n = 0; n < s.size(); ++n)
            QVERIFY2(rejected([&] { deserializeStates(s.left(n), kPhase); }),
                     qPrintable(QString::number(n)));
        for (int n = 0; n < l.size(); ++n)
            QVERIFY(rejected([&] { deserializeLinks(l.left(n), kPhase); }));
        for (int n = 0; n < p.size(); ++n)
            QVERIFY(rejected([&] { deserializeParams(p.left(n), kPhase); }));
    }

    void garbledRejected() {
        const QByteArray good = serializeStates(kPhase, sampleStates());
        auto bad = [&](const QByteArray& bytes, const char* expected) {
            try {
                deserializeStates(bytes, kPhase);
            } catch (const Error& e) {
                return e.message().contains(QLatin1String(expected));
            }
            return false;
        };
        // header: magic 0, version 4, kind 6, model name 7 (length) + 8..12, count 13
        QVERIFY(bad(patched(good, 0, quint32(0x12345678)), "magic"));
        QVERIFY(bad(patched(good, 4, quint16(2)), "version 2"));
        QVERIFY(bad(patched(good, 4, quint16(0)), "version 0"));
        QVERIFY(bad(patched(good, 6, quint8(2)), "kind"));
        QVERIFY(bad(patched(good, 13, quint32(0xffffffff)), "truncated"));
        QVERIFY(bad(good + QByteArray(1, '\0'), "unexpected bytes"));
        // first state: neuron 17, time 21, count 29, values 30..
        QVERIFY(bad(patched(good, 17, qint32(-4)), "negative"));
        QVERIFY(bad(patched(good, 21, std::numeric_limits<double>::quiet_NaN()), "finite"));
        QVERIFY(bad(patched(good, 30, std::numeric_limits<double>::infinity()), "finite"));
        QVERIFY(bad(patched(good, 29, quint8(200)), "truncated"));
        // another kind or another model
        QVERIFY(rejected([&] { deserializeLinks(good, kPhase); }));
        QVERIFY(rejected([&] { deserializeStates(good, QStringLiteral("hopf")); }));
        QVERIFY(rejected([&] { deserializeStates(QByteArray("garbage"), kPhase); }));
    }

    // random corruption never crashes: either an Error or data that parses
    void randomCorruptionIsSafe() {
        const QByteArray good = serializeLinks(kPhase, {{0, 1, {1.5, -0.25}}, {2, 3, {4, 5}}});
        std::mt19937 rng(1);
        std::uniform_int_distribution<int> pos(0, good.size() - 1), byte(0, 255);
        int errors = 0;
        for (int trial = 0; trial < 2000; ++trial) {
            QByteArray bytes = good;
            const int flips = 1 + trial % 4;
            for (int f = 0; f < flips; ++f)
                bytes[pos(rng)] = char(byte(rng));
            errors += rejected([&] { deserializeLinks(bytes, kPhase); });
        }
        QVERIFY(errors > 1000);
    }

    void splitNetwork_data() {
        QTest::addColumn<bool>("hopf");
        QTest::addColumn<bool>("feedback");
        QTest::newRow("phase") << false << false;
        QTest::newRow("phase with feedback") << false << true;
        QTest::newRow("hopf") << true << false;
        QTest::newRow("hopf with feedback") << true << true;
    }

    // two parts (front legs + front hip; the rest) exchanging serialized States once per step
    // follow the whole network bit for bit (both in Coupling::StartOfStep)
    void splitNetwork() {
        QFETCH(bool, hopf);
        QFETCH(bool, feedback);
        NetworkSpec spec = quadrupedSpec(hopf);
        if (feedback)
            spec.globals[QStringLiteral("feedback_gain")].value = 5.0;
        compareSplit(spec, {"leg_lf.j1", "leg_rf.j1", "hip_front.j0"}, 1500, feedback);
    }
};

QTEST_GUILESS_MAIN(TestCpgSerialization)
#include "test_cpg_serialization.moc"
