// CPG steps per second: the 7-neuron quadruped network of the report (figure 3.2: four legs in a
// trot, two hips, a thorax) and a 100-neuron chain, for both models; plus the cost of building
// a network (the optimizer builds one per evaluation) and of serializing the states exchanged
// by a split network. Run: ./build/tests/bench/bench_cpg
#include "core/cpg/network.h"
#include "core/cpg/serialization.h"

#include <benchmark/benchmark.h>

using namespace roombots::cpg;

namespace {

ParamMap params(std::initializer_list<std::pair<const char*, double>> values) {
    ParamMap map;
    for (const auto& [name, value] : values)
        map[QString::fromLatin1(name)].value = value;
    return map;
}

NeuronSpec neuron(const QString& id, ParamMap p, int joint = 0) {
    NeuronSpec n;
    n.id = id;
    n.module = id.section(QLatin1Char('.'), 0, 0);
    n.joint = joint;
    n.params = std::move(p);
    return n;
}

void link(NeuronSpec& child, const QString& from, ParamMap p) {
    LinkSpec l;
    l.from = from;
    l.params = std::move(p);
    child.links.push_back(std::move(l));
}

// the quadruped: legs coupled by the "trot" template, hips and thorax linked to them
NetworkSpec quadruped(bool hopf) {
    NetworkSpec spec;
    spec.model = hopf ? QStringLiteral("hopf") : QStringLiteral("phase");
    spec.gait = QStringLiteral("trot");
    spec.globals = hopf ? params({{"stance_frequency", 0.6}, {"swing_frequency", 1.2}})
                        : params({{"frequency", 0.8}});
    const char* legs[] = {"leg_lf.j1", "leg_rf.j1", "leg_lh.j1", "leg_rh.j1"};
    for (int leg = 0; leg < 4; ++leg) {
        NeuronSpec n =
            neuron(QString::fromLatin1(legs[leg]), params({{"amplitude", 30.0}, {"leg", leg}}), 1);
        n.sign = leg % 2 ? -1.0 : 1.0;
        spec.neurons.push_back(n);
    }
    const ParamMap l = hopf ? params({{"k", 0.5}}) : params({{"weight", 1.0}, {"phase_bias", 90}});
    NeuronSpec hipFront = neuron(QStringLiteral("hip_front.j0"), params({{"amplitude", 15.0}}));
    NeuronSpec hipHind = neuron(QStringLiteral("hip_hind.j0"), params({{"amplitude", 15.0}}));
    NeuronSpec thorax = neuron(QStringLiteral("thorax.j1"), params({{"amplitude", 20.0}}), 1);
    link(hipFront, QStringLiteral("leg_lf.j1"), l);
    link(hipHind, QStringLiteral("leg_lh.j1"), l);
    link(thorax, QStringLiteral("hip_front.j0"), l);
    link(thorax, QStringLiteral("hip_hind.j0"), l);
    spec.neurons.push_back(hipFront);
    spec.neurons.push_back(hipHind);
    spec.neurons.push_back(thorax);
    return spec;
}

// a bidirectional chain of n neurons (a snake)
NetworkSpec chain(bool hopf, int n) {
    NetworkSpec spec;
    spec.model = hopf ? QStringLiteral("hopf") : QStringLiteral("phase");
    spec.globals =
        hopf ? params({{"stance_frequency", 1.0}, {"swing_frequency", 1.0}, {"amplitude", 30.0}})
             : params({{"frequency", 1.0}, {"amplitude", 30.0}});
    for (int i = 0; i < n; ++i) {
        NeuronSpec ni = neuron(QStringLiteral("m%1.j1").arg(i), {}, 1);
        if (i > 0)
            link(ni, QStringLiteral("m%1.j1").arg(i - 1),
                 hopf ? params({{"k", 0.5}}) : params({{"weight", 1.0}, {"phase_bias", 20}}));
        if (i + 1 < n)
            link(ni, QStringLiteral("m%1.j1").arg(i + 1),
                 hopf ? params({{"k", 0.5}}) : params({{"weight", 1.0}, {"phase_bias", -20}}));
        spec.neurons.push_back(ni);
    }
    return spec;
}

// steps of `spec` at 100 Hz; counters: steps and neuron-steps per second
void runSteps(benchmark::State& state, const NetworkSpec& spec, Coupling coupling) {
    Network net(spec, NetworkSettings{coupling});
    for (auto _ : state) {
        net.step(0.01);
        benchmark::DoNotOptimize(net.output(0));
    }
    state.counters["steps/s"] =
        benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["neuron_steps/s"] = benchmark::Counter(
        double(state.iterations()) * net.neuronCount(), benchmark::Counter::kIsRate);
}

void BM_PhaseQuadruped7(benchmark::State& s) {
    runSteps(s, quadruped(false), Coupling::Stagewise);
}
void BM_HopfQuadruped7(benchmark::State& s) {
    runSteps(s, quadruped(true), Coupling::Stagewise);
}
void BM_PhaseChain100(benchmark::State& s) {
    runSteps(s, chain(false, 100), Coupling::Stagewise);
}
void BM_HopfChain100(benchmark::State& s) {
    runSteps(s, chain(true, 100), Coupling::Stagewise);
}
void BM_PhaseChain100StartOfStep(benchmark::State& s) {
    runSteps(s, chain(false, 100), Coupling::StartOfStep);
}

// building from a spec: what the optimizer pays per evaluation
void buildNetworks(benchmark::State& state, const NetworkSpec& spec) {
    for (auto _ : state) {
        Network net(spec);
        benchmark::DoNotOptimize(net.neuronCount());
    }
    state.counters["builds/s"] =
        benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_BuildPhaseQuadruped7(benchmark::State& s) {
    buildNetworks(s, quadruped(false));
}
void BM_BuildPhaseChain100(benchmark::State& s) {
    buildNetworks(s, chain(false, 100));
}
void BM_BuildHopfChain100(benchmark::State& s) {
    buildNetworks(s, chain(true, 100));
}

// one exchange of a split quadruped: all 7 states to bytes and back
void BM_SerializeQuadrupedStates(benchmark::State& state) {
    Network net(quadruped(false));
    const std::vector<State> states = net.states();
    for (auto _ : state) {
        const QByteArray bytes = serializeStates(QStringLiteral("phase"), states);
        benchmark::DoNotOptimize(deserializeStates(bytes, QStringLiteral("phase")).size());
    }
}

}  // namespace

BENCHMARK(BM_PhaseQuadruped7);
BENCHMARK(BM_HopfQuadruped7);
BENCHMARK(BM_PhaseChain100);
BENCHMARK(BM_HopfChain100);
BENCHMARK(BM_PhaseChain100StartOfStep);
BENCHMARK(BM_BuildPhaseQuadruped7);
BENCHMARK(BM_BuildPhaseChain100);
BENCHMARK(BM_BuildHopfChain100);
BENCHMARK(BM_SerializeQuadrupedStates);

BENCHMARK_MAIN();
