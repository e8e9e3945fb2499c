#include "sim/physics_model.h"

#include "sim/part_geometry.h"

#include <numeric>

namespace roombots::sim {

namespace {

// union-find over all parts (4 per module)
struct Groups {
    std::vector<int> parent;
    explicit Groups(int n) : parent(static_cast<size_t>(n)) {
        std::iota(parent.begin(), parent.end(), 0);
    }
    int find(int i) {
        while (parent[static_cast<size_t>(i)] != i)
            i = parent[static_cast<size_t>(i)] =
                parent[static_cast<size_t>(parent[static_cast<size_t>(i)])];
        return i;
    }
    void join(int a, int b) { parent[static_cast<size_t>(find(a))] = find(b); }
};

}  // namespace

PhysicsModel PhysicsModel::build(const model::RobotDesign& design, const std::vector<bool>& rigid,
                                 double massScale) {
    const int modules = design.moduleCount();
    const std::vector<model::PartPoses> poses = model::forwardKinematics(design);

    // parts joined across a connection are one body
    Groups groups(modules * model::kPartCount);
    auto node = [](int module, int part) { return module * model::kPartCount + part; };
    for (int i = 0; i < modules; ++i) {
        const model::Module& m = design.modules()[static_cast<size_t>(i)];
        if (!m.connection)
            continue;
        const int p = design.indexOf(m.connection->parent);
        groups.join(node(i, model::partOfFace(m.connection->childFace)),
                    node(p, model::partOfFace(m.connection->parentFace)));
    }
    // and so are the two sides of a rigid joint (joint j is between parts j and j + 1)
    for (size_t j = 0; j < rigid.size() && j < size_t(modules * model::kJointCount); ++j)
        if (rigid[j]) {
            const int i = static_cast<int>(j) / model::kJointCount;
            const int k = static_cast<int>(j) % model::kJointCount;
            groups.join(node(i, k), node(i, k + 1));
        }

    PhysicsModel pm;
    pm.bodyOfPart_.assign(static_cast<size_t>(modules), {-1, -1, -1, -1});
    std::vector<int> bodyOfGroup(static_cast<size_t>(modules * model::kPartCount), -1);
    for (int i = 0; i < modules; ++i)
        for (int k = 0; k < model::kPartCount; ++k) {
            const int g = groups.find(node(i, k));
            int& b = bodyOfGroup[static_cast<size_t>(g)];
            if (b < 0) {
                b = static_cast<int>(pm.bodies.size());
                pm.bodies.emplace_back();
            }
            pm.bodyOfPart_[static_cast<size_t>(i)][static_cast<size_t>(k)] = b;
            PartRef ref;
            ref.module = i;
            ref.part = k;
            ref.offset = poses[static_cast<size_t>(i)][static_cast<size_t>(k)];  // world for now
            pm.bodies[static_cast<size_t>(b)].parts.push_back(ref);
        }

    // combined mass and inertia; body frame at the centre of mass, world-aligned
    for (BodyModel& body : pm.bodies) {
        Eigen::Vector3d com = Eigen::Vector3d::Zero();
        for (const PartRef& ref : body.parts) {
            const PartMass& pmass = partMass(ref.part);
            body.mass += pmass.mass;
            com += pmass.mass * (ref.offset * pmass.centroid);
        }
        com /= body.mass;
        body.inertia.setZero();
        for (const PartRef& ref : body.parts) {
            const PartMass& pmass = partMass(ref.part);
            const Eigen::Matrix3d r = ref.offset.linear();
            const Eigen::Vector3d d = ref.offset * pmass.centroid - com;
            body.inertia +=
                r * pmass.inertia * r.transpose() +
                pmass.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
        }
        // (a uniform density change: the centre of mass stays)
        body.mass *= massScale;
        body.inertia *= massScale;
        body.initialPose = Eigen::Isometry3d::Identity();
        body.initialPose.translation() = com;
        for (PartRef& ref : body.parts)
            ref.offset = body.initialPose.inverse(Eigen::Isometry) * ref.offset;
        pm.totalMass += body.mass;
    }

    // a hinge per joint, between the bodies of the parts on either side
    for (int i = 0; i < modules; ++i)
        for (int j = 0; j < model::kJointCount; ++j) {
            JointModel jm;
            jm.module = i;
            jm.joint = j;
            jm.body1 = pm.bodyOf(i, j);
            jm.body2 = pm.bodyOf(i, j + 1);
            const Eigen::Isometry3d& side = poses[static_cast<size_t>(i)][static_cast<size_t>(j)];
            jm.anchor = side * model::jointAxis(j).point;
            jm.axis = side.linear() * model::jointAxis(j).direction;
            jm.initialAngle =
                design.modules()[static_cast<size_t>(i)].joints[static_cast<size_t>(j)] * M_PI /
                180;
            pm.joints.push_back(jm);
        }
    return pm;
}

int PhysicsModel::hingeCount() const {
    int n = 0;
    for (size_t j = 0; j < joints.size(); ++j)
        n += isHinge(j) ? 1 : 0;
    return n;
}

int PhysicsModel::bodyOf(int module, int part) const {
    return bodyOfPart_[static_cast<size_t>(module)][static_cast<size_t>(part)];
}

std::vector<CubeProxy> cubeProxies(const PhysicsModel& pm) {
    std::vector<CubeProxy> out;
    for (size_t b = 0; b < pm.bodies.size(); ++b)
        for (const PartRef& ref : pm.bodies[b].parts)
            if (ref.part % 2 == 0)
                out.push_back({ref.module, ref.part / 2, static_cast<int>(b),
                               ref.offset * model::partShape(ref.part).centre});
    return out;
}

std::vector<std::pair<size_t, size_t>> proxyPairs(const std::vector<std::pair<int, int>>& cubes,
                                                  const PhysicsModel& pm) {
    // a part of one in the same body as a part of the other; this includes the two cubes of a
    // connection, whose faces' parts it fuses
    auto rigidlyApart = [&pm](const std::pair<int, int>& p, const std::pair<int, int>& q) {
        for (int i = 0; i < 2; ++i)
            for (int k = 0; k < 2; ++k)
                if (pm.bodyOf(p.first, 2 * p.second + i) == pm.bodyOf(q.first, 2 * q.second + k))
                    return true;
        return false;
    };
    std::vector<std::pair<size_t, size_t>> pairs;
    for (size_t a = 0; a < cubes.size(); ++a)
        for (size_t b = a + 1; b < cubes.size(); ++b)
            if (cubes[a].first != cubes[b].first && !rigidlyApart(cubes[a], cubes[b]))
                pairs.emplace_back(a, b);
    return pairs;
}

}  // namespace roombots::sim
