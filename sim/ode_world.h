#pragma once
// OdeWorld: owns one ODE world, its collision space, the ground plane and the contact group.
// One OdeWorld per evaluation, so evaluations can run in parallel threads.

#include <cstddef>

struct dxWorld;
struct dxSpace;
struct dxJointGroup;
struct dxGeom;
struct dxBody;

namespace roombots::sim {

/// Physical settings of a world. SI units.
struct WorldSettings {
    double gravity = -9.81;  ///< m/s^2 along z
    double friction = 1.0;   ///< Coulomb coefficient between any two surfaces
    double erp = 0.2;        ///< error reduction parameter
    double cfm = 1e-5;       ///< constraint force mixing
    int maxContactsPerPair = 8;
};

/// Makes sure ODE is initialised and this thread has its collision data; call once per
/// thread before touching ODE (OdeWorld's constructor does it).
void ensureOdeThread();

class OdeWorld {
public:
    explicit OdeWorld(const WorldSettings& settings = {});
    ~OdeWorld();
    OdeWorld(const OdeWorld&) = delete;
    OdeWorld& operator=(const OdeWorld&) = delete;

    dxWorld* world() const { return world_; }
    dxSpace* space() const { return space_; }
    dxGeom* ground() const { return ground_; }

    /// Collides, steps by dt seconds, clears contacts. Returns the contacts created.
    int step(double dt);

    const WorldSettings& settings() const { return settings_; }

private:
    static void nearCallback(void* data, dxGeom* a, dxGeom* b);

    WorldSettings settings_;
    dxWorld* world_ = nullptr;
    dxSpace* space_ = nullptr;
    dxJointGroup* contacts_ = nullptr;
    dxGeom* ground_ = nullptr;
    int contactCount_ = 0;
};

}  // namespace roombots::sim
