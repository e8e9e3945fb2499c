#include "sim/ode_world.h"

#include <ode/ode.h>

#include <mutex>
#include <vector>

namespace roombots::sim {

void ensureOdeThread() {
    static std::once_flag once;
    std::call_once(once, [] { dInitODE2(0); });
    thread_local bool allocated = false;
    if (!allocated) {
        dAllocateODEDataForThread(dAllocateMaskAll);
        allocated = true;
    }
}

OdeWorld::OdeWorld(const WorldSettings& settings) : settings_(settings) {
    ensureOdeThread();
    world_ = dWorldCreate();
    dWorldSetGravity(world_, 0, 0, settings_.gravity);
    dWorldSetERP(world_, settings_.erp);
    dWorldSetCFM(world_, settings_.cfm);
    space_ = dHashSpaceCreate(nullptr);
    contacts_ = dJointGroupCreate(0);
    ground_ = dCreatePlane(space_, 0, 0, 1, 0);
}

OdeWorld::~OdeWorld() {
    dJointGroupDestroy(contacts_);
    dSpaceDestroy(space_);
    dWorldDestroy(world_);
}

void OdeWorld::nearCallback(void* data, dGeomID a, dGeomID b) {
    auto* self = static_cast<OdeWorld*>(data);
    dBodyID ba = dGeomGetBody(a);
    dBodyID bb = dGeomGetBody(b);
    if (ba && bb && dAreConnectedExcluding(ba, bb, dJointTypeContact))
        return;
    std::vector<dContactGeom> geoms(static_cast<size_t>(self->settings_.maxContactsPerPair));
    const int n =
        dCollide(a, b, self->settings_.maxContactsPerPair, geoms.data(), sizeof(dContactGeom));
    for (int i = 0; i < n; ++i) {
        dContact contact{};
        contact.surface.mode = dContactApprox1;
        contact.surface.mu = self->settings_.friction;
        contact.geom = geoms[static_cast<size_t>(i)];
        dJointID j = dJointCreateContact(self->world_, self->contacts_, &contact);
        dJointAttach(j, ba, bb);
    }
    self->contactCount_ += n;
}

int OdeWorld::step(double dt) {
    contactCount_ = 0;
    dSpaceCollide(space_, this, &OdeWorld::nearCallback);
    dWorldQuickStep(world_, dt);
    dJointGroupEmpty(contacts_);
    return contactCount_;
}

}  // namespace roombots::sim
