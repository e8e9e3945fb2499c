#pragma once
// Helpers shared by the CPG tests: building NetworkSpecs in code, phase differences, zero
// crossings, and the 7-neuron quadruped-like network of the report (figure 3.2).

#include "core/cpg/network.h"
#include "core/cpg/network_spec.h"

#include <QString>
#include <cmath>
#include <initializer_list>
#include <random>
#include <utility>
#include <vector>

namespace cpgtest {

using namespace roombots::cpg;

/// A ParamMap from name/value pairs.
inline ParamMap params(std::initializer_list<std::pair<const char*, double>> values) {
    ParamMap map;
    for (const auto& [name, value] : values)
        map[QString::fromLatin1(name)].value = value;
    return map;
}

/// A neuron driving joint `joint` of module `module`.
inline NeuronSpec neuron(const QString& id, ParamMap p, const QString& module = QString(),
                         int joint = 0) {
    NeuronSpec n;
    n.id = id;
    n.module = module.isEmpty() ? id : module;
    n.joint = joint;
    n.params = std::move(p);
    return n;
}

/// Adds a link parent -> child to `child`.
inline void link(NeuronSpec& child, const QString& parent, ParamMap p) {
    LinkSpec l;
    l.from = parent;
    l.params = std::move(p);
    child.links.push_back(std::move(l));
}

/// a - b wrapped into [-pi, pi).
inline double wrap(double a) {
    const double twoPi = 2.0 * kPi;
    double w = std::fmod(a + kPi, twoPi);
    if (w < 0)
        w += twoPi;
    return w - kPi;
}

/// Sets random phases (phase model) or random angles on the limit cycle (hopf model).
inline void randomizePhases(Network& net, std::mt19937& rng) {
    std::uniform_real_distribution<double> angle(0.0, 2.0 * kPi);
    for (int i = 0; i < net.neuronCount(); ++i) {
        State s = net.state(i);
        const double a = angle(rng);
        if (net.model().name() == QLatin1String("phase")) {
            s.values[0] = a;
        } else {
            const double radius = std::hypot(s.values[0], s.values[1]);
            s.values[0] = radius * std::cos(a);
            s.values[1] = radius * std::sin(a);
        }
        net.setState(s);
    }
}

/// Times of the upward zero crossings of a sampled signal (linear interpolation).
struct Crossings {
    std::vector<double> times;
    double lastT = 0.0, lastV = 0.0;
    bool started = false;
    void add(double t, double v) {
        if (started && lastV < 0.0 && v >= 0.0)
            times.push_back(lastT + (t - lastT) * (-lastV) / (v - lastV));
        lastT = t;
        lastV = v;
        started = true;
    }
};

/// The report's quadruped CPG (figure 3.2): 4 leg neurons in a trot, 2 hips, 1 thorax.
/// `hopf` chooses the model; the legs use the gait template "trot". Amplitudes in degrees.
inline NetworkSpec quadrupedSpec(bool hopf, double frequency = 0.8, double legAmplitude = 30.0) {
    NetworkSpec spec;
    spec.model = hopf ? QStringLiteral("hopf") : QStringLiteral("phase");
    spec.gait = QStringLiteral("trot");
    if (hopf)
        spec.globals = params({{"stance_frequency", frequency}, {"swing_frequency", frequency}});
    else
        spec.globals = params({{"frequency", frequency}});
    const char* legs[] = {"leg_lf", "leg_rf", "leg_lh", "leg_rh"};
    for (int leg = 0; leg < 4; ++leg) {
        NeuronSpec n = neuron(QString::fromLatin1(legs[leg]) + QStringLiteral(".j1"),
                              params({{"amplitude", legAmplitude}, {"offset", 5.0}, {"leg", leg}}),
                              QString::fromLatin1(legs[leg]), 1);
        n.sign = (leg == 1 || leg == 3) ? -1.0 : 1.0;  // one side reversed (report 3.1.2)
        n.servoOffset = (leg < 2) ? 60.0 : -60.0;
        spec.neurons.push_back(n);
    }
    const char* linkParam = hopf ? "k" : "weight";
    // hips follow their front/hind legs, the thorax follows the left front leg
    NeuronSpec hipFront = neuron(QStringLiteral("hip_front.j0"), params({{"amplitude", 15.0}}),
                                 QStringLiteral("hip_front"), 0);
    NeuronSpec hipHind = neuron(QStringLiteral("hip_hind.j0"), params({{"amplitude", 15.0}}),
                                QStringLiteral("hip_hind"), 0);
    NeuronSpec thorax = neuron(QStringLiteral("thorax.j1"), params({{"amplitude", 20.0}}),
                               QStringLiteral("thorax"), 1);
    if (hopf) {
        link(hipFront, QStringLiteral("leg_lf.j1"), params({{linkParam, 0.5}}));
        link(hipHind, QStringLiteral("leg_lh.j1"), params({{linkParam, 0.5}}));
        link(thorax, QStringLiteral("hip_front.j0"), params({{linkParam, 0.5}}));
        link(thorax, QStringLiteral("hip_hind.j0"), params({{linkParam, -0.5}}));
    } else {
        link(hipFront, QStringLiteral("leg_lf.j1"), params({{linkParam, 2.0}, {"phase_bias", 90}}));
        link(hipHind, QStringLiteral("leg_lh.j1"), params({{linkParam, 2.0}, {"phase_bias", 90}}));
        link(thorax, QStringLiteral("hip_front.j0"),
             params({{linkParam, 1.0}, {"phase_bias", 45}}));
        link(hipFront, QStringLiteral("thorax.j1"),
             params({{linkParam, 1.0}, {"phase_bias", -45}}));
    }
    spec.neurons.push_back(hipFront);
    spec.neurons.push_back(hipHind);
    spec.neurons.push_back(thorax);
    return spec;
}

}  // namespace cpgtest
