// CPG edits of a design: neurons and links added and removed, parameters set open and shared,
// the model switched, gait templates; what they refuse and why, and that every result is
// saved and read back unchanged.
#include "core/cpg/model_registry.h"
#include "core/model/config.h"
#include "core/model/config_xml.h"
#include "core/model/cpg_edit.h"
#include "core/model/parameters.h"

#include <QTemporaryDir>
#include <QtTest>

using namespace roombots;
using namespace roombots::model;

namespace {

RobotConfig quadruped() {
    const auto r = readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml"));
    return r.config ? *r.config : RobotConfig();
}

const cpg::NeuronSpec* neuron(const RobotDesign& d, const QString& id) {
    for (const cpg::NeuronSpec& n : d.network().neurons)
        if (n.id == id)
            return &n;
    return nullptr;
}

const cpg::LinkSpec* link(const RobotDesign& d, const QString& child, const QString& from) {
    if (const cpg::NeuronSpec* n = neuron(d, child))
        for (const cpg::LinkSpec& l : n->links)
            if (l.from == from)
                return &l;
    return nullptr;
}

cpg::ParamSpec fixed(double value) {
    cpg::ParamSpec p;
    p.value = value;
    return p;
}

cpg::ParamSpec open(double value, double min, double max, const QString& share = QString()) {
    cpg::ParamSpec p;
    p.value = value;
    p.open = true;
    p.min = min;
    p.max = max;
    p.share = share;
    return p;
}

// the design written to a file and read back
RobotDesign savedAndRead(const RobotConfig& base, const RobotDesign& d) {
    QTemporaryDir dir;
    RobotConfig c = base;
    c.design = d;
    const QString path = dir.filePath(QStringLiteral("edited.xml"));
    QString why;
    if (!saveConfigFile(c, path, &why))
        qWarning("%s", qPrintable(why));
    const auto r = readConfigFile(path);
    if (!r.config)
        qWarning("%s", qPrintable(r.errorText()));
    return r.config ? r.config->design : RobotDesign();
}

// a refused edit: the reason contains `what` and the design is unchanged
void expectRefused(const EditResult& r, const RobotDesign& d, const RobotDesign& before,
                   const char* what) {
    QVERIFY2(!r.ok(), what);
    QVERIFY2(r.reason().contains(QLatin1String(what)), qPrintable(r.reason()));
    QVERIFY(d == before);
}

}  // namespace

