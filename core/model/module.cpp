#include "core/model/module.h"

#include <cmath>

namespace roombots::model {

namespace {

using Eigen::Vector3d;

struct FaceInfo {
    const char* name;
    int part;
    int half;
    Vector3d normal;
};

const std::array<FaceInfo, kFaceCount>& faceTable() {
    static const std::array<FaceInfo, kFaceCount> table = {{
        {"A-x", 0, 0, -Vector3d::UnitX()},
        {"A-y", 0, 0, -Vector3d::UnitY()},
        {"A-z", 0, 0, -Vector3d::UnitZ()},
        {"A+y", 1, 0, Vector3d::UnitY()},
        {"A+z", 1, 0, Vector3d::UnitZ()},
        {"B-y", 2, 1, -Vector3d::UnitY()},
        {"B+z", 2, 1, Vector3d::UnitZ()},
        {"B+x", 3, 1, Vector3d::UnitX()},
        {"B+y", 3, 1, Vector3d::UnitY()},
        {"B-z", 3, 1, -Vector3d::UnitZ()},
    }};
    return table;
}

const FaceInfo& info(Face face) {
    return faceTable()[static_cast<size_t>(face)];
}

}  // namespace

double flatDiskRadius() {
    return std::sqrt(kSphereRadius * kSphereRadius - kHalfEdge * kHalfEdge);
}

const std::array<Face, kFaceCount>& allFaces() {
    static const std::array<Face, kFaceCount> faces = {Face::AmX, Face::AmY, Face::AmZ, Face::ApY,
                                                       Face::ApZ, Face::BmY, Face::BpZ, Face::BpX,
                                                       Face::BpY, Face::BmZ};
    return faces;
}

QString faceName(Face face) {
    return QString::fromLatin1(info(face).name);
}

std::optional<Face> faceFromName(const QString& name) {
    for (Face f : allFaces())
        if (name == QLatin1String(info(f).name))
            return f;
    return std::nullopt;
}

int partOfFace(Face face) {
    return info(face).part;
}

int halfOfFace(Face face) {
    return info(face).half;
}

Vector3d halfCentre(int half) {
    return Vector3d((half == 0 ? -1 : 1) * kHalfEdge, 0, 0);
}

const Eigen::Isometry3d& faceFrame(Face face) {
    static const std::array<Eigen::Isometry3d, kFaceCount> frames = [] {
        std::array<Eigen::Isometry3d, kFaceCount> result;
        for (Face f : allFaces()) {
            const FaceInfo& fi = info(f);
            // reference direction: +z for x and y faces, +-x for z faces (mirrored on B)
            Vector3d ref = Vector3d::UnitZ();
            if (std::abs(fi.normal.z()) > 0.5)
                ref = (fi.half == 0 ? 1.0 : -1.0) * Vector3d::UnitX();
            Eigen::Matrix3d r;
            r.col(0) = ref;
            r.col(1) = fi.normal.cross(ref);
            r.col(2) = fi.normal;
            Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
            t.linear() = r;
            t.translation() = halfCentre(fi.half) + kHalfEdge * fi.normal;
            result[static_cast<size_t>(f)] = t;
        }
        return result;
    }();
    return frames[static_cast<size_t>(face)];
}

const JointAxis& jointAxis(int joint) {
    static const std::array<JointAxis, kJointCount> axes = {{
        // J0: cube A's body diagonal towards P1's corner (+,+,+)
        {halfCentre(0), Vector3d(1, 1, 1).normalized()},
        // J1: the long axis, between the cubes
        {Vector3d::Zero(), Vector3d::UnitX()},
        // J2: cube B's body diagonal towards P2's corner (-,-,+), the image of J0's axis under
        // the module's 180-degree turn about z; so that turn maps joints (q0, q1, q2) of a
        // module onto (-q2, q1, -q0) of the turned module
        {halfCentre(1), Vector3d(-1, -1, 1).normalized()},
    }};
    return axes[static_cast<size_t>(joint)];
}

Eigen::Isometry3d jointTransform(int joint, double angle) {
    const JointAxis& axis = jointAxis(joint);
    // J0 turns P0 (the P0 side) by +angle about the outward axis -direction: relative to P0,
    // P1 turns by +angle about +direction. J1 and J2 turn the P3 side by +angle.
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translate(axis.point);
    t.rotate(Eigen::AngleAxisd(angle, axis.direction));
    t.translate(-axis.point);
    return t;
}

const PartShape& partShape(int part) {
    static const std::array<PartShape, kPartCount> shapes = [] {
        const Vector3d n0 = Vector3d(1, 1, 1).normalized();
        const Vector3d n2 = Vector3d(-1, -1, 1).normalized();
        const Vector3d x = Vector3d::UnitX(), y = Vector3d::UnitY(), z = Vector3d::UnitZ();
        std::array<PartShape, kPartCount> s;
        s[0] = {halfCentre(0), -n0, {-x, -y, -z}};
        s[1] = {halfCentre(0), n0, {x, y, z}};
        s[2] = {halfCentre(1), n2, {-x, -y, z}};
        s[3] = {halfCentre(1), -n2, {x, y, -z}};
        return s;
    }();
    return shapes[static_cast<size_t>(part)];
}

}  // namespace roombots::model
