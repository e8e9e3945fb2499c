#include "core/symmetry/morphology.h"

#include "core/util/error.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace roombots::symmetry {

namespace {

constexpr double kDeg = M_PI / 180.0;
// objective differences below this are ties (the earlier start wins) [rad]
constexpr double kTieTolerance = 1e-3;

const Eigen::Isometry3d& halfTurnZ() {
    static const Eigen::Isometry3d s(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
    return s;
}

// size of T^2 for T = to * from^-1: rotation angle of R^2 plus |R t + t| / a [rad]
double involutionDistance(const Eigen::Isometry3d& to, const Eigen::Isometry3d& from) {
    const Eigen::Isometry3d t = to * from.inverse(Eigen::Isometry);
    const Eigen::Isometry3d t2 = t * t;
    const double c = std::clamp((t2.linear().trace() - 1.0) / 2.0, -1.0, 1.0);
    const double involution = std::acos(c) + t2.translation().norm() / model::kEdge;
    // a pure translation (R = I) repeats a module without turning it
    const double ct = std::clamp((t.linear().trace() - 1.0) / 2.0, -1.0, 1.0);
    return std::min(involution, std::acos(ct));
}

// the two end frames of a module: P0, and P3 turned by S
std::array<Eigen::Isometry3d, 2> endFrames(const model::PartPoses& p) {
    return {p[0], p[3] * halfTurnZ()};
}

// angles in (-180, 180]
double wrap(double deg) {
    double w = std::fmod(deg, 360.0);
    if (w <= -180.0)
        w += 360.0;
    if (w > 180.0)
        w -= 360.0;
    return w;
}

}  // namespace

PairSymmetry pairSymmetry(const std::vector<model::PartPoses>& poses, int a, int b) {
    const auto ea = endFrames(poses[static_cast<size_t>(a)]);
    const auto eb = endFrames(poses[static_cast<size_t>(b)]);
    // ends in order (P0-P0, P3-P3) and turned (P0-P3, P3-P0)
    const double inOrder =
        0.5 * (involutionDistance(eb[0], ea[0]) + involutionDistance(eb[1], ea[1]));
    const double turned =
        0.5 * (involutionDistance(eb[1], ea[0]) + involutionDistance(eb[0], ea[1]));
    PairSymmetry s;
    s.a = a;
    s.b = b;
    s.turned = a == b || turned < inOrder;
    s.distance = (s.turned ? turned : inOrder) / kDeg;
    return s;
}

double overlapDepth(const std::vector<model::PartPoses>& poses) {
    std::vector<Eigen::Vector3d> cubes;
    cubes.reserve(2 * poses.size());
    for (const model::PartPoses& p : poses) {
        const auto c = model::cubeCentres(p);
        cubes.push_back(c[0]);
        cubes.push_back(c[1]);
    }
    // touching cubes sit exactly kEdge apart: only a deeper approach counts
    const double limit = model::kOverlapDistance;
    double depth = 0;
    for (size_t i = 0; i < cubes.size(); i += 2)
        for (size_t j = i + 2; j < cubes.size(); ++j) {
            const double d2 = (cubes[i] - cubes[j]).squaredNorm();
            if (d2 < limit * limit)
                depth += limit - std::sqrt(d2);
            const double e2 = (cubes[i + 1] - cubes[j]).squaredNorm();
            if (e2 < limit * limit)
                depth += limit - std::sqrt(e2);
        }
    return depth;
}

PostureResult optimizePosture(const model::RobotDesign& design, const RootedTree& tree,
                              const std::vector<std::pair<int, int>>& pairs,
                              const PostureSettings& settings) {
    if (!(settings.initialStep > 0) || !(settings.finalStep > 0) ||
        settings.finalStep > settings.initialStep || settings.maxEvaluations <= 0 ||
        !(settings.overlapWeight >= 0) || !(settings.tolerance >= 0))
        throw Error(
            QStringLiteral("posture optimization: steps must satisfy 0 < final step <= "
                           "initial step, evaluations > 0, weight and tolerance >= 0"));
    const int n = design.moduleCount();
    PostureResult result;
    // the start: the design's posture with effectors at zero
    std::vector<std::array<double, model::kJointCount>> joints(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
        joints[static_cast<size_t>(i)] = design.modules()[static_cast<size_t>(i)].joints;
        if (tree.role[static_cast<size_t>(i)] == Role::Effector)
            joints[static_cast<size_t>(i)] = {{0, 0, 0}};
    }
    // variables: body joints on the path of some pair
    std::set<std::pair<int, int>> vars;
    for (const auto& p : pairs)
        for (int m : treePath(tree, p.first, p.second))
            if (tree.role[static_cast<size_t>(m)] == Role::Body)
                for (int j = 0; j < model::kJointCount; ++j)
                    vars.insert({m, j});
    result.variables.assign(vars.begin(), vars.end());
    const size_t dim = result.variables.size();

    // the objective at a vector of variable values [deg]
    model::JointAngles angles(static_cast<size_t>(n));
    const auto setAngles = [&](const std::vector<double>& x) {
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < model::kJointCount; ++j)
                angles[static_cast<size_t>(i)][static_cast<size_t>(j)] =
                    joints[static_cast<size_t>(i)][static_cast<size_t>(j)] * kDeg;
        for (size_t k = 0; k < dim; ++k)
            angles[static_cast<size_t>(result.variables[k].first)]
                  [static_cast<size_t>(result.variables[k].second)] = x[k] * kDeg;
    };
    const auto objective = [&](const std::vector<double>& x) {
        ++result.evaluations;
        setAngles(x);
        const auto poses = model::forwardKinematics(design, angles);
        double f = 0;
        for (const auto& p : pairs)
            f += pairSymmetry(poses, p.first, p.second).distance * kDeg;
        return f + settings.overlapWeight * overlapDepth(poses);
    };

