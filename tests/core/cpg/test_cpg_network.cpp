// Network: building from a spec (units, globals and overrides, servo mapping), rejection of bad
// specs with messages naming the neuron and parameter, the model registry, run-time changes,
// a state or servo target that stops being a number.
#include "core/cpg/network.h"

#include "core/cpg/model_registry.h"
#include "core/cpg/neuron.h"
#include "core/cpg/phase_oscillator.h"
#include "core/model/config_xml.h"
#include "core/model/parameters.h"
#include "core/util/error.h"
#include "cpg_test_util.h"

#include <QDir>
#include <QtTest>
#include <functional>
#include <limits>

using namespace cpgtest;
using roombots::Error;
using P = roombots::cpg::PhaseOscillatorModel;

Q_DECLARE_METATYPE(std::function<void(roombots::cpg::NetworkSpec&)>)

namespace {

using Mutation = std::function<void(NetworkSpec&)>;

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

// two linked neurons on module "m"
NetworkSpec baseSpec() {
    NetworkSpec spec;
    spec.globals = params({{"frequency", 1.0}});
    NeuronSpec a = neuron(QStringLiteral("leg_lf.j0"), params({{"amplitude", 30.0}}),
                          QStringLiteral("leg_lf"), 0);
    NeuronSpec b = neuron(QStringLiteral("leg_lf.j2"), params({{"amplitude", 20.0}}),
                          QStringLiteral("leg_lf"), 2);
    link(b, QStringLiteral("leg_lf.j0"), params({{"weight", 1.0}, {"phase_bias", 45.0}}));
    spec.neurons = {a, b};
    return spec;
}

// a trivial model: d theta / dt = rate, output theta (a "new model without changes elsewhere")
class RampModel final : public Model {
public:
    QString name() const override { return QStringLiteral("ramp_test"); }
    int stateSize() const override { return 1; }
    QStringList stateNames() const override { return {QStringLiteral("theta")}; }
    const std::vector<ParamInfo>& neuronParams() const override {
        static const std::vector<ParamInfo> p = {{QStringLiteral("rate"), 1.0, ParamUnit::Degree,
                                                  -kInf, kInf, false, false, false,
                                                  QStringLiteral("rate [deg/s]")}};
        return p;
    }
    const std::vector<ParamInfo>& linkParams() const override {
        static const std::vector<ParamInfo> p;
        return p;
    }
    void initialState(const double*, int, double* s) const override { s[0] = 0.0; }
    void derivative(const NeuronInput& in, const double*, double* d) const override {
        d[0] = in.param[0];
    }
    double output(const double*, const double* s) const override { return s[0]; }
    void gaitLink(const double*, double, double, double*) const override {}
};

}  // namespace

class TestCpgNetwork : public QObject {
    Q_OBJECT
private Q_SLOTS:
    // degrees and Hz in the spec, radians and rad/s in the network
    void unitsConverted() {
        NetworkSpec spec = baseSpec();
        spec.neurons[0].params =
            params({{"amplitude", 30.0}, {"offset", -12.0}, {"frequency", 2.0}});
        Network net(spec);
        QCOMPARE(net.neuronCount(), 2);
        const Param& p = net.param(0);
        QCOMPARE(p.neuron, 0);
        QVERIFY(qFuzzyCompare(p.values[P::kAmplitude], 30.0 * kPi / 180.0));
        QVERIFY(qFuzzyCompare(p.values[P::kOffset], -12.0 * kPi / 180.0));
        QVERIFY(qFuzzyCompare(p.values[P::kFrequency], 4.0 * kPi));
        QVERIFY(qFuzzyCompare(net.paramValue(0, QStringLiteral("frequency")), 2.0));
        const Link& l = net.neuron(1).links.at(0);
        QCOMPARE(l.from, 0);
        QCOMPARE(l.to, 1);
        QVERIFY(qFuzzyCompare(l.values[P::kPhaseBias], kPi / 4));
        QCOMPARE(l.values[P::kWeight], 1.0);
    }

