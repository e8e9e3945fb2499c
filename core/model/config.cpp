#include "core/model/config.h"

#include "core/util/error.h"

namespace roombots::model {

namespace {

// one open parameter found in the network, with the key that sets it
void collect(std::vector<OpenParameter>& out, const cpg::ParamSpec& p, const QString& ownName,
             const QString& key) {
    if (!p.open)
        return;
    if (!p.share.isEmpty()) {
        for (OpenParameter& o : out)
            if (o.share == p.share) {
                o.targets << key;
                return;
            }
    }
    OpenParameter o;
    o.name = p.share.isEmpty() ? ownName : p.share;
    o.min = p.min;
    o.max = p.max;
    o.share = p.share;
    o.targets << key;
    out.push_back(o);
}

}  // namespace

std::vector<OpenParameter> openParameters(const RobotDesign& design) {
    std::vector<OpenParameter> out;
    const cpg::NetworkSpec& net = design.network();
    for (const auto& [name, p] : net.globals)
        collect(out, p, name, QStringLiteral("global:") + name);
    for (const cpg::NeuronSpec& n : net.neurons) {
        for (const auto& [name, p] : n.params)
            collect(out, p, n.id + QLatin1Char('.') + name,
                    QStringLiteral("neuron:%1:%2").arg(n.id, name));
        for (const cpg::LinkSpec& l : n.links)
            for (const auto& [name, p] : l.params)
                collect(out, p, QStringLiteral("%1.%2.%3").arg(n.id, l.from, name),
                        QStringLiteral("link:%1:%2:%3").arg(n.id, l.from, name));
    }
    return out;
}

void applyParameter(cpg::NetworkSpec& network, const QString& key, double value) {
    const QStringList parts = key.split(QLatin1Char(':'));
    auto set = [&](cpg::ParamMap& params, const QString& name) {
        const auto it = params.find(name);
        if (it == params.end())
            throw Error(QStringLiteral("parameter '%1' does not exist").arg(key));
        it->second.value = value;
    };
    if (parts.size() == 2 && parts[0] == QLatin1String("global"))
        return set(network.globals, parts[1]);
    for (cpg::NeuronSpec& n : network.neurons) {
        if (parts.size() == 3 && parts[0] == QLatin1String("neuron") && n.id == parts[1])
            return set(n.params, parts[2]);
        if (parts.size() == 4 && parts[0] == QLatin1String("link") && n.id == parts[1])
            for (cpg::LinkSpec& l : n.links)
                if (l.from == parts[2])
                    return set(l.params, parts[3]);
    }
    throw Error(QStringLiteral("parameter '%1' does not exist").arg(key));
}

}  // namespace roombots::model
