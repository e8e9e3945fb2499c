#include "core/cpg/network.h"

#include "core/cpg/model_registry.h"
#include "core/util/error.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace roombots::cpg {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

QString neuronPrefix(const QString& id) {
    return QStringLiteral("neuron '%1': ").arg(id);
}

QString legName(int leg) {
    static const char* names[] = {"LF", "RF", "LH", "RH"};
    return QString::fromLatin1(names[leg]);
}

// value of parameter `info` in configuration units: neuron value, else global, else default
double specValue(const ParamInfo& info, const ParamMap& own, const ParamMap* globals) {
    const auto it = own.find(info.name);
    if (it != own.end())
        return it->second.value;
    if (globals && !info.perNeuronOnly) {
        const auto g = globals->find(info.name);
        if (g != globals->end())
            return g->second.value;
    }
    return info.defaultValue;
}

// rejects unknown names and bad values of one parameter map; `where` prefixes the message
void checkParamMap(const ParamMap& map, const std::vector<ParamInfo>& infos, const Model& model,
                   const QString& where, const QString& kind, const QString& known,
                   const QString& subject = QString()) {
    for (const auto& [name, spec] : map) {
        const ParamInfo* info = nullptr;
        for (const ParamInfo& p : infos)
            if (p.name == name)
                info = &p;
        if (!info)
            throw Error(QStringLiteral("%1unknown %2 parameter '%3' for model '%4' (known: %5)")
                            .arg(where, kind, name, model.name(), known),
                        subject);
        const QString problem = checkParamValue(*info, spec.value);
        if (!problem.isEmpty())
            throw Error(QStringLiteral("%1%2 %3").arg(where, name, problem), subject);
    }
}

}  // namespace