    // neuron value > global > model default
    void globalsAndOverrides() {
        NetworkSpec spec = baseSpec();
        spec.globals = params({{"a_r", 10.0}, {"frequency", 0.5}});
        spec.neurons[1].params[QStringLiteral("a_r")].value = 5.0;
        Network net(spec);
        QCOMPARE(net.param(0).values[P::kAr], 10.0);
        QCOMPARE(net.param(1).values[P::kAr], 5.0);
        QCOMPARE(net.param(0).values[P::kAx], 20.0);  // default
        QVERIFY(qFuzzyCompare(net.param(1).values[P::kFrequency], kPi));
        QCOMPARE(net.param(0).values[P::kFeedbackGain], 0.0);  // feedback off by default
    }

    // servo target = sign * Theta + servoOffset, by index and by id; joint mapping
    void servoTargetsAndMapping() {
        NetworkSpec spec = baseSpec();
        spec.neurons[1].sign = -1.0;
        spec.neurons[1].servoOffset = 15.0;
        Network net(spec);
        for (int k = 0; k < 300; ++k)
            net.step(0.01);
        const double theta = net.output(1);
        QVERIFY(std::abs(theta) > 0.01);
        QCOMPARE(net.servoTarget(1), -theta + 15.0 * kPi / 180.0);
        QCOMPARE(net.servoTarget(QStringLiteral("leg_lf.j2")), net.servoTarget(1));
        QCOMPARE(net.output(QStringLiteral("leg_lf.j0")), net.output(0));
        QCOMPARE(net.servoTargets().at(1), net.servoTarget(1));
        QCOMPARE(net.outputs().at(0), net.output(0));
        QCOMPARE(net.indexOf(QStringLiteral("leg_lf"), 2), 1);
        QCOMPARE(net.indexOf(QStringLiteral("leg_lf"), 1), -1);
        QCOMPARE(net.indexOf(QStringLiteral("nope")), -1);
        QCOMPARE(net.neuron(1).module, QStringLiteral("leg_lf"));
        QCOMPARE(net.neuron(1).joint, 2);
        QVERIFY_EXCEPTION_THROWN(net.output(QStringLiteral("nope")), Error);
        // at rest at the start: every servo at its offset
        net.reset();
        QCOMPARE(net.time(), 0.0);
        QCOMPARE(net.servoTarget(1), 15.0 * kPi / 180.0);
    }

