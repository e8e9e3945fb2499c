#pragma once
// The Roombots module: geometry, parts, joints and connector faces (core/model/README.md).
// All lengths in metres, angles in radians, masses in kilograms. See core/model/README.md
// for the axis and sign conventions, with a picture.

#include <Eigen/Geometry>
#include <QString>
#include <array>
#include <optional>

namespace roombots::model {

// physical constants of one module, in one place
constexpr double kEdge = 0.110;                ///< cube (half-module) edge a [m]
constexpr double kHalfEdge = kEdge / 2;        ///< distance from a cube centre to its faces [m]
constexpr double kSphereRadius = 0.061;        ///< radius of the sphere each part is cut from [m]
constexpr double kModuleMass = 1.4;            ///< mass of a module [kg]
constexpr double kPartMass = kModuleMass / 4;  ///< mass of one of the 4 parts [kg]
constexpr double kServoMaxSpeed = 2.618;       ///< servo speed limit, 25 rpm [rad/s]
/// radius of the flat disk where a cube face plane cuts a part's sphere [m] (about 0.0264)
double flatDiskRadius();

constexpr int kPartCount = 4;   ///< parts P0..P3 per module, in chain order
constexpr int kJointCount = 3;  ///< joints J0 (P0-P1), J1 (P1-P2), J2 (P2-P3)
constexpr int kFaceCount = 10;  ///< connector faces per module

/// The 10 connector faces, named by half-module (A at -x, B at +x) and outward normal.
/// Ordered by the part that carries them: P0: A-x A-y A-z; P1: A+y A+z; P2: B-y B+z;
/// P3: B+x B+y B-z. (A+x and B-x face each other inside the module: they are no connectors.)
enum class Face : int { AmX, AmY, AmZ, ApY, ApZ, BmY, BpZ, BpX, BpY, BmZ };

/// All faces in enum order.
const std::array<Face, kFaceCount>& allFaces();

/// Stable name of a face, as used in files and the user interface: "A-x", "B+z", ...
QString faceName(Face face);

/// The face called name, or nothing when no face has that name.
std::optional<Face> faceFromName(const QString& name);

/// Index (0..3) of the part that carries face.
int partOfFace(Face face);

/// 0 for half-module A, 1 for B.
int halfOfFace(Face face);

/// The frame of a face in the module's rest frame (all joints at zero): origin at the face
/// centre, z along the outward normal, x along the face's reference direction (the direction
/// rotation 0 aligns). Reference directions: +z for x and y faces; +x for A's z faces and -x
/// for B's z faces, so that the 180-degree turn about the module's z axis maps every face
/// frame of A onto the corresponding frame of B.
const Eigen::Isometry3d& faceFrame(Face face);

/// The rotation axis of a joint in the module's rest frame: a point on it and its unit
/// direction. A positive angle turns the part on the P3 side of the joint counter-clockwise
/// (right hand) about the direction, relative to the part on the P0 side.
struct JointAxis {
    Eigen::Vector3d point;
    Eigen::Vector3d direction;
};
const JointAxis& jointAxis(int joint);

/// The motion of part joint+1 relative to part joint when the joint is at angle [rad],
/// in rest-frame coordinates.
Eigen::Isometry3d jointTransform(int joint, double angle);

/// The shape of a part: the points p with |p - centre| <= kSphereRadius,
/// (p - centre).cut >= 0 (the half-sphere on the side of cut) and
/// (p - centre).faceNormal[k] <= kHalfEdge for its three cube faces.
struct PartShape {
    Eigen::Vector3d centre;  ///< centre of the cube (and sphere) the part is cut from
    Eigen::Vector3d cut;     ///< unit normal of the diagonal cut plane, pointing into the part
    std::array<Eigen::Vector3d, 3> faceNormals;  ///< outward normals of its three flat faces
};
/// Shape of part 0..3 in the module's rest frame.
const PartShape& partShape(int part);

/// Centre of half-module 0 (A) or 1 (B) in the module's rest frame.
Eigen::Vector3d halfCentre(int half);

}  // namespace roombots::model