Network::Network(const NetworkSpec& spec, const NetworkSettings& settings)
    : model_(modelByName(spec.model)), settings_(settings), stride_(model_->stateSize()) {
    if (settings_.substeps > kMaxSubsteps)
        throw Error(QStringLiteral("CPG sub-steps must be at most %1, got %2")
                        .arg(kMaxSubsteps)
                        .arg(settings_.substeps));
    const Model& m = *model_;
    const std::vector<ParamInfo>& neuronInfos = m.neuronParams();
    const std::vector<ParamInfo>& linkInfos = m.linkParams();
    const QString neuronKnown = m.neuronParamList();
    const QString linkKnown = m.linkParamList();

    // globals: any neuron parameter that is not per-neuron only
    checkParamMap(spec.globals, neuronInfos, m, QStringLiteral("global parameter: "),
                  QStringLiteral("neuron"), neuronKnown);
    for (const ParamInfo& info : neuronInfos)
        if (info.perNeuronOnly && spec.globals.count(info.name))
            throw Error(QStringLiteral("global parameter: '%1' can only be given per neuron")
                            .arg(info.name));

    // ids: non-empty and unique
    const int n = int(spec.neurons.size());
    index_.reserve(n);
    for (int i = 0; i < n; ++i) {
        const QString& id = spec.neurons[size_t(i)].id;
        if (id.isEmpty())
            throw Error(QStringLiteral("neuron #%1 has an empty id").arg(i + 1));
        if (index_.contains(id))
            throw Error(QStringLiteral("%1the id is used by two neurons").arg(neuronPrefix(id)),
                        id);
        index_.insert(id, i);
    }

    // neurons: joint, servo mapping and resolved parameters in SI
    neurons_.resize(size_t(n));
    const int legIndex = m.neuronParamIndex(QStringLiteral("leg"));
    for (int i = 0; i < n; ++i) {
        const NeuronSpec& ns = spec.neurons[size_t(i)];
        const QString where = neuronPrefix(ns.id);
        Neuron& neuron = neurons_[size_t(i)];
        neuron.id = ns.id;
        neuron.module = ns.module;
        if (ns.joint < 0 || ns.joint > 2)
            throw Error(where + QStringLiteral("joint must be 0, 1 or 2, got %1").arg(ns.joint),
                        ns.id);
        neuron.joint = ns.joint;
        if (!std::isfinite(ns.sign) || ns.sign == 0.0)
            throw Error(
                where +
                    QStringLiteral("sign must be a non-zero number (1 or -1), got %1").arg(ns.sign),
                ns.id);
        neuron.sign = ns.sign;
        if (!std::isfinite(ns.servoOffset))
            throw Error(where + QStringLiteral("servo offset must be a finite number, got %1")
                                    .arg(ns.servoOffset),
                        ns.id);
        neuron.servoOffset = ns.servoOffset * toSiFactor(ParamUnit::Degree);
        checkParamMap(ns.params, neuronInfos, m, where, QStringLiteral("neuron"), neuronKnown,
                      ns.id);
        neuron.param.neuron = i;
        neuron.param.values.resize(neuronInfos.size());
        for (size_t k = 0; k < neuronInfos.size(); ++k)
            neuron.param.values[k] = specValue(neuronInfos[k], ns.params, &spec.globals) *
                                     toSiFactor(neuronInfos[k].unit);
        // leg assignment for gait templates
        if (legIndex >= 0) {
            const int leg = int(neuron.param.values[size_t(legIndex)]);
            if (leg >= 0) {
                if (legs_[size_t(leg)] >= 0)
                    throw Error(
                        where + QStringLiteral("leg %1 (%2) is already neuron '%3'")
                                    .arg(leg)
                                    .arg(legName(leg), spec.neurons[size_t(legs_[size_t(leg)])].id),
                        ns.id);
                legs_[size_t(leg)] = i;
            }
            neuron.leg = leg;
        }
    }

    // links: known parent, no self link, no duplicate, valid values
    for (int i = 0; i < n; ++i) {
        const NeuronSpec& ns = spec.neurons[size_t(i)];
        Neuron& neuron = neurons_[size_t(i)];
        neuron.links.reserve(ns.links.size());
        for (const LinkSpec& ls : ns.links) {
            const int from = indexOf(ls.from);
            if (from < 0)
                throw Error(neuronPrefix(ns.id) +
                                QStringLiteral("link from unknown neuron '%1'").arg(ls.from),
                            ns.id);
            const QString where =
                neuronPrefix(ns.id) + QStringLiteral("link from '%1': ").arg(ls.from);
            if (from == i)
                throw Error(where + QStringLiteral("a neuron cannot be linked to itself"), ns.id);
            for (const Link& other : neuron.links)
                if (other.from == from)
                    throw Error(where + QStringLiteral("there are two links from that neuron"),
                                ns.id);
            if (!spec.gait.isEmpty() && neuron.leg >= 0 && neurons_[size_t(from)].leg >= 0)
                throw Error(where + QStringLiteral("links between legs come from the gait '%1'; "
                                                   "remove this link or the gait")
                                        .arg(spec.gait),
                            ns.id);
            checkParamMap(ls.params, linkInfos, m, where, QStringLiteral("link"), linkKnown, ns.id);
            Link link;
            link.from = from;
            link.to = i;
            link.values.resize(linkInfos.size());
            for (size_t k = 0; k < linkInfos.size(); ++k)
                link.values[k] =
                    specValue(linkInfos[k], ls.params, nullptr) * toSiFactor(linkInfos[k].unit);
            neuron.links.push_back(std::move(link));
        }
    }

    // work arrays, initial state, all neurons local
    const size_t size = size_t(n) * size_t(stride_);
    state_.resize(size);
    start_.resize(size);
    stage_.resize(size);
    slope_.resize(size);
    sum_.resize(size);
    local_.resize(size_t(n));
    isLocal_.assign(size_t(n), 1);
    for (int i = 0; i < n; ++i)
        local_[size_t(i)] = i;
    reset();

    // gait template between the leg neurons
    if (!spec.gait.isEmpty()) {
        const Gait& gait = gaitByName(spec.gait);
        setGait(gait);
    }
}

int Network::indexOf(const QString& module, int joint) const {
    for (int i = 0; i < neuronCount(); ++i)
        if (neurons_[size_t(i)].joint == joint && neurons_[size_t(i)].module == module)
            return i;
    return -1;
}

int Network::neuronIndex(const QString& id) const {
    const int i = indexOf(id);
    if (i < 0)
        throw Error(QStringLiteral("there is no neuron '%1' in the network").arg(id));
    return i;
}

void Network::checkIndex(int i, const char* what) const {
    if (i < 0 || i >= neuronCount())
        throw Error(QStringLiteral("%1: neuron index %2 out of range (the network has %3 neurons)")
                        .arg(QString::fromLatin1(what))
                        .arg(i)
                        .arg(neuronCount()));
}

