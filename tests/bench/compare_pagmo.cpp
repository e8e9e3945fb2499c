// Side-by-side comparison with pagmo2 (Debian's libpagmo-dev): our PSO and CMA-ES against
// pagmo's pso_gen and cmaes on the same shifted test functions (core/optim/test_functions.h),
// dimensions, budgets and seeds 1..10. Prints the median best value of each.
//
// Both sides run with their default settings at the same population size and budget: PSO with
// 40 particles (ours: constriction, adaptive random topology; pagmo: variant 5 = constriction,
// lbest ring with 4 neighbours), CMA-ES with lambda = 4 + floor(3 ln n) (ours with IPOP
// restarts, as by default, and without). pagmo's population costs one generation of
// evaluations more, so it gets budget / population - 1 generations; pagmo's cmaes runs with
// ftol = xtol = 0 (its own stopping tests would end it before the budget) and force_bounds.
//
// Usage: compare_pagmo [--quick]   (--quick: 3 seeds, for a smoke run)
#include "core/optim/cmaes.h"
#include "core/optim/pso.h"
#include "core/optim/run.h"
#include "core/optim/test_functions.h"

#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <functional>
#include <vector>

namespace {

using namespace roombots::optim;

// a test function as a pagmo problem
struct PagmoProblem {
    TestFunction f{TestFunctionKind::Sphere, 1};
    pagmo::vector_double fitness(const pagmo::vector_double& x) const {
        return {f.value(
            Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size())))};
    }
    std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
        const auto n = static_cast<size_t>(f.dimension());
        return {pagmo::vector_double(n, -5.0), pagmo::vector_double(n, 5.0)};
    }
};

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double ours(Optimizer& optimizer, TestFunction& f) {
    SerialEvaluator evaluator(f);
    return runOptimization(optimizer, evaluator).bestValue;
}

double pagmoRun(const pagmo::algorithm& algorithm, const TestFunction& f, unsigned population,
                unsigned seed) {
    pagmo::problem problem{PagmoProblem{f}};
    pagmo::population pop{problem, population, seed};
    pop = algorithm.evolve(pop);
    return pop.champion_f()[0];
}

}  // namespace

int main(int argc, char** argv) {
    const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
    const int seeds = quick ? 3 : 10;
    struct Case {
        const char* function;
        int dimension;
        qint64 budget;
    };
    const std::vector<Case> cases = {
        {"sphere", 10, 20000},    {"ellipsoid", 10, 20000}, {"rosenbrock", 10, 20000},
        {"rastrigin", 10, 20000}, {"schwefel", 10, 20000},  {"rastrigin", 10, 100000},
        {"sphere", 30, 60000},    {"ellipsoid", 30, 60000}, {"rosenbrock", 30, 60000},
        {"rastrigin", 30, 60000},
    };
    std::printf("median best value over %d seeds (lower is better)\n", seeds);
    std::printf("%-11s %3s %7s | %10s %10s | %10s %10s %10s\n", "function", "D", "budget", "pso",
                "pagmo pso", "cmaes", "cmaes(1)", "pagmo cma");
    for (const Case& c : cases) {
        TestFunction f = TestFunction::byName(QString::fromLatin1(c.function), c.dimension);
        const int lambda = Cmaes::defaultPopulationSize(c.dimension);
        const unsigned swarm = 40;
        std::vector<double> pso, pagmoPso, cma, cmaSingle, pagmoCma;
        for (int seed = 1; seed <= seeds; ++seed) {
            OptimizerSettings common;
            common.maxEvaluations = c.budget;
            // ours
            Pso p(f.domain(), static_cast<quint64>(seed), PsoSettings{}, common);
            pso.push_back(ours(p, f));
            Cmaes m(f.domain(), static_cast<quint64>(seed), CmaesSettings{}, common);
            cma.push_back(ours(m, f));
            CmaesSettings single;
            single.restarts = 0;
            Cmaes s(f.domain(), static_cast<quint64>(seed), single, common);
            cmaSingle.push_back(ours(s, f));
            // pagmo's, at the same budget
            const auto psoGenerations = static_cast<unsigned>(c.budget / swarm - 1);
            pagmoPso.push_back(pagmoRun(
                pagmo::algorithm{pagmo::pso_gen(psoGenerations, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u,
                                                false, static_cast<unsigned>(seed))},
                f, swarm, static_cast<unsigned>(seed)));
            const auto cmaGenerations = static_cast<unsigned>(c.budget / lambda - 1);
            pagmoCma.push_back(pagmoRun(
                pagmo::algorithm{pagmo::cmaes(cmaGenerations, -1, -1, -1, -1, 0.5, 0.0, 0.0, false,
                                              true, static_cast<unsigned>(seed))},
                f, static_cast<unsigned>(lambda), static_cast<unsigned>(seed)));
        }
        std::printf("%-11s %3d %7lld | %10.3g %10.3g | %10.3g %10.3g %10.3g\n", c.function,
                    c.dimension, static_cast<long long>(c.budget), median(pso), median(pagmoPso),
                    median(cma), median(cmaSingle), median(pagmoCma));
        std::fflush(stdout);
    }
    std::printf("cmaes: ours with IPOP restarts (default); cmaes(1): ours without restarts\n");
    return 0;
}