    void rejected_data() {
        QTest::addColumn<Mutation>("mutate");
        QTest::addColumn<QStringList>("words");  // the message must contain each
        auto row = [](const char* name, Mutation m, QStringList words) {
            QTest::newRow(name) << m << words;
        };
        row("negative frequency",
            [](NetworkSpec& s) { s.neurons[0].params[QStringLiteral("frequency")].value = -1; },
            {"leg_lf.j0", "frequency", "-1"});
        row("NaN amplitude",
            [](NetworkSpec& s) { s.neurons[1].params[QStringLiteral("amplitude")].value = kNaN; },
            {"leg_lf.j2", "amplitude", "finite"});
        row("inf offset",
            [](NetworkSpec& s) { s.neurons[0].params[QStringLiteral("offset")].value = kInf; },
            {"leg_lf.j0", "offset"});
        row("negative amplitude",
            [](NetworkSpec& s) { s.neurons[0].params[QStringLiteral("amplitude")].value = -3; },
            {"leg_lf.j0", "amplitude"});
        row("zero a_r",
            [](NetworkSpec& s) { s.neurons[0].params[QStringLiteral("a_r")].value = 0; },
            {"leg_lf.j0", "a_r", "> 0"});
        row("link from unknown neuron",
            [](NetworkSpec& s) { s.neurons[1].links[0].from = QStringLiteral("ghost"); },
            {"leg_lf.j2", "ghost", "unknown"});
        row("NaN link weight",
            [](NetworkSpec& s) {
                s.neurons[1].links[0].params[QStringLiteral("weight")].value = kNaN;
            },
            {"leg_lf.j2", "leg_lf.j0", "weight"});
        row("unknown neuron parameter",
            [](NetworkSpec& s) { s.neurons[0].params[QStringLiteral("freq")].value = 1; },
            {"leg_lf.j0", "freq", "frequency"});
        row("unknown link parameter",
            [](NetworkSpec& s) { s.neurons[1].links[0].params[QStringLiteral("k")].value = 1; },
            {"leg_lf.j2", "'k'", "phase_bias"});
        row("unknown global", [](NetworkSpec& s) { s.globals[QStringLiteral("alpha")].value = 1; },
            {"global", "alpha"});
        row("NaN global", [](NetworkSpec& s) { s.globals[QStringLiteral("a_x")].value = kNaN; },
            {"global", "a_x"});
        row("leg as a global", [](NetworkSpec& s) { s.globals[QStringLiteral("leg")].value = 1; },
            {"global", "leg", "per neuron"});
        row("unknown model", [](NetworkSpec& s) { s.model = QStringLiteral("kuramoto"); },
            {"kuramoto", "hopf", "phase"});
        row("duplicate id", [](NetworkSpec& s) { s.neurons[1].id = s.neurons[0].id; },
            {"leg_lf.j0", "two neurons"});
        row("empty id", [](NetworkSpec& s) { s.neurons[1].id.clear(); }, {"#2", "empty"});
        row("self link",
            [](NetworkSpec& s) { s.neurons[1].links[0].from = QStringLiteral("leg_lf.j2"); },
            {"leg_lf.j2", "itself"});
        row("duplicate link",
            [](NetworkSpec& s) { s.neurons[1].links.push_back(s.neurons[1].links[0]); },
            {"leg_lf.j2", "leg_lf.j0", "two links"});
        row("joint 3", [](NetworkSpec& s) { s.neurons[0].joint = 3; }, {"leg_lf.j0", "joint"});
        row("sign 0", [](NetworkSpec& s) { s.neurons[1].sign = 0; }, {"leg_lf.j2", "sign"});
        row("NaN servo offset", [](NetworkSpec& s) { s.neurons[1].servoOffset = kNaN; },
            {"leg_lf.j2", "servo offset"});
        row("leg 4", [](NetworkSpec& s) { s.neurons[0].params[QStringLiteral("leg")].value = 4; },
            {"leg_lf.j0", "leg", "<= 3"});
        row("leg 1.5",
            [](NetworkSpec& s) { s.neurons[0].params[QStringLiteral("leg")].value = 1.5; },
            {"leg_lf.j0", "leg", "whole"});
        row("same leg twice",
            [](NetworkSpec& s) {
                s.neurons[0].params[QStringLiteral("leg")].value = 2;
                s.neurons[1].params[QStringLiteral("leg")].value = 2;
            },
            {"leg_lf.j2", "leg_lf.j0", "LH"});
        row("unknown gait", [](NetworkSpec& s) { s.gait = QStringLiteral("gallop"); }, {"gallop"});
        row("hopf negative stance frequency",
            [](NetworkSpec& s) {
                s.model = QStringLiteral("hopf");
                s.globals.clear();
                s.neurons[1].links.clear();
                s.neurons[1].params[QStringLiteral("stance_frequency")].value = -0.5;
            },
            {"leg_lf.j2", "stance_frequency", "-0.5"});
        row("hopf zero mu",
            [](NetworkSpec& s) {
                s.model = QStringLiteral("hopf");
                s.globals = params({{"mu", 0.0}});
                s.neurons[1].links.clear();
            },
            {"global", "mu"});
    }

    // bad specs are rejected when building, naming the neuron and the parameter
    void rejected() {
        QFETCH(Mutation, mutate);
        QFETCH(QStringList, words);
        NetworkSpec spec = baseSpec();
        mutate(spec);
        try {
            Network net(spec);
            QFAIL("no error");
        } catch (const Error& e) {
            for (const QString& w : words)
                QVERIFY2(e.message().contains(w),
                         qPrintable(QStringLiteral("'%1' not in: %2").arg(w, e.message())));
        }
    }