void Network::reset() {
    // a gait transition in progress ends at its target
    if (!blends_.empty()) {
        time_ = blendStart_ + blendDuration_;
        updateGaitTransition();
    }
    for (int i = 0; i < neuronCount(); ++i)
        model_->initialState(neurons_[size_t(i)].param.values.data(), i,
                             state_.data() + size_t(i) * size_t(stride_));
    measured_.assign(neurons_.size(), kNaN);
    time_ = 0.0;
}

int Network::substeps(double dt) const {
    if (settings_.substeps > 0)
        return settings_.substeps;
    double h = std::numeric_limits<double>::infinity();
    int stiffest = -1;
    std::vector<const double*> parents;
    for (const int i : local_) {
        const double hi = model_->maxStep(stepInput(i, parents));
        if (hi < h) {
            h = hi;
            stiffest = i;
        }
    }
    if (!(h < std::numeric_limits<double>::infinity()) || dt <= h)
        return 1;
    const double n = std::ceil(dt / h - 1e-9);
    if (!(n <= kMaxSubsteps))
        throw Error(stiffnessMessage(stiffest, dt, n), neurons_[size_t(stiffest)].id);
    return static_cast<int>(n);
}

StepInput Network::stepInput(int i, std::vector<const double*>& parents) const {
    const Neuron& neuron = neurons_[size_t(i)];
    parents.clear();
    for (const Link& link : neuron.links)
        parents.push_back(neurons_[size_t(link.from)].param.values.data());
    StepInput in;
    in.param = neuron.param.values.data();
    in.links = neuron.links.data();
    in.linkCount = int(neuron.links.size());
    in.parentParams = parents.data();
    return in;
}

QString Network::stiffnessMessage(int i, double dt, double n) const {
    const Neuron& neuron = neurons_[size_t(i)];
    std::vector<const double*> parents;
    const StepInput in = stepInput(i, parents);
    const QString need = QStringLiteral("it would need %1 RK4 sub-steps, more than %2")
                             .arg(n, 0, 'g', 6)
                             .arg(kMaxSubsteps);
    const std::optional<StiffSetting> s = model_->stiffest(in, dt / kMaxSubsteps);
    if (!s)
        return QStringLiteral(
                   "neuron '%1': its parameters are too stiff for a CPG step of %2 s "
                   "(%3); lower alpha, beta, mu, b, the frequencies or the couplings")
            .arg(neuron.id)
            .arg(dt)
            .arg(need);
    const QString unit = s->unit.isEmpty() ? QString() : QStringLiteral(" ") + s->unit;
    const QString of = s->link < 0
                           ? QString()
                           : QStringLiteral(" of the link from '%1'")
                                 .arg(neurons_[size_t(neuron.links[size_t(s->link)].from)].id);
    // rounded down to 4 digits, so that the value printed is allowed too (within the rounding
    // error of the bound's arithmetic, far below substeps()'s tolerance of 1e-9 sub-steps)
    double largest = s->largest * (1.0 + 1e-13);
    if (largest > 0) {
        const double unitDigit = std::pow(10.0, std::floor(std::log10(largest)) - 3);
        largest = std::floor(largest / unitDigit) * unitDigit;
    }
    const QString bound = s->value < 0 ? QStringLiteral("at least %1").arg(-largest)
                                       : QStringLiteral("at most %1").arg(largest);
    return QStringLiteral("neuron '%1': %2 %3%4%5 is too %6 for the CPG step of %7 s (%8); %9%4")
        .arg(neuron.id, s->name)
        .arg(s->value)
        .arg(unit, of, s->excess)
        .arg(dt)
        .arg(need, bound);
}

void Network::step(double dt) {
    if (!(dt > 0.0) || !std::isfinite(dt))
        throw Error(QStringLiteral("CPG time step must be > 0 s, got %1 s").arg(dt));
    if (!blends_.empty())
        updateGaitTransition();
    const int n = substeps(dt);
    // remote neurons, and every parent with StartOfStep, stay at these states during the step
    frozen_ = state_;
    for (int k = 0; k < n; ++k)
        rk4(dt / n);
    time_ += dt;
    checkFinite();
}

