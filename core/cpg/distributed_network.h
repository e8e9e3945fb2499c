#pragma once
// A CPG run the way the Roombots hardware runs it (report section 2.1): every node (a module)
// integrates its own neurons in a Network of its own (Network::setLocalNeurons) and knows the
// other neurons only from serialized States (serialization.h) passed over the bus between
// neighbouring nodes (the module tree).
//
// Every control step each node sends the States of its own neurons to its neighbours, which
// pass them on to theirs; then it reads what has arrived and steps. A hop takes BusSettings::
// delay, rounded up to whole control steps (a node reads the bus once per step), and loses
// the message with probability BusSettings::loss (a seeded draw: runs repeat). A node that
// has heard nothing newer holds a remote neuron at the last State it received; it keeps the
// newest State per neuron and passes on only news, so a loop in the bus does no harm.
//
// With no delay and no loss every node couples to the States of the step's start, which is
// what Coupling::StartOfStep reads: the trajectory is that of one whole Network built with
// Coupling::StartOfStep, bit for bit (the nodes take the whole network's RK4 sub-steps).
// Delay and loss make the couplings read older phases: a link then locks off its bias, by
// about omega times the age of what it reads.

#include "core/cpg/network.h"

#include <QRandomGenerator>
#include <deque>
#include <memory>
#include <utility>
#include <vector>

namespace roombots::cpg {

/// The conditions of the bus between nodes.
struct BusSettings {
    double delay = 0.0;  ///< latency of one hop [s], >= 0
    double loss = 0.0;   ///< probability that a hop loses a message, 0..1
    quint32 seed = 1;    ///< seed of the loss draws
};

/// What went over the bus so far.
struct BusStats {
    qint64 messagesSent = 0;  ///< hops attempted (a message passed on counts again)
    qint64 messagesLost = 0;  ///< hops that lost their message
    qint64 bytesSent = 0;     ///< serialized bytes of the hops attempted
    /// Mean age of the remote States the links read when their node stepped [s] (0 when no
    /// link crosses nodes).
    double meanLinkAge = 0.0;
};

/// A network split over nodes that exchange serialized States over a bus (see the file
/// comment). Used by one thread at a time.
class DistributedNetwork {
public:
    /// spec split by nodeOfNeuron (the node of each neuron, in NetworkSpec order, 0 ..
    /// nodeCount-1) over a bus of edges (pairs of nodes, both directions); stepped every
    /// controlStep seconds. Throws Error for an invalid spec, a node index out of range, an
    /// edge to itself or outside, or a bus setting out of range.
    DistributedNetwork(const NetworkSpec& spec, const std::vector<int>& nodeOfNeuron, int nodeCount,
                       const std::vector<std::pair<int, int>>& edges, double controlStep,
                       const BusSettings& bus);
    ~DistributedNetwork();

    /// One control step: the bus, then every node's neurons. Throws Error naming the neuron
    /// (as the subject too) when a neuron's state or servo target is no longer a finite
    /// number (Network::step()); such a state never goes onto the bus.
    void step();

    /// Feeds the measured servo angle of neuron i to its node (Network::setMeasuredServoAngle).
    void setMeasuredServoAngle(int i, double servoAngle);

    /// Every neuron as its own node has it (time, outputs, servo targets, states): a Network
    /// that integrates nothing itself.
    const Network& view() const { return *view_; }
    /// The network of node n (its own neurons current, the others as it last heard of them).
    const Network& node(int n) const { return *nodes_[static_cast<size_t>(n)].network; }
    /// Number of nodes.
    int nodeCount() const { return static_cast<int>(nodes_.size()); }
    /// The control steps one hop takes.
    int hopSteps() const { return hopSteps_; }
    /// Fewest hops between two nodes over the bus (-1 when they are not connected).
    int hops(int from, int to) const;
    /// What went over the bus so far.
    BusStats stats() const;

private:
    struct Node {
        std::unique_ptr<Network> network;
        std::vector<int> neighbours;
        std::vector<qint64> heardAt;  // per neuron: the step of the State held (own: now)
        bool hasNeurons = false;
    };
    struct Hop {
        qint64 arrival = 0;  // the step at which the receiver reads it
        int to = -1, from = -1, origin = -1;
        qint64 sentAt = 0;  // the step of the States it carries
        QByteArray bytes;
    };

    void send(int from, int to, int origin, qint64 sentAt, const QByteArray& bytes);
    void receive(const Hop& hop);

    QString model_;
    double controlStep_ = 0.01;
    int hopSteps_ = 0;
    double loss_ = 0.0;
    QRandomGenerator draw_;
    std::vector<int> nodeOfNeuron_;
    std::vector<Node> nodes_;
    std::unique_ptr<Network> view_;
    std::vector<std::vector<qint64>> newest_;  // [node][origin]: the newest step heard
    std::deque<Hop> inFlight_;                 // in arrival order
    qint64 step_ = 0;
    BusStats stats_;
    double ageSum_ = 0.0;
    qint64 ageCount_ = 0;
};

}  // namespace roombots::cpg
