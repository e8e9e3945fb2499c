#include "sim/mujoco_model.h"

#include "core/util/error.h"
#include "sim/export/exporters.h"

#include <mujoco/mujoco.h>

#include <QCryptographicHash>
#include <algorithm>
#include <cstring>
#include <limits>
#include <list>
#include <mutex>

namespace roombots::sim {

namespace {

// MuJoCo's warnings go to a log file in the working directory by default; a simulation reports
// what matters itself (MujocoWorld::step)
void ignoreWarning(const char*) {}

struct ModelDeleter {
    void operator()(mjModel* m) const { mj_deleteModel(m); }
};

// the inverse effective mass of a contact of geom g (with the world's floor: the world's is 0)
double inverseWeight(const mjModel* m, int g) {
    return m->body_invweight0[2 * m->geom_bodyid[g]];
}

// a contact's direct solref (-K, -C) as MuJoCo's (-k, -b) for inverse weight w, within what
// the explicit step h integrates, and its impedance (solimp's first two) for friction creep
void mapContact(mjtNum* solref, mjtNum* solimp, double w, double h, double creep) {
    const double stiffness = -solref[0], damping = -solref[1];
    solref[0] = -std::min(stiffness * w, kMujocoMaxContactStiffness / (h * h));
    solref[1] = -std::min(damping * w, kMujocoMaxContactDamping / h);
    const double d =
        std::clamp(1 - creep * -solref[1] / w, kMujocoMinImpedance, kMujocoMaxImpedance);
    solimp[0] = solimp[1] = d;
}

// the file's friction creep, which the MJCF text holds as a custom numeric
double frictionCreep(const mjModel* m) {
    const int id = mj_name2id(m, mjOBJ_NUMERIC, kMjcfFrictionCreep);
    return id >= 0 ? m->numeric_data[m->numeric_adr[id]] : model::kFrictionCreep;
}

// the file's spring and damper (solref "-K -C", direct) mapped on every contact of m
void mapContacts(mjModel* m) {
    const double h = m->opt.timestep, creep = frictionCreep(m);
    for (int g = 0; g < m->ngeom; ++g)
        if (m->geom_solref[2 * g] < 0 && m->geom_bodyid[g] > 0)
            mapContact(m->geom_solref + 2 * g, m->geom_solimp + mjNIMP * g, inverseWeight(m, g), h,
                       creep);
    for (int p = 0; p < m->npair; ++p)
        if (m->pair_solref[2 * p] < 0)
            mapContact(m->pair_solref + 2 * p, m->pair_solimp + mjNIMP * p,
                       inverseWeight(m, m->pair_geom1[p]) + inverseWeight(m, m->pair_geom2[p]), h,
                       creep);
}

std::shared_ptr<const mjModel_> compiled(const QByteArray& xml) {
    static std::mutex mutex;
    static std::list<std::pair<QByteArray, std::shared_ptr<const mjModel_>>> cache;  // recent first
    constexpr size_t kCached = 8;
    const QByteArray key = QCryptographicHash::hash(xml, QCryptographicHash::Sha256);
    std::lock_guard<std::mutex> lock(mutex);
    static const bool once = [] {
        mju_user_warning = ignoreWarning;
        return true;
    }();
    Q_UNUSED(once);
    for (auto it = cache.begin(); it != cache.end(); ++it)
        if (it->first == key) {
            cache.splice(cache.begin(), cache, it);
            return cache.front().second;
        }
    // compiled from memory: a virtual file system holding the one file
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    const char* name = "roombots.xml";
    if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
        throw Error(QStringLiteral("MuJoCo: cannot hold the robot's model in memory"));
    const int index = mj_findFileVFS(vfs.get(), name);
    std::memcpy(vfs->filedata[index], xml.constData(), static_cast<size_t>(xml.size()));
    char error[1000] = "";
    mjModel* m = mj_loadXML(name, vfs.get(), error, sizeof error);
    mj_deleteVFS(vfs.get());
    if (!m)
        throw Error(QStringLiteral("MuJoCo cannot compile the robot's model: %1")
                        .arg(QString::fromLocal8Bit(error)));
    mapContacts(m);
    cache.emplace_front(key, std::shared_ptr<const mjModel_>(m, ModelDeleter()));
    if (cache.size() > kCached)
        cache.pop_back();
    return cache.front().second;
}

bool isPart(const mjModel* m, int g) {
    return m->geom_bodyid[g] > 0 && m->geom_type[g] == mjGEOM_MESH;
}

}  // namespace

std::shared_ptr<const mjModel_> mujocoModel(const model::RobotConfig& config) {
    return compiled(mjcfText(config));
}

MujocoContactMap mujocoContactParameters(const model::RobotConfig& config) {
    const std::shared_ptr<const mjModel_> model = mujocoModel(config);
    const mjModel* m = model.get();
    MujocoContactMap out;
    for (int g = 0; g < m->ngeom; ++g)
        if (isPart(m, g))
            out[QString::fromUtf8(mj_id2name(m, mjOBJ_GEOM, g))] = {
                -m->geom_solref[2 * g], -m->geom_solref[2 * g + 1], m->geom_solimp[mjNIMP * g]};
    for (int p = 0; p < m->npair; ++p)
        out[QStringLiteral("pair:%1").arg(p)] = {-m->pair_solref[2 * p], -m->pair_solref[2 * p + 1],
                                                 m->pair_solimp[mjNIMP * p]};
    return out;
}

MujocoContactLimits mujocoContactLimits(const model::RobotConfig& config) {
    const std::shared_ptr<const mjModel_> model = mujocoModel(config);
    const mjModel* m = model.get();
    const double h = m->opt.timestep;
    double w = 0;
    MujocoContactLimits out;
    for (int g = 0; g < m->ngeom; ++g)
        if (isPart(m, g) && inverseWeight(m, g) > w) {
            w = inverseWeight(m, g);
            out.body = QString::fromUtf8(mj_id2name(m, mjOBJ_GEOM, g));
        }
    if (w > 0) {
        out.stiffness = kMujocoMaxContactStiffness / (h * h * w);
        out.damping = kMujocoMaxContactDamping / (h * w);
    }
    out.creep = std::numeric_limits<double>::infinity();
    for (int g = 0; g < m->ngeom; ++g)
        if (isPart(m, g) && m->geom_solref[2 * g + 1] < 0)
            out.creep = std::min(out.creep, (1 - kMujocoMinImpedance) * inverseWeight(m, g) /
                                                -m->geom_solref[2 * g + 1]);
    return out;
}

}  // namespace roombots::sim