void Network::checkFinite() const {
    for (const int i : local_) {
        const double* s = state_.data() + size_t(i) * size_t(stride_);
        for (int k = 0; k < stride_; ++k)
            if (!std::isfinite(s[k])) {
                const QString& id = neurons_[size_t(i)].id;
                throw Error(QStringLiteral("%1its state is no longer a finite number (%2 = %3)")
                                .arg(neuronPrefix(id), model_->stateNames().value(k))
                                .arg(s[k]),
                            id);
            }
        const double target = servoTarget(i);
        if (!std::isfinite(target)) {
            const QString& id = neurons_[size_t(i)].id;
            throw Error(QStringLiteral("%1its servo target is no longer a finite number (%2)")
                            .arg(neuronPrefix(id))
                            .arg(target),
                        id);
        }
    }
}

void Network::rk4(double dt) {
    const size_t s = size_t(stride_);
    const Model& m = *model_;
    start_ = state_;
    stage_ = state_;
    const double* parents =
        settings_.coupling == Coupling::StartOfStep ? frozen_.data() : stage_.data();
    // the four RK4 stages
    static constexpr double kStageWeight[4] = {1.0, 2.0, 2.0, 1.0};
    static constexpr double kNextStage[3] = {0.5, 0.5, 1.0};
    for (int stage = 0; stage < 4; ++stage) {
        // slopes of all local neurons at this stage
        for (const int i : local_) {
            const Neuron& neuron = neurons_[size_t(i)];
            NeuronInput in;
            in.param = neuron.param.values.data();
            in.links = neuron.links.data();
            in.linkCount = int(neuron.links.size());
            in.parents = parents;
            in.measured = measured_[size_t(i)];
            m.derivative(in, stage_.data() + size_t(i) * s, slope_.data() + size_t(i) * s);
        }
        // weighted sum of the slopes and the next stage's states
        const double w = kStageWeight[stage];
        for (const int i : local_) {
            const size_t b = size_t(i) * s;
            for (size_t k = b; k < b + s; ++k) {
                sum_[k] = stage == 0 ? slope_[k] : sum_[k] + w * slope_[k];
                if (stage < 3)
                    stage_[k] = start_[k] + kNextStage[stage] * dt * slope_[k];
            }
        }
    }
    // the new state
    const double h = dt / 6.0;
    for (const int i : local_) {
        const size_t b = size_t(i) * s;
        for (size_t k = b; k < b + s; ++k)
            state_[k] = start_[k] + h * sum_[k];
        m.normalize(state_.data() + b);
    }
}

double Network::output(int i) const {
    return model_->output(neurons_[size_t(i)].param.values.data(),
                          state_.data() + size_t(i) * size_t(stride_));
}

double Network::servoTarget(int i) const {
    const Neuron& neuron = neurons_[size_t(i)];
    return neuron.sign * output(i) + neuron.servoOffset;
}

std::vector<double> Network::outputs() const {
    std::vector<double> out(neurons_.size());
    for (int i = 0; i < neuronCount(); ++i)
        out[size_t(i)] = output(i);
    return out;
}

std::vector<double> Network::servoTargets() const {
    std::vector<double> out(neurons_.size());
    for (int i = 0; i < neuronCount(); ++i)
        out[size_t(i)] = servoTarget(i);
    return out;
}

void Network::setMeasuredServoAngle(int i, double servoAngle) {
    checkIndex(i, "measured servo angle");
    // servo frame -> neuron frame
    const Neuron& neuron = neurons_[size_t(i)];
    measured_[size_t(i)] =
        std::isfinite(servoAngle) ? (servoAngle - neuron.servoOffset) / neuron.sign : kNaN;
}

void Network::setMeasuredServoAngles(const std::vector<double>& servoAngles) {
    if (servoAngles.size() != neurons_.size())
        throw Error(QStringLiteral("measured servo angles: got %1 values for %2 neurons")
                        .arg(servoAngles.size())
                        .arg(neurons_.size()));
    for (int i = 0; i < neuronCount(); ++i)
        setMeasuredServoAngle(i, servoAngles[size_t(i)]);
}

void Network::clearMeasuredServoAngles() {
    measured_.assign(neurons_.size(), kNaN);
}

State Network::state(int i) const {
    State st;
    st.neuron = i;
    st.time = time_;
    const auto begin = state_.begin() + std::ptrdiff_t(i) * stride_;
    st.values.assign(begin, begin + stride_);
    return st;
}

std::vector<State> Network::states() const {
    std::vector<State> all;
    all.reserve(neurons_.size());
    for (int i = 0; i < neuronCount(); ++i)
        all.push_back(state(i));
    return all;
}

