// Optimizer overhead and evaluation back-ends: the cost of one ask/tell cycle per algorithm
// (with a trivial objective), and the speed-up of the thread pool on a costly objective.
#include "core/optim/factory.h"
#include "core/optim/run.h"
#include "core/optim/test_functions.h"
#include "core/optim/thread_pool_evaluator.h"

#include <benchmark/benchmark.h>

#include <chrono>
#include <thread>

using namespace roombots::optim;

namespace {

// evaluations per second of an algorithm on the sphere: its own cost dominates
void askTell(benchmark::State& state, const char* algorithm) {
    const int dimension = static_cast<int>(state.range(0));
    TestFunction f(TestFunctionKind::Sphere, dimension);
    qint64 evaluations = 0;
    for (auto _ : state) {
        auto optimizer = makeOptimizer(QString::fromLatin1(algorithm), f.domain(),
                                       {{"max_evaluations", "2000"}}, 1);
        SerialEvaluator evaluator(f);
        evaluations += runOptimization(*optimizer, evaluator).evaluations;
    }
    state.SetItemsProcessed(evaluations);
}

// a PSO generation of 40 evaluations of 1 ms each, on 1 thread or more
void threadPool(benchmark::State& state) {
    const int threads = static_cast<int>(state.range(0));
    FunctionCalculator slow([](const Eigen::VectorXd& x) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        return x.squaredNorm();
    });
    ThreadPoolEvaluator evaluator(slow, threads);
    for (auto _ : state) {
        auto optimizer = makeOptimizer(QStringLiteral("pso"), ParameterSpace::box(4, -5, 5),
                                       {{"max_evaluations", "400"}}, 1);
        runOptimization(*optimizer, evaluator);
    }
    state.SetItemsProcessed(state.iterations() * 400);
}

}  // namespace

BENCHMARK_CAPTURE(askTell, pso, "pso")->Arg(10)->Arg(100);
BENCHMARK_CAPTURE(askTell, cmaes, "cmaes")->Arg(10)->Arg(100);
BENCHMARK_CAPTURE(askTell, powell, "powell")->Arg(10)->Arg(100);
BENCHMARK_CAPTURE(askTell, random, "random")->Arg(10)->Arg(100);
BENCHMARK(threadPool)->Arg(1)->Arg(2)->Arg(4)->UseRealTime();

BENCHMARK_MAIN();