    // run-time changes are validated the same way
    void runtimeChangesValidated() {
        Network net(baseSpec());
        try {
            net.setParam(1, QStringLiteral("frequency"), -2.0);
            QFAIL("no error");
        } catch (const Error& e) {
            QVERIFY(e.message().contains(QLatin1String("leg_lf.j2")));
            QVERIFY(e.message().contains(QLatin1String("frequency")));
        }
        QVERIFY_EXCEPTION_THROWN(net.setParam(0, QStringLiteral("nope"), 1.0), Error);
        QVERIFY_EXCEPTION_THROWN(net.setParam(0, QStringLiteral("leg"), 1.0), Error);
        Param p = net.param(0);
        p.values.pop_back();
        QVERIFY_EXCEPTION_THROWN(net.setParam(p), Error);
        p = net.param(0);
        p.values[P::kAmplitude] = kNaN;
        QVERIFY_EXCEPTION_THROWN(net.setParam(p), Error);
        Link l = net.neuron(1).links[0];
        l.to = 0;
        l.from = 0;
        QVERIFY_EXCEPTION_THROWN(net.setLink(l), Error);
        l.from = 5;
        QVERIFY_EXCEPTION_THROWN(net.setLink(l), Error);
        State s = net.state(0);
        s.values.push_back(0.0);
        QVERIFY_EXCEPTION_THROWN(net.setState(s), Error);
        s = net.state(0);
        s.values[0] = kInf;
        QVERIFY_EXCEPTION_THROWN(net.setState(s), Error);
        s.neuron = 9;
        QVERIFY_EXCEPTION_THROWN(net.setState(s), Error);
        QVERIFY_EXCEPTION_THROWN(net.step(0.0), Error);
        QVERIFY_EXCEPTION_THROWN(net.step(kNaN), Error);
        QVERIFY_EXCEPTION_THROWN(net.setMeasuredServoAngles({1.0}), Error);
        QVERIFY_EXCEPTION_THROWN(net.setLocalNeurons({0, 2}), Error);
        // a valid change goes through and a new link is added
        net.setParam(1, QStringLiteral("frequency"), 2.0);
        QVERIFY(qFuzzyCompare(net.param(1).values[P::kFrequency], 4 * kPi));
        Link back;
        back.from = 1;
        back.to = 0;
        back.values = {0.5, -kPi / 4};
        net.setLink(back);
        QCOMPARE(net.neuron(0).links.size(), size_t(1));
        QCOMPARE(net.links().size(), size_t(2));
        back.values[0] = 0.75;
        net.setLink(back);  // replaces
        QCOMPARE(net.neuron(0).links.size(), size_t(1));
        QCOMPARE(net.neuron(0).links[0].values[0], 0.75);
    }

    // the registry: built-in models, unknown names, and a model added at run time that
    // networks can use at once
    void registry() {
        QVERIFY(modelNames().contains(QStringLiteral("phase")));
        QVERIFY(modelNames().contains(QStringLiteral("hopf")));
        QVERIFY(findModel(QStringLiteral("none")) == nullptr);
        QVERIFY_EXCEPTION_THROWN(modelByName(QStringLiteral("none")), Error);
        registerModel(std::make_shared<RampModel>());
        QVERIFY_EXCEPTION_THROWN(registerModel(std::make_shared<RampModel>()), Error);
        NetworkSpec spec;
        spec.model = QStringLiteral("ramp_test");
        spec.neurons.push_back(neuron(QStringLiteral("n"), params({{"rate", 90.0}})));
        Network net(spec);
        for (int k = 0; k < 100; ++k)
            net.step(0.01);
        QVERIFY(std::abs(net.output(0) - kPi / 2) < 1e-12);
    }

    // both coupling modes integrate the same equations. Stagewise (classic RK4) locks the pair
    // at the bias psi; StartOfStep holds each parent over the step, so a child sees the phase
    // difference shifted by omega tau: to first order in dt the pair locks at
    // psi + (omega dt / 2) (r_a - r_b) / (r_a + r_b), zero for equal amplitudes
    void couplingModesLockAsPredicted() {
        NetworkSpec spec = baseSpec();  // amplitudes 30 and 20 deg, bias 45 deg
        link(spec.neurons[0], QStringLiteral("leg_lf.j2"),
             params({{"weight", 1.0}, {"phase_bias", -45.0}}));
        const double ra = 30.0 * kPi / 180.0, rb = 20.0 * kPi / 180.0, omega = 2 * kPi;
        for (double dt : {0.004, 0.002}) {
            Network stagewise(spec);
            Network startOfStep(spec, NetworkSettings{Coupling::StartOfStep});
            for (int k = 0; k < int(std::lround(20.0 / dt)); ++k) {
                stagewise.step(dt);
                startOfStep.step(dt);
            }
            auto lock = [](const Network& net) {
                return wrap(net.state(0).values[P::kPhi] - net.state(1).values[P::kPhi]);
            };
            const double predicted = omega * dt / 2 * (ra - rb) / (ra + rb);
            qInfo(
                "dt %g s: Stagewise locks at psi %+.2e rad, StartOfStep at psi %+.4e rad "
                "(predicted %+.4e)",
                dt, lock(stagewise) - kPi / 4, lock(startOfStep) - kPi / 4, predicted);
            QVERIFY(std::abs(lock(stagewise) - kPi / 4) < 1e-7);
            QVERIFY(std::abs(lock(startOfStep) - kPi / 4 - predicted) < 0.05 * predicted);
        }
    }