std::vector<State> Network::localStates() const {
    std::vector<State> all;
    all.reserve(local_.size());
    for (const int i : local_)
        all.push_back(state(i));
    return all;
}

void Network::setState(const State& st) {
    checkIndex(st.neuron, "state");
    const QString where = neuronPrefix(neurons_[size_t(st.neuron)].id);
    if (int(st.values.size()) != stride_)
        throw Error(where + QStringLiteral("a '%1' state has %2 values, got %3")
                                .arg(model_->name())
                                .arg(stride_)
                                .arg(st.values.size()));
    for (double v : st.values)
        if (!std::isfinite(v))
            throw Error(where + QStringLiteral("state values must be finite, got %1").arg(v));
    std::copy(st.values.begin(), st.values.end(),
              state_.begin() + std::ptrdiff_t(st.neuron) * stride_);
}

void Network::setStates(const std::vector<State>& states) {
    for (const State& st : states)
        setState(st);
}

void Network::setLocalNeurons(const std::vector<int>& indices) {
    for (const int i : indices)
        checkIndex(i, "local neurons");
    isLocal_.assign(neurons_.size(), 0);
    for (const int i : indices)
        isLocal_[size_t(i)] = 1;
    // each local neuron once, in index order
    local_.clear();
    for (int i = 0; i < neuronCount(); ++i)
        if (isLocal_[size_t(i)])
            local_.push_back(i);
}

std::vector<Param> Network::params() const {
    std::vector<Param> all;
    all.reserve(neurons_.size());
    for (const Neuron& neuron : neurons_)
        all.push_back(neuron.param);
    return all;
}

double Network::paramValue(int i, const QString& name) const {
    checkIndex(i, "parameter");
    const int k = model_->neuronParamIndex(name);
    if (k < 0)
        throw Error(QStringLiteral("unknown neuron parameter '%1' for model '%2' (known: %3)")
                        .arg(name, model_->name(), model_->neuronParamList()));
    const ParamInfo& info = model_->neuronParams()[size_t(k)];
    return neurons_[size_t(i)].param.values[size_t(k)] / toSiFactor(info.unit);
}

void Network::setParam(int i, const QString& name, double configValue) {
    checkIndex(i, "parameter");
    const int k = model_->neuronParamIndex(name);
    const QString where = neuronPrefix(neurons_[size_t(i)].id);
    if (k < 0)
        throw Error(where +
                    QStringLiteral("unknown neuron parameter '%1' for model '%2' (known: %3)")
                        .arg(name, model_->name(), model_->neuronParamList()));
    const ParamInfo& info = model_->neuronParams()[size_t(k)];
    std::vector<double> values = neurons_[size_t(i)].param.values;
    values[size_t(k)] = configValue * toSiFactor(info.unit);
    checkParamValues(i, values);
    neurons_[size_t(i)].param.values = std::move(values);
}

void Network::setParam(const Param& param) {
    checkIndex(param.neuron, "parameter");
    checkParamValues(param.neuron, param.values);
    neurons_[size_t(param.neuron)].param.values = param.values;
}

void Network::checkParamValues(int i, const std::vector<double>& values) const {
    const Neuron& neuron = neurons_[size_t(i)];
    const QString where = neuronPrefix(neuron.id);
    const std::vector<ParamInfo>& infos = model_->neuronParams();
    if (values.size() != infos.size())
        throw Error(where + QStringLiteral("a '%1' neuron has %2 parameters, got %3")
                                .arg(model_->name())
                                .arg(infos.size())
                                .arg(values.size()));
    for (size_t k = 0; k < infos.size(); ++k) {
        const QString problem = checkParamValue(infos[k], values[k] / toSiFactor(infos[k].unit));
        if (!problem.isEmpty())
            throw Error(where + infos[k].name + QStringLiteral(" ") + problem);
        if (infos[k].perNeuronOnly && values[k] != neuron.param.values[k])
            throw Error(where + infos[k].name +
                        QStringLiteral(" is fixed when the network is built"));
    }
}

std::vector<Link> Network::links() const {
    std::vector<Link> all;
    for (const Neuron& neuron : neurons_)
        all.insert(all.end(), neuron.links.begin(), neuron.links.end());
    return all;
}

