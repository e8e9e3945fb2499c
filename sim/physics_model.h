#pragma once
// PhysicsModel: a robot design compiled for the simulator (like MuJoCo's mjModel): rigid
// bodies, their mass properties, the geoms of their parts and the hinge joints, all computed
// once from the design and immutable. A Simulation instantiates it in its own ODE world.

#include "core/model/kinematics.h"

#include <Eigen/Geometry>
#include <vector>

namespace roombots::sim {

/// One part as a piece of a rigid body.
struct PartRef {
    int module = 0;            ///< module index in the design
    int part = 0;              ///< 0..3
    Eigen::Isometry3d offset;  ///< part pose relative to the body frame (rest frame to body)
};

/// A rigid body: parts rigidly connected, fused across connections.
struct BodyModel {
    std::vector<PartRef> parts;
    double mass = 0;                ///< [kg]
    Eigen::Isometry3d initialPose;  ///< body frame in the world at the start: origin at the
                                    ///< centre of mass, axes world-aligned
    Eigen::Matrix3d inertia;        ///< about the centre of mass, body axes [kg m^2]
};

/// A Roombots joint as a hinge between two bodies.
struct JointModel {
    int module = 0;           ///< module index
    int joint = 0;            ///< 0..2
    int body1 = 0;            ///< body on the P0 side
    int body2 = 0;            ///< body on the P3 side (body1 when the joint is rigid)
    Eigen::Vector3d anchor;   ///< world point on the axis at the start [m]
    Eigen::Vector3d axis;     ///< world direction at the start
    double initialAngle = 0;  ///< the joint position of the design [rad]
};

/// The compiled robot.
struct PhysicsModel {
    std::vector<BodyModel> bodies;
    std::vector<JointModel> joints;  ///< index = 3 * module + joint
    double totalMass = 0;

    /// Compiles a design: groups parts into bodies and sets up the joints. A joint j (index
    /// 3 * module + joint) with rigid[j] set is held at its design angle: its two sides are one
    /// body (the joint stays in joints, with body1 == body2). rigid may be empty: none.
    /// massScale multiplies every part's mass and inertia.
    static PhysicsModel build(const model::RobotDesign& design, const std::vector<bool>& rigid = {},
                              double massScale = 1.0);

    /// Whether joint j turns (its sides are different bodies).
    bool isHinge(size_t j) const { return joints[j].body1 != joints[j].body2; }
    /// The joints that turn: ODE's hinges.
    int hingeCount() const;

    /// Index of the body holding part `part` of module `module`.
    int bodyOf(int module, int part) const;

private:
    std::vector<std::array<int, model::kPartCount>> bodyOfPart_;
};

/// Radius of a cube's proxy sphere for part-part collisions, centred on the cube: 1 mm inside
/// the cube's faces, so cubes side by side on the lattice do not touch, and parts meet after at
/// most ~7 mm of interpenetration (the part's radius is 0.061 m) [m].
constexpr double kProxyRadius = 0.054;

/// The collision proxy of one cube (parts 0-1 or 2-3 of a module) against other cubes, in
/// every engine: a sphere of kProxyRadius at the cube's centre. The joint between the cube's
/// two parts turns about an axis through that centre, so the sphere is the same on either
/// part's body; it is on the body of the cube's first part (0 or 2). One sphere per cube, not
/// per part: two parts per cube gave four coincident contacts where two cubes touch.
struct CubeProxy {
    int module = 0;          ///< module index in the design
    int cube = 0;            ///< 0 (parts 0-1) or 1 (parts 2-3)
    int body = 0;            ///< the body it is on
    Eigen::Vector3d centre;  ///< in the body's frame [m]
};

/// Every cube's proxy, body by body in the order of their parts.
std::vector<CubeProxy> cubeProxies(const PhysicsModel& pm);

/// The pairs of cubes (module, cube: 0 or 1) that may collide, as indices into cubes: cubes
/// of different modules, not held rigidly apart (a part of one in the same body as a part of
/// the other, as the two cubes of a connection are: their centres never move relative to each
/// other).
std::vector<std::pair<size_t, size_t>> proxyPairs(const std::vector<std::pair<int, int>>& cubes,
                                                  const PhysicsModel& pm);

}  // namespace roombots::sim
