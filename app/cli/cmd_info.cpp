// roombots info FILE: a readable summary of a configuration.
#include "app/cli/cli_util.h"
#include "app/cli/commands.h"
#include "core/model/config_xml.h"
#include "core/model/parameters.h"

#include <QJsonArray>

namespace roombots::cli {

namespace {

QString joints(const model::Module& m) {
    return QStringLiteral("%1 %2 %3").arg(m.joints[0]).arg(m.joints[1]).arg(m.joints[2]);
}

QString pad(const QString& s, int width) {
    return s.leftJustified(width);
}

}  // namespace

int runInfo(const QStringList& args) {
    QCommandLineParser parser;
    parser.addPositionalArgument(QStringLiteral("file"), QStringLiteral("Configuration file."),
                                 QStringLiteral("FILE"));
    const QCommandLineOption json(
        QStringLiteral("json"),
        QStringLiteral("Print one JSON object: name, modules (ids), joints, "
                       "neurons, open_parameters [{name, min, max, share}]."));
    parser.addOption(json);
    const int exit =
        parseOrExit(parser, args,
                    QStringLiteral("Summarizes a configuration: its modules and how they are "
                                   "connected, joints, neurons and open parameters."));
    if (exit >= 0)
        return exit;
    if (!expectOneFile(parser, args))
        return 2;
    const QString file = parser.positionalArguments().first();
    const model::ConfigReadResult r = model::readConfigFile(file);
    if (!r.config) {
        err() << r.errorText() << "\n";
        return 1;
    }
    const model::RobotConfig& c = *r.config;
    const model::RobotDesign& d = c.design;
    const auto open = model::openParameters(d);

    if (parser.isSet(json)) {
        QJsonObject o;
        o[QStringLiteral("name")] = c.name;
        QJsonArray modules;
        for (const model::Module& m : d.modules())
            modules.append(m.id);
        o[QStringLiteral("modules")] = modules;
        o[QStringLiteral("joints")] = model::jointCount(d);
        o[QStringLiteral("neurons")] = static_cast<int>(d.network().neurons.size());
        o[QStringLiteral("cpg_model")] = d.network().model;
        QJsonArray params;
        for (const model::OpenParameter& p : open) {
            QJsonObject po;
            po[QStringLiteral("name")] = p.name;
            po[QStringLiteral("min")] = p.min;
            po[QStringLiteral("max")] = p.max;
            po[QStringLiteral("share")] = p.share.isEmpty() ? QJsonValue() : QJsonValue(p.share);
            QJsonArray targets;
            for (const model::ParamRef& t : p.targets)
                targets.append(t.key());
            po[QStringLiteral("targets")] = targets;
            params.append(po);
        }
        o[QStringLiteral("open_parameters")] = params;
        printJson(o);
        return 0;
    }

    out() << file << ": " << (c.name.isEmpty() ? QStringLiteral("(unnamed)") : c.name) << "\n";
    if (!c.description.isEmpty())
        out() << "  " << c.description << "\n";
    out() << "\n"
          << d.moduleCount() << " modules, " << model::jointCount(d) << " joints, "
          << d.network().neurons.size() << " neurons (" << d.network().model << " model), "
          << open.size() << " open parameters\n\n";
    out() << pad(QStringLiteral("module"), 12) << pad(QStringLiteral("parent"), 12)
          << pad(QStringLiteral("faces"), 14) << pad(QStringLiteral("rotation"), 10)
          << "joints [deg]\n";
    for (const model::Module& m : d.modules()) {
        QString parent = QStringLiteral("-"), faces = QStringLiteral("-"),
                rotation = QStringLiteral("-");
        if (m.connection) {
            parent = m.connection->parent;
            faces = model::faceName(m.connection->parentFace) + QStringLiteral(" <> ") +
                    model::faceName(m.connection->childFace);
            rotation = QString::number(m.connection->rotation * 90);
        }
        out() << pad(m.id, 12) << pad(parent, 12) << pad(faces, 14) << pad(rotation, 10)
              << joints(m) << "\n";
    }
    if (!d.network().neurons.empty()) {
        out() << "\n"
              << pad(QStringLiteral("neuron"), 14) << pad(QStringLiteral("joint"), 12)
              << pad(QStringLiteral("sign"), 6) << "links from\n";
        for (const cpg::NeuronSpec& n : d.network().neurons) {
            QStringList from;
            for (const cpg::LinkSpec& l : n.links)
                from << l.from;
            out() << pad(n.id, 14) << pad(QStringLiteral("%1.J%2").arg(n.module).arg(n.joint), 12)
                  << pad(n.sign < 0 ? QStringLiteral("-1") : QStringLiteral("+1"), 6)
                  << (from.isEmpty() ? QStringLiteral("-") : from.join(QStringLiteral(", ")))
                  << "\n";
        }
    }
    if (!open.empty()) {
        out() << "\n"
              << pad(QStringLiteral("open parameter"), 22) << pad(QStringLiteral("min"), 10)
              << pad(QStringLiteral("max"), 10) << "drives\n";
        for (const model::OpenParameter& p : open)
            out() << pad(p.name, 22) << pad(QString::number(p.min), 10)
                  << pad(QString::number(p.max), 10) << p.targets.size() << " parameter"
                  << (p.targets.size() == 1 ? "" : "s") << "\n";
    }
    out().flush();
    return 0;
}

}  // namespace roombots::cli
