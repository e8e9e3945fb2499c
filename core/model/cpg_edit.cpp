#include "core/model/cpg_edit.h"

#include "core/cpg/gait.h"
#include "core/cpg/model_registry.h"
#include "core/cpg/network.h"
#include "core/util/error.h"

#include <QSet>
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

namespace roombots::model {

namespace {

const QString kFrequency = QStringLiteral("frequency");
const QString kStanceFrequency = QStringLiteral("stance_frequency");
const QString kSwingFrequency = QStringLiteral("swing_frequency");
const QString kWeight = QStringLiteral("weight");
const QString kCoupling = QStringLiteral("k");
const QString kLeg = QStringLiteral("leg");
// the largest servo offset a configuration file holds [deg]
constexpr double kMaxServoOffset = 1e5;

cpg::NeuronSpec* findNeuron(cpg::NetworkSpec& network, const QString& id) {
    for (cpg::NeuronSpec& n : network.neurons)
        if (n.id == id)
            return &n;
    return nullptr;
}

cpg::LinkSpec* findLink(cpg::NeuronSpec& child, const QString& from) {
    for (cpg::LinkSpec& l : child.links)
        if (l.from == from)
            return &l;
    return nullptr;
}

const cpg::ParamInfo* findInfo(const std::vector<cpg::ParamInfo>& infos, const QString& name) {
    for (const cpg::ParamInfo& info : infos)
        if (info.name == name)
            return &info;
    return nullptr;
}

EditResult noNeuron(const QString& id) {
    return EditResult::refused(QStringLiteral("there is no neuron '%1'").arg(id));
}

// the leg (0..3) a neuron is for gait templates, -1 for none
int legOf(const cpg::NeuronSpec& n) {
    const auto it = n.params.find(kLeg);
    return it == n.params.end() ? -1 : static_cast<int>(it->second.value);
}

// every parameter of the network (globals, neurons, links) with a description for messages
void forEachParam(cpg::NetworkSpec& network,
                  const std::function<void(cpg::ParamSpec&, const QString&)>& f) {
    for (auto& [name, p] : network.globals)
        f(p, QStringLiteral("cpg parameter '%1'").arg(name));
    for (cpg::NeuronSpec& n : network.neurons) {
        for (auto& [name, p] : n.params)
            f(p, QStringLiteral("neuron '%1' parameter '%2'").arg(n.id, name));
        for (cpg::LinkSpec& l : n.links)
            for (auto& [name, p] : l.params)
                f(p, QStringLiteral("link %1 -> %2 parameter '%3'").arg(l.from, n.id, name));
    }
}

// the checked spec of one parameter: closed ones keep no bounds or share group
EditResult normalizedSpec(const cpg::ParamInfo& info, cpg::ParamSpec& spec) {
    spec.share = spec.share.trimmed();
    if (!spec.open) {
        spec.min = spec.max = 0.0;
        spec.share.clear();
        return EditResult::done();
    }
    if (info.integer)
        return EditResult::refused(
            QStringLiteral("'%1' is a whole number and cannot be open for optimization")
                .arg(info.name));
    if (!(spec.min < spec.max))
        return EditResult::refused(QStringLiteral("an open parameter needs min below max"));
    if (spec.value < spec.min || spec.value > spec.max)
        return EditResult::refused(QStringLiteral("the value %1 is outside its bounds [%2, %3]")
                                       .arg(spec.value)
                                       .arg(spec.min)
                                       .arg(spec.max));
    return EditResult::done();
}

// the value and bounds of spec for its whole share group
void shareGroup(cpg::NetworkSpec& network, const cpg::ParamSpec* edited) {
    if (!edited->open || edited->share.isEmpty())
        return;
    // one dimension of the search, one value: a shared parameter set anywhere is set everywhere
    const QString share = edited->share;
    forEachParam(network, [&](cpg::ParamSpec& p, const QString&) {
        if (&p == edited || !p.open || p.share != share)
            return;
        p.min = edited->min;
        p.max = edited->max;
        p.value = edited->value;
    });
}

// the neurons sorted as the file nests them: by the depth-first position of their module
void sortInFileOrder(const RobotDesign& design, cpg::NetworkSpec& network) {
    std::map<QString, int> position;
    std::function<void(int)> visit = [&](int i) {
        position[design.modules()[static_cast<size_t>(i)].id] = static_cast<int>(position.size());
        for (int c : design.children(i))
            visit(c);
    };
    if (design.moduleCount() > 0)
        visit(0);
    std::stable_sort(network.neurons.begin(), network.neurons.end(),
                     [&](const cpg::NeuronSpec& a, const cpg::NeuronSpec& b) {
                         return position[a.module] < position[b.module];
                     });
}

// network checked, put in file order and set into design
EditResult commit(RobotDesign& design, cpg::NetworkSpec network) {
    sortInFileOrder(design, network);
    const EditResult r = checkCpg(design, network);
    if (!r.ok())
        return r;
    return design.setNetwork(network);
}

// a parameter map carried over to another model: what it knows, frequencies converted
cpg::ParamMap convertedNeuronParams(const cpg::ParamMap& params, const cpg::Model& to) {
    cpg::ParamMap out;
    for (const auto& [name, p] : params)
        if (to.neuronParamIndex(name) >= 0)
            out[name] = p;
    const auto frequency = params.find(kFrequency);
    if (frequency != params.end() && to.neuronParamIndex(kStanceFrequency) >= 0) {
        // one frequency: stance and swing take as long
        out[kStanceFrequency] = frequency->second;
        out[kSwingFrequency] = frequency->second;
    }
    const auto stance = params.find(kStanceFrequency);
    if (stance != params.end() && to.neuronParamIndex(kFrequency) >= 0) {
        // the frequency of the same period: 1/f = 1/(2 f_stance) + 1/(2 f_swing)
        cpg::ParamSpec f = stance->second;
        const auto swing = params.find(kSwingFrequency);
        if (swing != params.end() && f.value + swing->second.value > 0)
            f.value = 2 * f.value * swing->second.value / (f.value + swing->second.value);
        if (f.open)
            f.value = std::clamp(f.value, f.min, f.max);
        out[kFrequency] = f;
    }
    return out;
}

cpg::ParamMap convertedLinkParams(const cpg::ParamMap& params, const cpg::Model& to) {
    cpg::ParamMap out;
    for (const auto& [name, p] : params)
        if (to.linkParamIndex(name) >= 0)
            out[name] = p;
    // the coupling strength keeps its value under the other model's name
    const auto weight = params.find(kWeight);
    if (weight != params.end() && to.linkParamIndex(kCoupling) >= 0)
        out[kCoupling] = weight->second;
    const auto k = params.find(kCoupling);
    if (k != params.end() && to.linkParamIndex(kWeight) >= 0)
        out[kWeight] = k->second;
    return out;
}

// sets params[name] (of a neuron, or of a link when link) of network to spec, checked against
// the model's parameters of that kind, and commits network to design
EditResult setParam(RobotDesign& design, cpg::NetworkSpec& network, cpg::ParamMap& params,
                    bool link, const QString& name, const cpg::ParamSpec& spec) {
    const auto model = cpg::findModel(network.model);
    if (!model)
        return EditResult::refused(QStringLiteral("unknown CPG model '%1'").arg(network.model));
    const cpg::ParamInfo* info = findInfo(link ? model->linkParams() : model->neuronParams(), name);
    if (!info)
        return EditResult::refused(
            QStringLiteral("the %1 model has no %2 parameter '%3' (known: %4)")
                .arg(network.model, link ? QStringLiteral("link") : QStringLiteral("neuron"), name,
                     link ? model->linkParamList() : model->neuronParamList()));
    cpg::ParamSpec p = spec;
    const EditResult r = normalizedSpec(*info, p);
    if (!r.ok())
        return r;
    params[name] = p;
    shareGroup(network, &params[name]);
    return commit(design, network);
}

}  // namespace

const cpg::NeuronSpec* neuronOnJoint(const cpg::NetworkSpec& network, const QString& module,
                                     int joint) {
    for (const cpg::NeuronSpec& n : network.neurons)
        if (n.module == module && n.joint == joint)
            return &n;
    return nullptr;
}

QString newNeuronId(const RobotDesign& design, const QString& module, int joint) {
    const QString base = QStringLiteral("%1.j%2").arg(module).arg(joint);
    auto used = [&](const QString& id) {
        if (design.module(id))
            return true;
        for (const cpg::NeuronSpec& n : design.network().neurons)
            if (n.id == id)
                return true;
        return false;
    };
    QString id = base;
    for (int k = 2; used(id); ++k)
        id = QStringLiteral("%1_%2").arg(base).arg(k);
    return id;
}

cpg::ParamSpec neuronParam(const cpg::NetworkSpec& network, const cpg::NeuronSpec& neuron,
                           const cpg::ParamInfo& info) {
    const auto own = neuron.params.find(info.name);
    if (own != neuron.params.end())
        return own->second;
    cpg::ParamSpec p;
    const auto global = network.globals.find(info.name);
    p.value = global != network.globals.end() && !info.perNeuronOnly ? global->second.value
                                                                     : info.defaultValue;
    return p;
}

EditResult addNeuron(RobotDesign& design, const QString& id, const QString& module, int joint) {
    const Module* m = design.module(module);
    if (!m)
        return EditResult::refused(QStringLiteral("there is no module '%1'").arg(module));
    if (joint < 0 || joint >= kJointCount)
        return EditResult::refused(QStringLiteral("the joint must be 0, 1 or 2"));
    cpg::NetworkSpec network = design.network();
    if (const cpg::NeuronSpec* other = neuronOnJoint(network, module, joint))
        return EditResult::refused(QStringLiteral("joint %1 of module '%2' is already driven by "
                                                  "neuron '%3'")
                                       .arg(joint)
                                       .arg(module, other->id));
    if (id.isEmpty() || design.module(id) || findNeuron(network, id))
        return EditResult::refused(QStringLiteral("the id '%1' is empty or already used").arg(id));
    const auto model = cpg::findModel(network.model);
    if (!model)
        return EditResult::refused(QStringLiteral("unknown CPG model '%1'").arg(network.model));

    cpg::NeuronSpec n;
    n.id = id;
    n.module = module;
    n.joint = joint;
    n.servoOffset = m->joints[static_cast<size_t>(joint)];
    for (const cpg::ParamInfo& info : model->neuronParams()) {
        if (info.unit == cpg::ParamUnit::Degree) {
            // at rest until its amplitude is set
            n.params[info.name].value = info.defaultValue;
        } else if (info.unit == cpg::ParamUnit::Hertz) {
            // the rhythm of the network
            for (const cpg::NeuronSpec& other : network.neurons) {
                const auto it = other.params.find(info.name);
                if (it == other.params.end())
                    continue;
                if (it->second.open && !it->second.share.isEmpty())
                    n.params[info.name] = it->second;
                else
                    n.params[info.name].value = it->second.value;
                break;
            }
            if (!n.params.count(info.name) && !network.globals.count(info.name))
                n.params[info.name].value = info.defaultValue;
        }
    }
    network.neurons.push_back(n);
    return commit(design, network);
}

EditResult removeNeuron(RobotDesign& design, const QString& id) {
    cpg::NetworkSpec network = design.network();
    const auto it = std::find_if(network.neurons.begin(), network.neurons.end(),
                                 [&](const cpg::NeuronSpec& n) { return n.id == id; });
    if (it == network.neurons.end())
        return noNeuron(id);
    network.neurons.erase(it);
    for (cpg::NeuronSpec& n : network.neurons)
        n.links.erase(std::remove_if(n.links.begin(), n.links.end(),
                                     [&](const cpg::LinkSpec& l) { return l.from == id; }),
                      n.links.end());
    return commit(design, network);
}

EditResult addLink(RobotDesign& design, const QString& child, const QString& from) {
    cpg::NetworkSpec network = design.network();
    cpg::NeuronSpec* c = findNeuron(network, child);
    if (!c)
        return noNeuron(child);
    if (!findNeuron(network, from))
        return noNeuron(from);
    if (child == from)
        return EditResult::refused(QStringLiteral("a neuron cannot be linked to itself"));
    if (findLink(*c, from))
        return EditResult::refused(
            QStringLiteral("there is already a link %1 \u2192 %2").arg(from, child));
    const auto model = cpg::findModel(network.model);
    if (!model)
        return EditResult::refused(QStringLiteral("unknown CPG model '%1'").arg(network.model));
    cpg::LinkSpec link;
    link.from = from;
    for (const cpg::ParamInfo& info : model->linkParams())
        link.params[info.name].value = info.defaultValue;
    c->links.push_back(link);
    return commit(design, network);
}

EditResult removeLink(RobotDesign& design, const QString& child, const QString& from) {
    cpg::NetworkSpec network = design.network();
    cpg::NeuronSpec* c = findNeuron(network, child);
    if (!c)
        return noNeuron(child);
    const auto it = std::find_if(c->links.begin(), c->links.end(),
                                 [&](const cpg::LinkSpec& l) { return l.from == from; });
    if (it == c->links.end())
        return EditResult::refused(
            QStringLiteral("there is no link %1 \u2192 %2").arg(from, child));
    c->links.erase(it);
    return commit(design, network);
}

EditResult setNeuronParam(RobotDesign& design, const QString& id, const QString& name,
                          const cpg::ParamSpec& spec) {
    cpg::NetworkSpec network = design.network();
    cpg::NeuronSpec* n = findNeuron(network, id);
    if (!n)
        return noNeuron(id);
    return setParam(design, network, n->params, false, name, spec);
}

EditResult setNeuronServo(RobotDesign& design, const QString& id, double sign, double servoOffset) {
    cpg::NetworkSpec network = design.network();
    cpg::NeuronSpec* n = findNeuron(network, id);
    if (!n)
        return noNeuron(id);
    if (sign != 1.0 && sign != -1.0)
        return EditResult::refused(QStringLiteral("the sign must be 1 or -1"));
    if (!std::isfinite(servoOffset) || std::abs(servoOffset) > kMaxServoOffset)
        return EditResult::refused(
            QStringLiteral("the servo offset must be a number of degrees in [-%1, %1]")
                .arg(kMaxServoOffset));
    n->sign = sign;
    n->servoOffset = servoOffset;
    return commit(design, network);
}

EditResult setLinkParam(RobotDesign& design, const QString& child, const QString& from,
                        const QString& name, const cpg::ParamSpec& spec) {
    cpg::NetworkSpec network = design.network();
    cpg::NeuronSpec* c = findNeuron(network, child);
    cpg::LinkSpec* link = c ? findLink(*c, from) : nullptr;
    if (!link)
        return EditResult::refused(QStringLiteral("there is no such link"));
    return setParam(design, network, link->params, true, name, spec);
}

EditResult setCpgModel(RobotDesign& design, const QString& name) {
    const auto to = cpg::findModel(name);
    if (!to)
        return EditResult::refused(QStringLiteral("unknown CPG model '%1' (known: %2)")
                                       .arg(name, cpg::modelNames().join(QStringLiteral(", "))));
    cpg::NetworkSpec network = design.network();
    if (network.model == name)
        return EditResult::done();
    network.model = name;
    network.globals = convertedNeuronParams(network.globals, *to);
    for (const cpg::ParamInfo& info : to->neuronParams())
        if (info.perNeuronOnly)
            network.globals.erase(info.name);
    for (cpg::NeuronSpec& n : network.neurons) {
        n.params = convertedNeuronParams(n.params, *to);
        for (cpg::LinkSpec& l : n.links)
            l.params = convertedLinkParams(l.params, *to);
    }
    return commit(design, network);
}

EditResult setCpgGait(RobotDesign& design, const QString& gait) {
    cpg::NetworkSpec network = design.network();
    if (!gait.isEmpty() && !cpg::gaitNames().contains(gait))
        return EditResult::refused(QStringLiteral("unknown gait '%1' (known: %2)")
                                       .arg(gait, cpg::gaitNames().join(QStringLiteral(", "))));
    network.gait = gait;
    if (!gait.isEmpty()) {
        // the template couples the legs: their own links go
        QSet<QString> legs;
        for (const cpg::NeuronSpec& n : network.neurons)
            if (legOf(n) >= 0)
                legs.insert(n.id);
        for (cpg::NeuronSpec& n : network.neurons)
            if (legs.contains(n.id))
                n.links.erase(
                    std::remove_if(n.links.begin(), n.links.end(),
                                   [&](const cpg::LinkSpec& l) { return legs.contains(l.from); }),
                    n.links.end());
    }
    return commit(design, network);
}

EditResult setCpgNetwork(RobotDesign& design, const cpg::NetworkSpec& network) {
    return commit(design, network);
}

EditResult checkCpg(const RobotDesign& design, const cpg::NetworkSpec& network) {
    // neurons on joints of the design, with ids of their own
    QSet<QString> ids;
    QSet<QPair<QString, int>> joints;
    for (const cpg::NeuronSpec& n : network.neurons) {
        if (n.id.isEmpty() || ids.contains(n.id) || design.module(n.id))
            return EditResult::refused(
                QStringLiteral("the neuron id '%1' is empty or already used").arg(n.id));
        ids.insert(n.id);
        if (!design.module(n.module))
            return EditResult::refused(
                QStringLiteral("neuron '%1' drives a joint of unknown module '%2'")
                    .arg(n.id, n.module));
        if (joints.contains({n.module, n.joint}))
            return EditResult::refused(QStringLiteral("joint %1 of module '%2' has two neurons")
                                           .arg(n.joint)
                                           .arg(n.module));
        joints.insert({n.module, n.joint});
    }

    // open parameters: bounds around the value, one pair of bounds per share group
    cpg::NetworkSpec copy = network;
    QString problem;
    std::map<QString, std::pair<double, double>> bounds;
    forEachParam(copy, [&](cpg::ParamSpec& p, const QString& what) {
        if (!problem.isEmpty() || !p.open)
            return;
        if (!(p.min < p.max))
            problem = QStringLiteral("%1: an open parameter needs min below max").arg(what);
        else if (p.value < p.min || p.value > p.max)
            problem = QStringLiteral("%1: the value %2 is outside its bounds [%3, %4]")
                          .arg(what)
                          .arg(p.value)
                          .arg(p.min)
                          .arg(p.max);
        else if (!p.share.isEmpty()) {
            const auto it = bounds.find(p.share);
            if (it == bounds.end())
                bounds[p.share] = {p.min, p.max};
            else if (it->second != std::make_pair(p.min, p.max))
                problem = QStringLiteral("%1: share group '%2' has bounds [%3, %4] elsewhere")
                              .arg(what, p.share)
                              .arg(it->second.first)
                              .arg(it->second.second);
        }
    });
    if (!problem.isEmpty())
        return EditResult::refused(problem);

    // the network builds for its model
    try {
        const cpg::Network built(network);
    } catch (const Error& e) {
        return EditResult::refused(e.message());
    }
    return EditResult::done();
}

}  // namespace roombots::model
