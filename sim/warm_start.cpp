#include "sim/warm_start.h"

#include "sim/ode_world.h"

#include <Eigen/Geometry>

namespace roombots::sim {

HingeWarmStart::HingeWarmStart(const std::vector<dJointID>& hinges) : hinges_(hinges.size()) {
    for (size_t i = 0; i < hinges.size(); ++i) {
        hinges_[i].joint = hinges[i];
        dJointSetFeedback(hinges[i], &hinges_[i].feedback);
    }
}

void HingeWarmStart::apply() {
    for (Hinge& h : hinges_) {
        const dBodyID b1 = dJointGetBody(h.joint, 0), b2 = dJointGetBody(h.joint, 1);
        dVector3 a1, a2, axis;
        dJointGetHingeAnchor(h.joint, a1);
        dJointGetHingeAnchor2(h.joint, a2);
        dJointGetHingeAxis(h.joint, axis);
        h.r1 = vectorFromOde(a1) - vectorFromOde(dBodyGetPosition(b1));
        h.axis = vectorFromOde(axis);
        h.rotation1 = rotationFromOde(dBodyGetRotation(b1));
        // the hinge's rows act on body 1 as the force f at anchor 1 and a torque t perpendicular
        // to the axis, on body 2 as -f at anchor 2 and -t
        const Eigen::Vector3d f = h.rotation1 * h.force;
        const Eigen::Vector3d t = h.rotation1 * h.torque;
        const Eigen::Vector3d t1 = h.r1.cross(f) + t;
        dBodyAddForce(b1, f.x(), f.y(), f.z());
        dBodyAddTorque(b1, t1.x(), t1.y(), t1.z());
        if (b2) {
            const Eigen::Vector3d t2 =
                -(vectorFromOde(a2) - vectorFromOde(dBodyGetPosition(b2))).cross(f) - t;
            dBodyAddForce(b2, -f.x(), -f.y(), -f.z());
            dBodyAddTorque(b2, t2.x(), t2.y(), t2.z());
        }
    }
}

void HingeWarmStart::update() {
    for (Hinge& h : hinges_) {
        // body 1's feedback torque is r1 x f, plus the rows' torque, plus the motor's along
        // the axis, which stays with the solver
        const Eigen::Vector3d f = vectorFromOde(h.feedback.f1);
        Eigen::Vector3d t = vectorFromOde(h.feedback.t1) - h.r1.cross(f);
        t -= t.dot(h.axis) * h.axis;
        h.force += h.rotation1.transpose() * f;
        h.torque += h.rotation1.transpose() * t;
    }
}

void HingeWarmStart::held(Held& h) const {
    h.force.clear();
    h.torque.clear();
    for (const Hinge& hinge : hinges_) {
        h.force.push_back(hinge.force);
        h.torque.push_back(hinge.torque);
    }
}

void HingeWarmStart::restore(const Held& held) {
    for (size_t i = 0; i < hinges_.size() && i < held.force.size(); ++i) {
        hinges_[i].force = held.force[i];
        hinges_[i].torque = held.torque[i];
    }
}

Eigen::Vector3d HingeWarmStart::force(size_t i) const {
    return hinges_[i].rotation1 * hinges_[i].force;
}

Eigen::Vector3d HingeWarmStart::torque(size_t i) const {
    return hinges_[i].rotation1 * hinges_[i].torque;
}

}  // namespace roombots::sim
