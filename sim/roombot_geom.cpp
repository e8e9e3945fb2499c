#include "sim/roombot_geom.h"

#include "sim/part_geometry.h"

#include <ode/ode.h>

#include <mutex>

namespace roombots::sim {

namespace {

struct GeomData {
    int part;
    int module;
    double margin;  // gaps up to this count as contacts [m]
};

int classNumber = -1;

Eigen::Isometry3d poseOf(dGeomID g) {
    const dReal* p = dGeomGetPosition(g);
    const dReal* r = dGeomGetRotation(g);  // 3x4, row major
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j)
            t.linear()(i, j) = r[i * 4 + j];
        t.translation()[i] = p[i];
    }
    return t;
}

// the collider for (part, plane): normals point from the plane into the part
int collideWithPlane(dGeomID part, dGeomID plane, int flags, dContactGeom* contacts, int skip) {
    const auto* data = static_cast<const GeomData*>(dGeomGetClassData(part));
    dVector4 params;
    dGeomPlaneGetParams(plane, params);
    const Eigen::Vector3d normal(params[0], params[1], params[2]);
    std::array<PlaneContact, kMaxPlaneContacts> found;
    const int n =
        collidePartWithPlane(data->part, poseOf(part), normal, params[3], found, data->margin);
    const int max = flags & 0xffff;
    int written = 0;
    for (int i = 0; i < n && written < max; ++i) {
        dContactGeom* c =
            reinterpret_cast<dContactGeom*>(reinterpret_cast<char*>(contacts) + written * skip);
        for (int k = 0; k < 3; ++k) {
            c->pos[k] = found[static_cast<size_t>(i)].position[k];
            c->normal[k] = normal[k];
        }
        c->depth = found[static_cast<size_t>(i)].depth;
        c->g1 = part;
        c->g2 = plane;
        c->side1 = -1;
        c->side2 = -1;
        ++written;
    }
    return written;
}

dColliderFn* colliderFor(int otherClass) {
    return otherClass == dPlaneClass ? &collideWithPlane : nullptr;
}

// bound of the part: its ball
void aabb(dGeomID g, dReal box[6]) {
    const auto* data = static_cast<const GeomData*>(dGeomGetClassData(g));
    const Eigen::Vector3d c = roombotGeomBallCentre(g);
    const double r = model::kSphereRadius + data->margin;
    for (int k = 0; k < 3; ++k) {
        box[2 * k] = c[k] - r;
        box[2 * k + 1] = c[k] + r;
    }
}

}  // namespace

int roombotGeomClass() {
    static std::once_flag once;
    std::call_once(once, [] {
        dGeomClass cls{};
        cls.bytes = sizeof(GeomData);
        cls.collider = &colliderFor;
        cls.aabb = &aabb;
        cls.aabb_test = nullptr;
        cls.dtor = nullptr;
        classNumber = dCreateGeomClass(&cls);
    });
    return classNumber;
}

dGeomID createRoombotGeom(dSpaceID space, int part, int module) {
    dGeomID g = dCreateGeom(roombotGeomClass());
    auto* data = static_cast<GeomData*>(dGeomGetClassData(g));
    data->part = part;
    data->module = module;
    data->margin = 0;
    if (space)
        dSpaceAdd(space, g);
    return g;
}

int roombotGeomPart(dGeomID geom) {
    return static_cast<const GeomData*>(dGeomGetClassData(geom))->part;
}

int roombotGeomModule(dGeomID geom) {
    return static_cast<const GeomData*>(dGeomGetClassData(geom))->module;
}

Eigen::Vector3d roombotGeomBallCentre(dGeomID geom) {
    return poseOf(geom) * model::partShape(roombotGeomPart(geom)).centre;
}

void setRoombotGeomMargin(dGeomID geom, double margin) {
    static_cast<GeomData*>(dGeomGetClassData(geom))->margin = margin;
}

}  // namespace roombots::sim
