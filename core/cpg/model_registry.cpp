#include "core/cpg/model_registry.h"

#include "core/cpg/hopf_oscillator.h"
#include "core/cpg/phase_oscillator.h"
#include "core/util/error.h"

#include <map>
#include <mutex>

namespace roombots::cpg {

namespace {

struct Registry {
    // the built-in models: one line per model
    Registry() {
        add(std::make_shared<PhaseOscillatorModel>());
        add(std::make_shared<HopfOscillatorModel>());
    }
    void add(std::shared_ptr<const Model> m) { models.emplace(m->name(), std::move(m)); }

    std::mutex mutex;
    std::map<QString, std::shared_ptr<const Model>> models;
};

Registry& registry() {
    static Registry r;
    return r;
}

}  // namespace

std::shared_ptr<const Model> findModel(const QString& name) {
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    const auto it = r.models.find(name);
    return it == r.models.end() ? nullptr : it->second;
}

std::shared_ptr<const Model> modelByName(const QString& name) {
    if (auto m = findModel(name))
        return m;
    throw Error(QStringLiteral("unknown CPG model '%1' (known models: %2)")
                    .arg(name, modelNames().join(QStringLiteral(", "))));
}

QStringList modelNames() {
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    QStringList names;
    for (const auto& [name, model] : r.models)
        names << name;
    return names;
}

void registerModel(std::shared_ptr<const Model> model) {
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    const QString name = model->name();
    if (!r.models.emplace(name, std::move(model)).second)
        throw Error(QStringLiteral("a CPG model named '%1' is already registered").arg(name));
}

}  // namespace roombots::cpg