class TestCpgEdit : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void neuronIds() {
        const RobotConfig c = quadruped();
        QCOMPARE(newNeuronId(c.design, QStringLiteral("leg_a"), 1), QStringLiteral("leg_a.j1"));
        // taken by a neuron: a suffix
        QCOMPARE(newNeuronId(c.design, QStringLiteral("leg_a"), 0), QStringLiteral("leg_a.j0_2"));
        QCOMPARE(neuronOnJoint(c.design.network(), QStringLiteral("body"), 1)->id,
                 QStringLiteral("thorax"));
        QCOMPARE(neuronOnJoint(c.design.network(), QStringLiteral("leg_a"), 2), nullptr);
    }

    void addAndRemoveNeurons() {
        const RobotConfig c = quadruped();
        RobotDesign d = c.design;
        const QString id = newNeuronId(d, QStringLiteral("body"), 2);
        const EditResult r = addNeuron(d, QStringLiteral("leg_b.j2"), QStringLiteral("leg_b"), 2);
        QVERIFY2(r.ok(), qPrintable(r.reason()));
        const cpg::NeuronSpec* n = neuron(d, QStringLiteral("leg_b.j2"));
        QVERIFY(n);
        // the network's frequency, at rest, keeping the joint where it is
        QCOMPARE(n->params.at(QStringLiteral("frequency")).value, 0.25);
        QCOMPARE(n->params.at(QStringLiteral("amplitude")).value, 0.0);
        QCOMPARE(n->servoOffset, 0.0);
        // in file order: after the other neuron of its module
        const auto& ns = d.network().neurons;
        const auto pos = std::find_if(ns.begin(), ns.end(), [](const cpg::NeuronSpec& x) {
            return x.id == QLatin1String("leg_b.j2");
        });
        QCOMPARE((pos - 1)->id, QStringLiteral("leg_b.j0"));
        QCOMPARE(savedAndRead(c, d), d);

        // a neuron on a body joint takes its position as servo offset
        RobotDesign e = c.design;
        QVERIFY(removeNeuron(e, QStringLiteral("hip_b")).ok());
        QVERIFY(!neuron(e, QStringLiteral("hip_b")));
        // the links from it went with it
        QVERIFY(!link(e, QStringLiteral("leg_c.j0"), QStringLiteral("hip_b")));
        QVERIFY(addNeuron(e, id, QStringLiteral("body"), 2).ok());
        QCOMPARE(neuron(e, id)->servoOffset, -60.0);
        QCOMPARE(savedAndRead(c, e), e);

        // refused: a driven joint, unknown module or neuron, bad joint, an id in use
        const RobotDesign before = d;
        expectRefused(addNeuron(d, QStringLiteral("x"), QStringLiteral("body"), 1), d, before,
                      "already driven by neuron 'thorax'");
        expectRefused(addNeuron(d, QStringLiteral("x"), QStringLiteral("nope"), 1), d, before,
                      "no module 'nope'");
        expectRefused(addNeuron(d, QStringLiteral("x"), QStringLiteral("leg_a"), 3), d, before,
                      "0, 1 or 2");
        expectRefused(addNeuron(d, QStringLiteral("leg_c"), QStringLiteral("leg_a"), 1), d, before,
                      "already used");
        expectRefused(removeNeuron(d, QStringLiteral("nope")), d, before, "no neuron 'nope'");
    }

    void addAndRemoveLinks() {
        const RobotConfig c = quadruped();
        RobotDesign d = c.design;
        // (two neurons with no link between them: the legs are linked to each other)
        const QString a = QStringLiteral("leg_a.j0"), b = QStringLiteral("thorax");
        QVERIFY(addLink(d, b, a).ok());
        const cpg::LinkSpec* l = link(d, b, a);
        QVERIFY(l);
        QCOMPARE(l->params.at(QStringLiteral("weight")).value, 1.0);
        QCOMPARE(l->params.at(QStringLiteral("phase_bias")).value, 0.0);
        QCOMPARE(savedAndRead(c, d), d);

        const RobotDesign before = d;
        expectRefused(addLink(d, b, a), d, before, "already a link");
        expectRefused(addLink(d, a, a), d, before, "itself");
        expectRefused(addLink(d, a, QStringLiteral("nope")), d, before, "no neuron 'nope'");
        expectRefused(removeLink(d, a, b), d, before, "no link");
        QVERIFY(removeLink(d, b, a).ok());
        QCOMPARE(d, c.design);
    }

    void parametersOpenAndShared() {
        const RobotConfig c = quadruped();
        RobotDesign d = c.design;
        const int dimensions = static_cast<int>(openParameters(d).size());
        // the frequency of two legs open in one group
        const QString f = QStringLiteral("frequency");
        QVERIFY(setNeuronParam(d, QStringLiteral("leg_a.j0"), f, open(0.25, 0.1, 1, f)).ok());
        QVERIFY(setNeuronParam(d, QStringLiteral("leg_b.j0"), f, open(0.3, 0.1, 1, f)).ok());
        QCOMPARE(static_cast<int>(openParameters(d).size()), dimensions + 1);
        // one dimension, one value: the group takes the value and bounds set on any member
        QCOMPARE(neuron(d, QStringLiteral("leg_a.j0"))->params.at(f), open(0.3, 0.1, 1, f));
        QVERIFY(setNeuronParam(d, QStringLiteral("leg_b.j0"), f, open(0.35, 0.28, 0.5, f)).ok());
        QCOMPARE(neuron(d, QStringLiteral("leg_a.j0"))->params.at(f), open(0.35, 0.28, 0.5, f));
        QCOMPARE(savedAndRead(c, d), d);

        // closing drops the bounds and the group
        cpg::ParamSpec closed = open(0.4, 0.1, 1, f);
        closed.open = false;
        QVERIFY(setNeuronParam(d, QStringLiteral("leg_b.j0"), f, closed).ok());
        QCOMPARE(neuron(d, QStringLiteral("leg_b.j0"))->params.at(f), fixed(0.4));

        // a link parameter
        const QString bias = QStringLiteral("phase_bias");
        QVERIFY(setLinkParam(d, QStringLiteral("leg_a.j0"), QStringLiteral("hip_a"), bias,
                             open(45, -90, 90, QStringLiteral("leg_bias")))
                    .ok());
        QCOMPARE(savedAndRead(c, d), d);

        // refused: bad bounds, a value outside them, values or names the model refuses
        const RobotDesign before = d;
        const QString leg = QStringLiteral("leg_a.j0");
        expectRefused(setNeuronParam(d, leg, f, open(0.2, 1, 0.1)), d, before, "min below max");
        expectRefused(setNeuronParam(d, leg, f, open(2, 0.1, 1)), d, before, "outside");
        expectRefused(setNeuronParam(d, leg, QStringLiteral("amplitude"), fixed(-5)), d, before,
                      "amplitude");
        expectRefused(setNeuronParam(d, leg, QStringLiteral("k"), fixed(1)), d, before,
                      "no neuron parameter 'k'");
        expectRefused(setNeuronParam(d, leg, QStringLiteral("leg"), open(1, 0, 3)), d, before,
                      "whole number");
        expectRefused(setLinkParam(d, leg, QStringLiteral("thorax"), bias, fixed(1)), d, before,
                      "no such link");
    }

    void servoSignAndOffset() {
        const RobotConfig c = quadruped();
        RobotDesign d = c.design;
        const QString leg = QStringLiteral("leg_a.j0");
        QVERIFY(setNeuronServo(d, leg, -1, 15).ok());
        QCOMPARE(neuron(d, leg)->sign, -1.0);
        QCOMPARE(neuron(d, leg)->servoOffset, 15.0);
        QCOMPARE(savedAndRead(c, d), d);

        const RobotDesign before = d;
        expectRefused(setNeuronServo(d, leg, 0.5, 0), d, before, "1 or -1");
        expectRefused(setNeuronServo(d, leg, 1, qQNaN()), d, before, "servo offset");
        expectRefused(setNeuronServo(d, QStringLiteral("nope"), 1, 0), d, before, "no neuron");
    }

    void switchModels() {
        const RobotConfig c = quadruped();
        RobotDesign d = c.design;
        QVERIFY(setCpgModel(d, QStringLiteral("hopf")).ok());
        QCOMPARE(d.network().model, QStringLiteral("hopf"));
        const cpg::NeuronSpec* hip = neuron(d, QStringLiteral("hip_a"));
        QCOMPARE(hip->params.at(QStringLiteral("stance_frequency")).value, 0.25);
        QCOMPARE(hip->params.at(QStringLiteral("swing_frequency")).value, 0.25);
        QVERIFY(!hip->params.count(QStringLiteral("frequency")));
        // the amplitude keeps its open flag and share group
        QCOMPARE(hip->params.at(QStringLiteral("amplitude")).share,
                 QStringLiteral("hip_amplitude"));
        const cpg::LinkSpec* l = link(d, QStringLiteral("hip_a"), QStringLiteral("thorax"));
        QCOMPARE(l->params.size(), size_t(1));
        QCOMPARE(l->params.at(QStringLiteral("k")).value, 1.0);
        QCOMPARE(savedAndRead(c, d), d);

        // and back: one frequency of the same period
        QVERIFY(setNeuronParam(d, QStringLiteral("hip_a"), QStringLiteral("swing_frequency"),
                               fixed(0.75))
                    .ok());
        QVERIFY(setCpgModel(d, QStringLiteral("phase")).ok());
        QCOMPARE(neuron(d, QStringLiteral("hip_a"))->params.at(QStringLiteral("frequency")).value,
                 0.375);
        QCOMPARE(savedAndRead(c, d), d);

        const RobotDesign before = d;
        expectRefused(setCpgModel(d, QStringLiteral("nope")), d, before, "unknown CPG model");
        QVERIFY(setCpgModel(d, QStringLiteral("phase")).ok());
        QCOMPARE(d, before);
    }

    void gaitTemplates() {
        const RobotConfig c = quadruped();
        RobotDesign d = c.design;
        // the shipped quadruped's legs carry their places; without them the template has
        // nothing to couple
        cpg::NetworkSpec withoutLegs = d.network();
        for (cpg::NeuronSpec& n : withoutLegs.neurons)
            n.params.erase(QStringLiteral("leg"));
        QVERIFY(setCpgNetwork(d, withoutLegs).ok());
        const RobotDesign before = d;
        expectRefused(setCpgGait(d, QStringLiteral("trot")), d, before, "no neuron is leg 0");
        expectRefused(setCpgGait(d, QStringLiteral("gallop")), d, before, "unknown gait");

        // four legs, with links between them (the file's) that the template replaces
        const QStringList legs{QStringLiteral("leg_a.j0"), QStringLiteral("leg_b.j0"),
                               QStringLiteral("leg_c.j0"), QStringLiteral("leg_d.j0")};
        for (int i = 0; i < 4; ++i)
            QVERIFY(setNeuronParam(d, legs[i], QStringLiteral("leg"), fixed(double(i))).ok());
        QVERIFY(link(d, legs[1], legs[0]));
        QVERIFY(setCpgGait(d, QStringLiteral("trot")).ok());
        QCOMPARE(d.network().gait, QStringLiteral("trot"));
        QVERIFY(!link(d, legs[1], legs[0]));
        // the links from the hips stay
        QVERIFY(link(d, legs[0], QStringLiteral("hip_a")));
        QCOMPARE(savedAndRead(c, d), d);

        // a link between legs is refused while the template couples them
        const RobotDesign trot = d;
        expectRefused(addLink(d, legs[1], legs[0]), d, trot, "gait");
        // the Hopf model takes the template too; no template again
        QVERIFY(setCpgModel(d, QStringLiteral("hopf")).ok());
        QCOMPARE(d.network().gait, QStringLiteral("trot"));
        QVERIFY(setCpgGait(d, QString()).ok());
        QVERIFY(d.network().gait.isEmpty());
        QCOMPARE(savedAndRead(c, d), d);
    }

    void replacedNetworkInFileOrder() {
        const RobotConfig c = quadruped();
        RobotDesign d = c.design;
        cpg::NetworkSpec reversed = d.network();
        std::reverse(reversed.neurons.begin(), reversed.neurons.end());
        QVERIFY(setCpgNetwork(d, reversed).ok());
        // the body's neurons come first again, as in the file
        QCOMPARE(d.network().neurons.front().module, QStringLiteral("body"));
        QCOMPARE(savedAndRead(c, d), d);

        // a network that could not be read back is refused
        cpg::NetworkSpec bad = c.design.network();
        bad.neurons[0].id = QStringLiteral("leg_a");
        const RobotDesign before = d;
        expectRefused(setCpgNetwork(d, bad), d, before, "already used");
    }
};

QTEST_MAIN(TestCpgEdit)
#include "test_cpg_edit.moc"