    // starts: design, zero, then the best grid points
    std::vector<std::vector<double>> starts;
    std::vector<double> design0(dim), zero(dim, 0.0);
    for (size_t k = 0; k < dim; ++k)
        design0[k] = wrap(joints[static_cast<size_t>(result.variables[k].first)]
                                [static_cast<size_t>(result.variables[k].second)]);
    starts.push_back(design0);
    if (zero != design0)
        starts.push_back(zero);
    double gridPoints = std::pow(6.0, static_cast<double>(dim));
    if (dim > 0 && gridPoints <= settings.gridLimit && gridPoints < settings.maxEvaluations / 2.0) {
        std::vector<std::pair<double, std::vector<double>>> grid;
        std::vector<double> x(dim, -120.0);
        for (;;) {
            grid.emplace_back(objective(x), x);
            size_t k = 0;
            while (k < dim && (x[k] += 60.0) > 180.0) {
                x[k] = -120.0;
                ++k;
            }
            if (k == dim)
                break;
        }
        std::stable_sort(grid.begin(), grid.end(),
                         [](const auto& l, const auto& r) { return l.first < r.first; });
        for (size_t i = 0; i < grid.size() && i < 3; ++i)
            starts.push_back(grid[i].second);
    }

    // compass search from each start; a later start must beat the first one clearly
    std::vector<double> best = design0;
    double bestF = objective(best);
    bool first = true;
    for (const auto& start : starts) {
        if (dim == 0 || result.evaluations >= settings.maxEvaluations)
            break;
        std::vector<double> x = start;
        double fx = objective(x);
        for (double step = settings.initialStep;
             step >= settings.finalStep && result.evaluations < settings.maxEvaluations;) {
            bool improved = false;
            for (size_t k = 0; k < dim && result.evaluations < settings.maxEvaluations; ++k)
                for (double sign : {1.0, -1.0}) {
                    std::vector<double> y = x;
                    y[k] = wrap(y[k] + sign * step);
                    const double fy = objective(y);
                    if (fy < fx - 1e-12) {
                        x = std::move(y);
                        fx = fy;
                        improved = true;
                        break;
                    }
                }
            if (!improved)
                step /= 2;
        }
        if ((first && fx <= bestF) || fx < bestF - kTieTolerance) {
            bestF = fx;
            best = x;
        }
        first = false;
    }

    // the result at the best point, rounded to what the search resolves
    for (size_t k = 0; k < dim; ++k) {
        const double r = std::round(best[k] / settings.finalStep) * settings.finalStep;
        best[k] = wrap(r == 0 ? 0.0 : r);
    }
    for (size_t k = 0; k < dim; ++k)
        joints[static_cast<size_t>(result.variables[k].first)]
              [static_cast<size_t>(result.variables[k].second)] = best[k];
    result.joints = joints;
    setAngles(best);
    const auto poses = model::forwardKinematics(design, angles);
    for (const auto& p : pairs)
        result.pairs.push_back(pairSymmetry(poses, p.first, p.second));
    result.overlapFree = overlapDepth(poses) == 0.0;
    result.objective = objective(best);
    return result;
}

}  // namespace roombots::symmetry