    // every example configuration builds and runs, also with its open parameters at their
    // bounds (the optimizer's search space)
    void exampleConfigsBuild() {
        const QDir dir(QStringLiteral(ROOMBOTS_CONFIGS_DIR));
        const QStringList files = dir.entryList({QStringLiteral("*.xml")});
        QVERIFY(!files.isEmpty());
        for (const QString& file : files) {
            const roombots::model::ConfigReadResult read =
                roombots::model::readConfigFile(dir.filePath(file));
            QVERIFY2(read.config, qPrintable(read.errorText()));
            const NetworkSpec& spec = read.config->design.network();
            std::vector<NetworkSpec> variants = {spec};
            for (const roombots::model::OpenParameter& p :
                 roombots::model::openParameters(read.config->design))
                for (double v : {p.min, p.max}) {
                    NetworkSpec s = spec;
                    for (const roombots::model::ParamRef& ref : p.targets)
                        roombots::model::applyParameter(s, ref, v);
                    variants.push_back(s);
                }
            for (const NetworkSpec& s : variants) {
                try {
                    Network net(s);
                    for (int k = 0; k < 200; ++k)
                        net.step(0.01);
                    for (double t : net.servoTargets())
                        QVERIFY(std::isfinite(t));
                } catch (const Error& e) {
                    QFAIL(qPrintable(file + QStringLiteral(": ") + e.message()));
                }
            }
        }
    }

    // the measured angles do nothing while feedback_gain is 0
    void measuredAnglesIgnoredWithoutFeedback() {
        Network a(baseSpec()), b(baseSpec());
        for (int k = 0; k < 500; ++k) {
            b.setMeasuredServoAngles({0.3, -0.2});
            a.step(0.01);
            b.step(0.01);
        }
        QCOMPARE(a.states(), b.states());
    }

    // a state that overflows is no longer a number: the step that made it throws, naming the
    // neuron (as the subject too) and the value, and leaves the state as it is
    void aStateThatIsNoLongerANumberThrowsNamingTheNeuron() {
        Network net(baseSpec());
        net.step(0.01);
        State s = net.state(1);
        s.values[P::kR] = 1e308;
        s.values[P::kDr] = 1e308;
        net.setState(s);
        try {
            net.step(0.01);
            QFAIL("stepped");
        } catch (const Error& e) {
            QCOMPARE(e.subject(), QStringLiteral("leg_lf.j2"));
            QVERIFY2(e.message().startsWith(QStringLiteral(
                         "neuron 'leg_lf.j2': its state is no longer a finite number (")),
                     qPrintable(e.message()));
        }
        QVERIFY(!std::isfinite(net.state(1).values[P::kR]));
        QVERIFY(std::isfinite(net.state(0).values[P::kR]));  // the other neuron stepped too
    }

    // a finite state whose servo target overflows (sign times output) is caught as well
    void aServoTargetThatIsNoLongerANumberThrowsNamingTheNeuron() {
        NetworkSpec spec = baseSpec();
        spec.neurons[0].sign = 1e300;
        Network net(spec);
        net.step(0.01);  // r still small: sign * output is finite
        State s = net.state(0);
        s.values[P::kR] = 1e10;
        net.setState(s);
        try {
            net.step(0.01);
            QFAIL("stepped");
        } catch (const Error& e) {
            QCOMPARE(e.subject(), QStringLiteral("leg_lf.j0"));
            QVERIFY2(e.message().startsWith(QStringLiteral(
                         "neuron 'leg_lf.j0': its servo target is no longer a finite number")),
                     qPrintable(e.message()));
        }
        for (double v : net.state(0).values)
            QVERIFY(std::isfinite(v));
    }
};

QTEST_GUILESS_MAIN(TestCpgNetwork)
#include "test_cpg_network.moc"
