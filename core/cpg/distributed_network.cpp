#include "core/cpg/distributed_network.h"

#include "core/cpg/serialization.h"
#include "core/util/error.h"

#include <algorithm>
#include <cmath>

namespace roombots::cpg {

DistributedNetwork::DistributedNetwork(const NetworkSpec& spec,
                                       const std::vector<int>& nodeOfNeuron, int nodeCount,
                                       const std::vector<std::pair<int, int>>& edges,
                                       double controlStep, const BusSettings& bus)
    : model_(spec.model), controlStep_(controlStep), loss_(bus.loss), draw_(bus.seed) {
    if (!(controlStep > 0) || !std::isfinite(controlStep))
        throw Error(
            QStringLiteral("bus: the control step must be > 0 s, got %1 s").arg(controlStep));
    if (!(bus.delay >= 0) || !std::isfinite(bus.delay))
        throw Error(QStringLiteral("bus: the delay must be >= 0 s, got %1 s").arg(bus.delay));
    if (!(bus.loss >= 0 && bus.loss <= 1))
        throw Error(QStringLiteral("bus: the loss must be between 0 and 1, got %1").arg(bus.loss));
    if (nodeCount < 1)
        throw Error(QStringLiteral("bus: at least one node is needed, got %1").arg(nodeCount));
    // a hop is read at the first control step at least `delay` after it was sent
    hopSteps_ = static_cast<int>(std::ceil(bus.delay / controlStep - 1e-9));

    // the whole network decides the RK4 sub-steps, so that every node takes the same
    const Network whole(spec, NetworkSettings{Coupling::StartOfStep});
    if (static_cast<int>(nodeOfNeuron.size()) != whole.neuronCount())
        throw Error(QStringLiteral("bus: %1 node indices for %2 neurons")
                        .arg(nodeOfNeuron.size())
                        .arg(whole.neuronCount()));
    const NetworkSettings settings{Coupling::StartOfStep, whole.substeps(controlStep)};
    nodeOfNeuron_ = nodeOfNeuron;
    nodes_.resize(static_cast<size_t>(nodeCount));
    std::vector<std::vector<int>> local(static_cast<size_t>(nodeCount));
    for (int i = 0; i < whole.neuronCount(); ++i) {
        const int n = nodeOfNeuron[static_cast<size_t>(i)];
        if (n < 0 || n >= nodeCount)
            throw Error(QStringLiteral("bus: neuron '%1' is on node %2, outside 0..%3")
                            .arg(whole.neuron(i).id)
                            .arg(n)
                            .arg(nodeCount - 1));
        local[static_cast<size_t>(n)].push_back(i);
    }
    for (const auto& [a, b] : edges) {
        if (a < 0 || b < 0 || a >= nodeCount || b >= nodeCount || a == b)
            throw Error(QStringLiteral("bus: no link between nodes %1 and %2 (%3 nodes)")
                            .arg(a)
                            .arg(b)
                            .arg(nodeCount));
        nodes_[static_cast<size_t>(a)].neighbours.push_back(b);
        nodes_[static_cast<size_t>(b)].neighbours.push_back(a);
    }
    for (size_t n = 0; n < nodes_.size(); ++n) {
        Node& node = nodes_[n];
        std::sort(node.neighbours.begin(), node.neighbours.end());
        node.neighbours.erase(std::unique(node.neighbours.begin(), node.neighbours.end()),
                              node.neighbours.end());
        node.network = std::make_unique<Network>(spec, settings);
        node.network->setLocalNeurons(local[n]);
        node.hasNeurons = !local[n].empty();
        // everybody starts from the same initial states: known at step 0
        node.heardAt.assign(static_cast<size_t>(whole.neuronCount()), 0);
    }
    newest_.assign(nodes_.size(), std::vector<qint64>(nodes_.size(), -1));
    view_ = std::make_unique<Network>(spec, settings);
    view_->setLocalNeurons({});
}

DistributedNetwork::~DistributedNetwork() = default;

void DistributedNetwork::send(int from, int to, int origin, qint64 sentAt,
                              const QByteArray& bytes) {
    ++stats_.messagesSent;
    stats_.bytesSent += bytes.size();
    if (loss_ > 0 && draw_.generateDouble() < loss_) {
        ++stats_.messagesLost;
        return;
    }
    inFlight_.push_back({step_ + hopSteps_, to, from, origin, sentAt, bytes});
}

void DistributedNetwork::receive(const Hop& hop) {
    qint64& newest = newest_[static_cast<size_t>(hop.to)][static_cast<size_t>(hop.origin)];
    if (hop.sentAt <= newest || hop.origin == hop.to)
        return;  // old news (another path was faster), or its own
    newest = hop.sentAt;
    Node& node = nodes_[static_cast<size_t>(hop.to)];
    for (State& s : deserializeStates(hop.bytes, model_)) {
        const size_t i = static_cast<size_t>(s.neuron);
        if (s.neuron < 0 || i >= nodeOfNeuron_.size() || nodeOfNeuron_[i] != hop.origin)
            throw Error(QStringLiteral("bus: node %1 sent a state of neuron %2, not its own")
                            .arg(hop.origin)
                            .arg(s.neuron));
        node.network->setState(s);
        node.heardAt[i] = hop.sentAt;
    }
    // passed on to the other neighbours
    for (int next : node.neighbours)
        if (next != hop.from)
            send(hop.to, next, hop.origin, hop.sentAt, hop.bytes);
}

void DistributedNetwork::step() {
    // every node sends its own neurons' States of this step's start
    for (size_t n = 0; n < nodes_.size(); ++n) {
        const Node& node = nodes_[n];
        if (!node.hasNeurons)
            continue;
        const QByteArray bytes = serializeStates(model_, node.network->localStates());
        for (int next : node.neighbours)
            send(static_cast<int>(n), next, static_cast<int>(n), step_, bytes);
    }
    // what has arrived by now is read (with no delay, what is passed on arrives now too)
    while (!inFlight_.empty() && inFlight_.front().arrival <= step_) {
        const Hop hop = std::move(inFlight_.front());
        inFlight_.pop_front();
        receive(hop);
    }
    // every node steps its own neurons, coupled to what it knows
    for (size_t n = 0; n < nodes_.size(); ++n) {
        Node& node = nodes_[n];
        if (!node.hasNeurons)
            continue;
        const Network& net = *node.network;
        for (int i = 0; i < net.neuronCount(); ++i) {
            if (!net.isLocal(i))
                continue;
            for (const Link& link : net.neuron(i).links)
                if (!net.isLocal(link.from)) {
                    ageSum_ +=
                        static_cast<double>(step_ - node.heardAt[static_cast<size_t>(link.from)]) *
                        controlStep_;
                    ++ageCount_;
                }
        }
        node.network->step(controlStep_);
    }
    ++step_;
    // the view: every neuron as its node has it
    for (const Node& node : nodes_)
        if (node.hasNeurons)
            view_->setStates(node.network->localStates());
    view_->step(controlStep_);
}

void DistributedNetwork::setMeasuredServoAngle(int i, double servoAngle) {
    if (i < 0 || i >= static_cast<int>(nodeOfNeuron_.size()))
        throw Error(QStringLiteral("bus: no neuron %1").arg(i));
    nodes_[static_cast<size_t>(nodeOfNeuron_[static_cast<size_t>(i)])]
        .network->setMeasuredServoAngle(i, servoAngle);
}

int DistributedNetwork::hops(int from, int to) const {
    if (from < 0 || to < 0 || from >= nodeCount() || to >= nodeCount())
        return -1;
    std::vector<int> distance(nodes_.size(), -1);
    std::deque<int> open{from};
    distance[static_cast<size_t>(from)] = 0;
    while (!open.empty()) {
        const int n = open.front();
        open.pop_front();
        for (int next : nodes_[static_cast<size_t>(n)].neighbours)
            if (distance[static_cast<size_t>(next)] < 0) {
                distance[static_cast<size_t>(next)] = distance[static_cast<size_t>(n)] + 1;
                open.push_back(next);
            }
    }
    return distance[static_cast<size_t>(to)];
}

BusStats DistributedNetwork::stats() const {
    BusStats s = stats_;
    s.meanLinkAge = ageCount_ > 0 ? ageSum_ / static_cast<double>(ageCount_) : 0.0;
    return s;
}

}  // namespace roombots::cpg