void Network::checkLinkValues(const Link& link) const {
    checkIndex(link.to, "link child");
    checkIndex(link.from, "link parent");
    const QString where = neuronPrefix(neurons_[size_t(link.to)].id) +
                          QStringLiteral("link from '%1': ").arg(neurons_[size_t(link.from)].id);
    if (link.from == link.to)
        throw Error(where + QStringLiteral("a neuron cannot be linked to itself"));
    const std::vector<ParamInfo>& infos = model_->linkParams();
    if (link.values.size() != infos.size())
        throw Error(where + QStringLiteral("a '%1' link has %2 parameters, got %3")
                                .arg(model_->name())
                                .arg(infos.size())
                                .arg(link.values.size()));
    for (size_t k = 0; k < infos.size(); ++k) {
        const QString problem =
            checkParamValue(infos[k], link.values[k] / toSiFactor(infos[k].unit));
        if (!problem.isEmpty())
            throw Error(where + infos[k].name + QStringLiteral(" ") + problem);
    }
}

void Network::setLink(const Link& link) {
    checkLinkValues(link);
    std::vector<Link>& links = neurons_[size_t(link.to)].links;
    // replace the existing link, else add it
    bool replaced = false;
    for (Link& l : links)
        if (l.from == link.from) {
            l.values = link.values;
            replaced = true;
        }
    if (!replaced)
        links.push_back(link);
    if (neurons_[size_t(link.to)].leg >= 0 && neurons_[size_t(link.from)].leg >= 0) {
        gait_.clear();
        blends_.clear();
    }
}

void Network::setGait(const Gait& gait, double transition) {
    for (int leg = 0; leg < 4; ++leg)
        if (legs_[size_t(leg)] < 0)
            throw Error(QStringLiteral("gait '%1': no neuron is leg %2 (%3); set the neuron "
                                       "parameter 'leg' (0 LF, 1 RF, 2 LH, 3 RH) on four neurons")
                            .arg(gait.name)
                            .arg(leg)
                            .arg(legName(leg)));
    if (!std::isfinite(transition) || transition < 0.0)
        throw Error(QStringLiteral("gait '%1': the transition time must be >= 0 s, got %2 s")
                        .arg(gait.name)
                        .arg(transition));
    // a transition in progress ends where it is
    blends_.clear();
    const size_t linkSize = model_->linkParams().size();
    const int strength = model_->linkStrengthIndex();
    for (int child = 0; child < 4; ++child) {
        const int c = legs_[size_t(child)];
        Neuron& neuron = neurons_[size_t(c)];
        // keep the links from non-legs, remember those from legs
        std::vector<Link> kept, old;
        kept.reserve(neuron.links.size() + 3);
        for (Link& l : neuron.links)
            (neurons_[size_t(l.from)].leg < 0 ? kept : old).push_back(std::move(l));
        // one link from each other leg
        for (int parent = 0; parent < 4; ++parent) {
            if (parent == child)
                continue;
            Link link;
            link.from = legs_[size_t(parent)];
            link.to = c;
            link.values.resize(linkSize);
            model_->gaitLink(neuron.param.values.data(),
                             gait.coupling[size_t(child)][size_t(parent)],
                             gaitPhaseBias(gait, Leg(child), Leg(parent)), link.values.data());
            if (transition > 0.0) {
                // from the old link's values, or from the new ones at zero strength
                LinkBlend blend;
                blend.child = c;
                blend.link = kept.size();
                blend.to = link.values;
                blend.from = link.values;
                blend.from[size_t(strength)] = 0.0;
                for (const Link& o : old)
                    if (o.from == link.from)
                        blend.from = o.values;
                link.values = blend.from;
                blends_.push_back(std::move(blend));
            }
            kept.push_back(std::move(link));
        }
        neuron.links = std::move(kept);
    }
    blendStart_ = time_;
    blendDuration_ = transition;
    gait_ = gait.name;
}

void Network::updateGaitTransition() {
    // smoothstep from the start of the transition; the values hold during one step
    const double u = std::clamp((time_ - blendStart_) / blendDuration_, 0.0, 1.0);
    const double s = u * u * (3.0 - 2.0 * u);
    for (const LinkBlend& b : blends_) {
        std::vector<double>& v = neurons_[size_t(b.child)].links[b.link].values;
        for (size_t k = 0; k < v.size(); ++k)
            v[k] = u >= 1.0 ? b.to[k] : (1.0 - s) * b.from[k] + s * b.to[k];
    }
    if (u >= 1.0)
        blends_.clear();
}

}  // namespace roombots::cpg
