// roombots analyze FILE: structure analysis (report chapter 4): root, roles, symmetries, the
// most symmetric posture.
#include "app/cli/cli_util.h"
#include "app/cli/commands.h"
#include "core/model/config_xml.h"
#include "core/symmetry/analysis.h"
#include "core/util/error.h"

#include <QJsonArray>

namespace roombots::cli {

namespace {

QString idList(const symmetry::StructureAnalysis& a, const std::vector<int>& modules) {
    QStringList ids;
    for (int m : modules)
        ids << a.graph.ids[static_cast<size_t>(m)];
    return ids.join(QLatin1Char(' '));
}

void printPairs(const symmetry::StructureAnalysis& a,
                const std::vector<symmetry::PairSymmetry>& pairs, double tolerance) {
    for (const symmetry::PairSymmetry& p : pairs)
        out() << "  " << a.graph.ids[static_cast<size_t>(p.a)].leftJustified(12) << " "
              << a.graph.ids[static_cast<size_t>(p.b)].leftJustified(12) << " "
              << QString::number(p.distance, 'f', 3).rightJustified(8) << " deg"
              << (p.turned ? "  turned" : "        ")
              << (p.distance <= tolerance ? "  symmetric" : "") << "\n";
}

}  // namespace

int runAnalyze(const QStringList& args) {
    QCommandLineParser parser;
    parser.addPositionalArgument(QStringLiteral("file"), QStringLiteral("Configuration file."),
                                 QStringLiteral("FILE"));
    const QCommandLineOption json(
        QStringLiteral("json"),
        QStringLiteral("Print one JSON object: root, height, modules [{id, role, depth, parent}], "
                       "group_size, unlabelled_group_size, generators and "
                       "unlabelled_generators (each a list of [module, image] pairs for the "
                       "modules it moves), orbits, candidate_pairs and symmetric_pairs "
                       "[{a, b, distance [deg], turned}], unlabelled_symmetric_pairs, posture "
                       "{module: [j0, j1, j2] deg}, posture_objective [rad], "
                       "posture_overlap_free."));
    const QCommandLineOption tolerance(
        QStringLiteral("tolerance"),
        QStringLiteral("Distance below which a pair is symmetric [deg] (default 1)."),
        QStringLiteral("DEG"), QStringLiteral("1"));
    parser.addOptions({json, tolerance});
    const int exit = parseOrExit(
        parser, args,
        QStringLiteral("Analyses the structure of a robot (report chapter 4): the root that "
                       "minimizes the tree depth, body and effector modules, the automorphism "
                       "groups of the labelled and plain structural graphs (bliss), candidate "
                       "module pairs and the body posture that makes them most symmetric."));
    if (exit >= 0)
        return exit;
    if (!expectOneFile(parser, args))
        return 2;
    bool ok = true;
    symmetry::PostureSettings settings;
    settings.tolerance = numberOption(parser, QStringLiteral("tolerance"), 0, 180, &ok);
    if (!ok)
        return 2;
    const QString file = parser.positionalArguments().first();
    const model::ConfigReadResult r = model::readConfigFile(file);
    if (!r.config) {
        err() << r.errorText() << "\n";
        return 1;
    }
    symmetry::StructureAnalysis a;
    try {
        a = symmetry::analyzeStructure(r.config->design, settings);
    } catch (const Error& e) {
        err() << args.value(0) << ": " << e.message() << "\n";
        return 1;
    }
    if (parser.isSet(json)) {
        printJson(symmetry::analysisToJson(a));
        return 0;
    }

    // readable summary
    const auto& ids = a.graph.ids;
    out() << file << ": " << a.graph.moduleCount << " modules, root "
          << ids[static_cast<size_t>(a.tree.root)] << " (height " << a.tree.height() << ")\n\n";
    out() << "module       role      depth  posture [deg]\n";
    for (int i = 0; i < a.graph.moduleCount; ++i) {
        const auto& j = a.posture.joints[static_cast<size_t>(i)];
        out() << ids[static_cast<size_t>(i)].leftJustified(12) << " "
              << symmetry::roleName(a.tree.role[static_cast<size_t>(i)]).leftJustified(9) << " "
              << QString::number(a.tree.depth[static_cast<size_t>(i)]).leftJustified(6) << " "
              << j[0] << " " << j[1] << " " << j[2] << "\n";
    }
    out() << "\nlabelled graph: group of order " << a.labelled.size << ", "
          << a.labelled.generators.size() << " generator(s)\n";
    for (const auto& g : a.labelled.generators) {
        QStringList cs;
        for (const auto& c : symmetry::cycles(g))
            cs << QStringLiteral("(") + idList(a, c) + QStringLiteral(")");
        out() << "  " << cs.join(QLatin1Char(' ')) << "\n";
    }
    out() << "plain module graph: group of order " << a.plain.size << "\n";
    out() << "\ncandidate pairs at the most symmetric posture (objective "
          << QString::number(a.posture.objective, 'g', 4) << " rad"
          << (a.posture.overlapFree ? "" : ", modules overlap") << "):\n";
    if (a.posture.pairs.empty())
        out() << "  none\n";
    printPairs(a, a.posture.pairs, settings.tolerance);
    if (!a.plainSymmetricPairs.empty()) {
        out() << "symmetric effector pairs of the plain graph:\n";
        printPairs(a, a.plainSymmetricPairs, settings.tolerance);
    }
    out().flush();
    return 0;
}

}  // namespace roombots::cli
