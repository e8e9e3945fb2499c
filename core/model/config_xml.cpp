#include "core/model/config_xml.h"

#include "core/optim/factory.h"

#include "core/cpg/network.h"
#include "core/util/files.h"

#include <QFile>
#include <QFileInfo>
#include <QLocale>
#include <QSet>
#include <QXmlStreamReader>
#include <QXmlStreamWriter>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <set>

namespace roombots::model {

const char* const kConfigPublicId = "-//Roombots Studio//DTD Roombot Config 1//EN";

namespace {

// limits that keep hostile files from exhausting the machine
constexpr int kMaxDepth = 256;     // element nesting
constexpr int kMaxModules = 1000;  // modules in one robot
constexpr int kMaxErrors = 50;
constexpr int kMaxAttributes = 100;  // per element (the format's have at most a dozen)

// a parsed element: name, attributes in file order, children, where it starts
struct Node {
    QString name;
    std::vector<std::pair<QString, QString>> attributes;
    std::vector<Node> children;
    int line = 0;
    int column = 0;
};

// collects diagnostics for one file
struct Context {
    QString file;
    std::vector<Diagnostic> errors;

    void error(int line, int column, const QString& message) {
        if (static_cast<int>(errors.size()) < kMaxErrors)
            errors.push_back({file, line, column, message});
    }
    void error(const Node& n, const QString& message) { error(n.line, n.column, message); }
    bool failed() const { return !errors.empty(); }
};

// A linear pass over the raw text before QXmlStreamReader sees it: no element may carry more
// than kMaxAttributes attributes (the reader checks duplicate names pairwise, so 50,000
// attributes took 10 s), and attribute values hold no entity references but the five XML
// predefines and character references (the reader keeps an undeclared one as text). Counts
// the '=' outside quotes in each start tag, skipping comments, processing instructions, CDATA
// and the DOCTYPE. Malformed text is left to the reader.
bool scanTags(const QByteArray& data, Context& ctx) {
    const char* p = data.constData();
    const char* const end = p + data.size();
    int line = 1;
    const char* lineStart = p;
    auto skipPast = [&](const char* terminator) {
        const size_t n = std::strlen(terminator);
        for (; p + n <= end; ++p) {
            if (*p == '\n') {
                ++line;
                lineStart = p + 1;
            }
            if (std::memcmp(p, terminator, n) == 0) {
                p += n;
                return;
            }
        }
        p = end;
    };
    auto startsWith = [&](const char* s) {
        const size_t n = std::strlen(s);
        return static_cast<size_t>(end - p) >= n && std::memcmp(p, s, n) == 0;
    };
    while (p < end) {
        if (*p == '\n') {
            ++line;
            lineStart = ++p;
            continue;
        }
        if (*p != '<') {
            ++p;
            continue;
        }
        if (startsWith("<!--")) {
            skipPast("-->");
        } else if (startsWith("<![CDATA[")) {
            skipPast("]]>");
        } else if (startsWith("<?")) {
            skipPast("?>");
        } else if (startsWith("<!")) {
            skipPast(">");
        } else {
            // a tag: its attributes are its '=' outside quotes
            const int tagLine = line;
            const int tagColumn = static_cast<int>(p - lineStart) + 1;
            int count = 0;
            char quote = 0;
            for (++p; p < end; ++p) {
                const char c = *p;
                if (c == '\n') {
                    ++line;
                    lineStart = p + 1;
                }
                if (quote) {
                    if (c == quote) {
                        quote = 0;
                    } else if (c == '&' && p + 1 < end && p[1] != '#') {
                        const char* semicolon = static_cast<const char*>(std::memchr(
                            p, ';', static_cast<size_t>(std::min<qint64>(end - p, 64))));
                        const QByteArray name =
                            semicolon ? QByteArray(p + 1, static_cast<int>(semicolon - p - 1))
                                      : QByteArray();
                        if (name != "amp" && name != "lt" && name != "gt" && name != "quot" &&
                            name != "apos") {
                            ctx.error(line, static_cast<int>(p - lineStart) + 1,
                                      QStringLiteral("entity references are not allowed ('&%1;')")
                                          .arg(QString::fromUtf8(name.left(40))));
                            return false;
                        }
                    }
                } else if (c == '"' || c == '\'') {
                    quote = c;
                } else if (c == '=') {
                    if (++count > kMaxAttributes) {
                        ctx.error(tagLine, tagColumn,
                                  QStringLiteral("an element with more than %1 attributes")
                                      .arg(kMaxAttributes));
                        return false;
                    }
                } else if (c == '>') {
                    ++p;
                    break;
                }
            }
        }
    }
    return true;
}

// builds the element tree with QXmlStreamReader; refuses entity declarations and deep nesting
bool buildTree(const QByteArray& data, Context& ctx, Node& root, QString& description) {
    // a file that is not XML at all (a text file, a binary) says so, not a parser's complaint
    // (after white space, or a byte order mark: UTF-8, UTF-16 either way)
    const bool marked = data.startsWith("\xEF\xBB\xBF") || data.startsWith("\xFF\xFE") ||
                        data.startsWith("\xFE\xFF");
    const QByteArray start = data.trimmed().left(1);
    if (!data.trimmed().isEmpty() && start != "<" && !marked) {
        ctx.error(1, 1,
                  QStringLiteral("not an XML file: a configuration starts with '<' (<?xml ... "
                                 "?> or <roombot_config ...>)"));
        return false;
    }
    QXmlStreamReader xml(data);
    std::vector<Node*> stack;
    bool haveRoot = false;
    auto where = [&xml] {
        // (QXmlStreamReader counts columns from 0, diagnostics from 1)
        return std::make_pair(static_cast<int>(xml.lineNumber()),
                              static_cast<int>(xml.columnNumber()) + 1);
    };
    while (!xml.atEnd()) {
        const QXmlStreamReader::TokenType token = xml.readNext();
        const auto [line, column] = where();
        switch (token) {
            case QXmlStreamReader::DTD:
                if (xml.dtdName() != QLatin1String("roombot_config")) {
                    ctx.error(line, column,
                              QStringLiteral("the document type must be roombot_config, not '%1'")
                                  .arg(xml.dtdName().toString()));
                    return false;
                }
                if (xml.text().contains(QLatin1Char('['))) {
                    ctx.error(line, column,
                              QStringLiteral(
                                  "internal DTD subsets (entity declarations) are not allowed"));
                    return false;
                }
                break;
            case QXmlStreamReader::StartElement: {
                if (static_cast<int>(stack.size()) >= kMaxDepth) {
                    ctx.error(
                        line, column,
                        QStringLiteral("elements nested deeper than %1 levels").arg(kMaxDepth));
                    return false;
                }
                Node* node = nullptr;
                if (stack.empty()) {
                    if (haveRoot) {
                        ctx.error(line, column, QStringLiteral("more than one root element"));
                        return false;
                    }
                    haveRoot = true;
                    node = &root;
                } else {
                    stack.back()->children.emplace_back();
                    node = &stack.back()->children.back();
                }
                // (no namespaces: a prefixed or namespaced element is not the format's)
                if (!xml.namespaceUri().isEmpty() || !xml.namespaceDeclarations().isEmpty()) {
                    ctx.error(line, column,
                              QStringLiteral("XML namespaces are not part of the format (<%1>)")
                                  .arg(xml.qualifiedName().toString()));
                    return false;
                }
                node->name = xml.qualifiedName().toString();
                node->line = line;
                node->column = column;
                for (const QXmlStreamAttribute& a : xml.attributes())
                    node->attributes.emplace_back(a.qualifiedName().toString(),
                                                  a.value().toString());
                stack.push_back(node);
                break;
            }
            case QXmlStreamReader::EndElement:
                stack.pop_back();
                break;
            case QXmlStreamReader::Characters:
                if (!xml.isWhitespace()) {
                    const QString place = stack.empty()
                                              ? QStringLiteral("outside the root element")
                                              : QStringLiteral("in <%1>").arg(stack.back()->name);
                    ctx.error(line, column,
                              QStringLiteral("unexpected text '%1' %2")
                                  .arg(xml.text().toString().trimmed().left(40), place));
                    return false;
                }
                break;
            case QXmlStreamReader::Comment:
                if (!haveRoot && description.isEmpty())
                    description = xml.text().toString().simplified();
                break;
            case QXmlStreamReader::EntityReference:
                ctx.error(line, column,
                          QStringLiteral("entity references are not allowed ('&%1;')")
                              .arg(xml.name().toString()));
                return false;
            case QXmlStreamReader::Invalid:
                break;
            default:
                break;
        }
    }
    if (xml.hasError()) {
        const auto [line, column] = where();
        ctx.error(line, column, QStringLiteral("malformed XML: %1").arg(xml.errorString()));
        return false;
    }
    if (!haveRoot) {
        ctx.error(1, 1, QStringLiteral("the file has no root element"));
        return false;
    }
    return true;
}

// reads the attributes of one element, reporting unknown, missing and malformed ones
class Attributes {
public:
    Attributes(Context& ctx, const Node& node, std::initializer_list<const char*> allowed)
        : ctx_(ctx), node_(node) {
        for (const auto& [name, value] : node.attributes) {
            bool known = false;
            for (const char* a : allowed)
                known = known || name == QLatin1String(a);
            if (!known)
                ctx_.error(node_,
                           QStringLiteral("<%1>: unknown attribute '%2'").arg(node_.name, name));
        }
    }

    bool has(const char* name) const { return find(name) != nullptr; }

    QString text(const char* name, const QString& fallback = QString()) const {
        const QString* v = find(name);
        return v ? *v : fallback;
    }

    QString required(const char* name) const {
        const QString* v = find(name);
        if (!v) {
            ctx_.error(node_, QStringLiteral("<%1>: missing attribute '%2'")
                                  .arg(node_.name, QLatin1String(name)));
            return QString();
        }
        return *v;
    }

    double number(const char* name, double fallback, double min, double max) const {
        const QString* v = find(name);
        return v ? parseNumber(name, *v, min, max) : fallback;
    }

    double requiredNumber(const char* name, double min, double max) const {
        const QString* v = find(name);
        if (!v) {
            ctx_.error(node_, QStringLiteral("<%1>: missing attribute '%2'")
                                  .arg(node_.name, QLatin1String(name)));
            return 0.0;
        }
        return parseNumber(name, *v, min, max);
    }

    qint64 integer(const char* name, qint64 fallback, qint64 min, qint64 max) const {
        const QString* v = find(name);
        if (!v)
            return fallback;
        bool ok = false;
        const qint64 n = v->trimmed().toLongLong(&ok);
        if (!ok || n < min || n > max) {
            ctx_.error(node_, QStringLiteral(
                                  "<%1>: attribute '%2' must be an integer in [%3, %4], got '%5'")
                                  .arg(node_.name, QLatin1String(name))
                                  .arg(min)
                                  .arg(max)
                                  .arg(v->left(40)));
            return fallback;
        }
        return n;
    }

    /// One of the given words.
    QString choice(const char* name, const QString& fallback, const QStringList& choices) const {
        const QString* v = find(name);
        if (!v)
            return fallback;
        if (!choices.contains(*v)) {
            ctx_.error(node_, QStringLiteral("<%1>: attribute '%2' must be one of %3, got '%4'")
                                  .arg(node_.name, QLatin1String(name),
                                       choices.join(QStringLiteral(", ")), v->left(40)));
            return fallback;
        }
        return *v;
    }

    /// A closed choice of the file (model::Choices<E>); absent gives fallback.
    template <class E>
    E choice(const char* name, E fallback) const {
        return *choiceFromName<E>(choice(name, choiceName(fallback), choiceNames<E>()));
    }

private:
    const QString* find(const char* name) const {
        for (const auto& [n, v] : node_.attributes)
            if (n == QLatin1String(name))
                return &v;
        return nullptr;
    }

    double parseNumber(const char* name, const QString& text, double min, double max) const {
        bool ok = false;
        const double v = text.trimmed().toDouble(&ok);
        if (!ok || !std::isfinite(v)) {
            ctx_.error(node_,
                       QStringLiteral("<%1>: attribute '%2' must be a finite number, got '%3'")
                           .arg(node_.name, QLatin1String(name), text.left(40)));
            return 0.0;
        }
        if (v < min || v > max) {
            ctx_.error(node_, QStringLiteral("<%1>: attribute '%2' = %3 is out of range [%4, %5]")
                                  .arg(node_.name, QLatin1String(name), text.left(40))
                                  .arg(min)
                                  .arg(max));
            return 0.0;
        }
        return v;
    }

    Context& ctx_;
    const Node& node_;
};

// reports children whose names are not allowed or that appear too often
void checkChildren(Context& ctx, const Node& node,
                   const std::vector<std::pair<const char*, int>>& allowed) {
    std::map<QString, int> counts;
    for (const Node& c : node.children) {
        int max = -1;
        for (const auto& [name, m] : allowed)
            if (c.name == QLatin1String(name))
                max = m;
        if (max < 0) {
            ctx.error(c, QStringLiteral("unknown element <%1> in <%2>").arg(c.name, node.name));
            continue;
        }
        if (++counts[c.name] > max && max > 0)
            ctx.error(c,
                      QStringLiteral("<%1> may appear only once in <%2>").arg(c.name, node.name));
    }
}

const Node* firstChild(const Node& node, const char* name) {
    for (const Node& c : node.children)
        if (c.name == QLatin1String(name))
            return &c;
    return nullptr;
}

constexpr double kHuge = 1e9;      // bound for free-valued numbers
constexpr double kAngleMax = 1e5;  // bound for angles in degrees

bool isValidId(const QString& id) {
    if (id.isEmpty() || id.size() > 200)
        return false;
    const QChar first = id.front();
    if (!(first.isLetter() || first == QLatin1Char('_')))
        return false;
    for (QChar c : id)
        if (!(c.isLetterOrNumber() || c == QLatin1Char('_') || c == QLatin1Char('-') ||
              c == QLatin1Char('.')))
            return false;
    return true;
}

// where each id was defined, for messages about it
struct Locations {
    std::map<QString, const Node*> modules;
    std::map<QString, const Node*> neurons;
    std::map<QString, const Node*> connections;  // by child module id
};

struct Reader {
    Context& ctx;
    Locations where;
    std::vector<Module> modules;
    cpg::NetworkSpec network;
    RootPose rootPose;
    std::vector<std::pair<const Node*, QString>> links;  // link node, its child neuron id
    const Node* cpgNode = nullptr;

    cpg::ParamSpec readParam(const Node& n, QString* name) {
        checkChildren(ctx, n, {});
        Attributes a(ctx, n, {"name", "value", "open", "min", "max", "share"});
        *name = a.required("name");
        if (name->isEmpty() && a.has("name"))
            ctx.error(n, QStringLiteral("<param>: attribute 'name' must not be empty"));
        cpg::ParamSpec p;
        p.value = a.requiredNumber("value", -kHuge, kHuge);
        p.open =
            a.choice("open", QStringLiteral("false"),
                     {QStringLiteral("true"), QStringLiteral("false")}) == QLatin1String("true");
        p.share = a.text("share");
        if (p.open) {
            if (!a.has("min") || !a.has("max")) {
                ctx.error(n, QStringLiteral("<param> '%1': an open parameter needs 'min' and 'max'")
                                 .arg(*name));
                return p;
            }
            p.min = a.number("min", 0, -kHuge, kHuge);
            p.max = a.number("max", 0, -kHuge, kHuge);
            if (!(p.min < p.max))
                ctx.error(n, QStringLiteral("<param> '%1': min must be less than max").arg(*name));
            else if (p.value < p.min || p.value > p.max)
                ctx.error(n,
                          QStringLiteral("<param> '%1': value %2 is outside [min, max] = [%3, %4]")
                              .arg(*name)
                              .arg(p.value)
                              .arg(p.min)
                              .arg(p.max));
        } else if (a.has("min") || a.has("max") || a.has("share")) {
            ctx.error(
                n,
                QStringLiteral("<param> '%1': min, max and share need open=\"true\"").arg(*name));
        }
        return p;
    }

    cpg::ParamMap readParams(const Node& owner) {
        cpg::ParamMap params;
        for (const Node& c : owner.children) {
            if (c.name != QLatin1String("param"))
                continue;
            QString name;
            const cpg::ParamSpec p = readParam(c, &name);
            if (params.count(name))
                ctx.error(
                    c,
                    QStringLiteral("parameter '%1' is given twice in <%2>").arg(name, owner.name));
            params[name] = p;
        }
        return params;
    }

    void readNeuron(const Node& n, const QString& moduleId) {
        checkChildren(ctx, n, {{"param", 0}, {"link", 0}});
        Attributes a(ctx, n, {"id", "joint", "sign", "servo_offset"});
        cpg::NeuronSpec spec;
        spec.id = a.required("id");
        spec.module = moduleId;
        spec.joint = static_cast<int>(a.integer("joint", 0, 0, kJointCount - 1));
        if (!a.has("joint"))
            ctx.error(n, QStringLiteral("<neuron>: missing attribute 'joint'"));
        spec.sign =
            a.choice("sign", QStringLiteral("1"), {QStringLiteral("1"), QStringLiteral("-1")})
                .toDouble();
        spec.servoOffset = a.number("servo_offset", 0, -kAngleMax, kAngleMax);
        spec.params = readParams(n);
        for (const Node& c : n.children) {
            if (c.name != QLatin1String("link"))
                continue;
            checkChildren(ctx, c, {{"param", 0}});
            Attributes la(ctx, c, {"from"});
            cpg::LinkSpec link;
            link.from = la.required("from");
            link.params = readParams(c);
            for (const cpg::LinkSpec& other : spec.links)
                if (other.from == link.from)
                    ctx.error(c, QStringLiteral("neuron '%1' has two links from '%2'")
                                     .arg(spec.id, link.from));
            spec.links.push_back(link);
            links.emplace_back(&c, spec.id);
        }
        if (!spec.id.isEmpty() && !isValidId(spec.id))
            ctx.error(
                n, QStringLiteral("neuron id '%1' must start with a letter and hold only letters, "
                                  "digits, '_', '-' and '.'")
                       .arg(spec.id.left(40)));
        else if (where.neurons.count(spec.id) || where.modules.count(spec.id))
            ctx.error(n, QStringLiteral("id '%1' is already used").arg(spec.id));
        where.neurons[spec.id] = &n;
        network.neurons.push_back(spec);
    }

    void readModule(const Node& n, const QString& parentId) {
        checkChildren(
            ctx, n,
            {{"pose", 1}, {"connection", 1}, {"joints", 1}, {"neuron_list", 1}, {"module", 0}});
        Attributes a(ctx, n, {"id", "name"});
        Module m;
        m.id = a.required("id");
        m.name = a.text("name");
        if (!m.id.isEmpty() && !isValidId(m.id))
            ctx.error(
                n, QStringLiteral("module id '%1' must start with a letter and hold only letters, "
                                  "digits, '_', '-' and '.'")
                       .arg(m.id.left(40)));
        else if (where.modules.count(m.id) || where.neurons.count(m.id))
            ctx.error(n, QStringLiteral("id '%1' is already used").arg(m.id));
        where.modules[m.id] = &n;
        if (static_cast<int>(modules.size()) >= kMaxModules) {
            ctx.error(n, QStringLiteral("a robot may have at most %1 modules").arg(kMaxModules));
            return;
        }

        const Node* pose = firstChild(n, "pose");
        const Node* connection = firstChild(n, "connection");
        if (parentId.isEmpty()) {
            if (connection)
                ctx.error(*connection,
                          QStringLiteral("the root module has no parent to connect to"));
            if (pose) {
                checkChildren(ctx, *pose, {});
                Attributes pa(ctx, *pose, {"x", "y", "z", "roll", "pitch", "yaw"});
                rootPose.x = pa.number("x", 0, -kHuge, kHuge);
                rootPose.y = pa.number("y", 0, -kHuge, kHuge);
                rootPose.z = pa.number("z", 0, -kHuge, kHuge);
                rootPose.roll = pa.number("roll", 0, -kAngleMax, kAngleMax);
                rootPose.pitch = pa.number("pitch", 0, -kAngleMax, kAngleMax);
                rootPose.yaw = pa.number("yaw", 0, -kAngleMax, kAngleMax);
            }
        } else {
            if (pose)
                ctx.error(*pose,
                          QStringLiteral(
                              "only the root module has a <pose>; module '%1' is placed by its "
                              "connection")
                              .arg(m.id));
            if (!connection) {
                ctx.error(n, QStringLiteral("module '%1' needs a <connection> to its parent '%2'")
                                 .arg(m.id, parentId));
            } else {
                checkChildren(ctx, *connection, {});
                Attributes ca(ctx, *connection, {"parent_face", "face", "rotation"});
                Connection c;
                c.parent = parentId;
                const QString pf = ca.required("parent_face");
                const QString cf = ca.required("face");
                const auto parentFace = faceFromName(pf);
                const auto childFace = faceFromName(cf);
                const QString faces =
                    QStringLiteral("A-x, A-y, A-z, A+y, A+z, B-y, B+z, B+x, B+y, B-z");
                if (!pf.isEmpty() && !parentFace)
                    ctx.error(*connection,
                              QStringLiteral("<connection>: unknown parent_face '%1' (faces: %2)")
                                  .arg(pf.left(20), faces));
                if (!cf.isEmpty() && !childFace)
                    ctx.error(*connection,
                              QStringLiteral("<connection>: unknown face '%1' (faces: %2)")
                                  .arg(cf.left(20), faces));
                c.parentFace = parentFace.value_or(Face::AmX);
                c.childFace = childFace.value_or(Face::AmX);
                const QString rot = ca.choice("rotation", QStringLiteral("0"),
                                              {QStringLiteral("0"), QStringLiteral("90"),
                                               QStringLiteral("180"), QStringLiteral("270")});
                c.rotation = rot.toInt() / 90;
                m.connection = c;
                where.connections[m.id] = connection;
            }
        }
        if (const Node* joints = firstChild(n, "joints")) {
            checkChildren(ctx, *joints, {});
            Attributes ja(ctx, *joints, {"j0", "j1", "j2"});
            m.joints = {ja.number("j0", 0, -kAngleMax, kAngleMax),
                        ja.number("j1", 0, -kAngleMax, kAngleMax),
                        ja.number("j2", 0, -kAngleMax, kAngleMax)};
        }
        modules.push_back(m);
        if (const Node* neurons = firstChild(n, "neuron_list")) {
            checkChildren(ctx, *neurons, {{"neuron", 0}});
            Attributes(ctx, *neurons, {});
            for (const Node& c : neurons->children)
                if (c.name == QLatin1String("neuron"))
                    readNeuron(c, m.id);
        }
        for (const Node& c : n.children)
            if (c.name == QLatin1String("module"))
                readModule(c, m.id);
    }

    void readCpg(const Node& n) {
        cpgNode = &n;
        checkChildren(ctx, n, {{"param", 0}});
        Attributes a(ctx, n, {"model", "gait"});
        network.model = a.required("model");
        network.gait = a.text("gait");
        network.globals = readParams(n);
    }

    // references and faces across the tree, located where they were written
    void checkReferences() {
        std::map<QString, std::set<int>> usedFaces;
        for (const Module& m : modules) {
            if (!m.connection)
                continue;
            const Connection& c = *m.connection;
            const Node* at = where.connections[m.id];
            auto& parentFaces = usedFaces[c.parent];
            if (!parentFaces.insert(static_cast<int>(c.parentFace)).second)
                ctx.error(*at, QStringLiteral("face %1 of module '%2' is already used")
                                   .arg(faceName(c.parentFace), c.parent));
            usedFaces[m.id].insert(static_cast<int>(c.childFace));
        }
        std::set<std::pair<QString, int>> drivenJoints;
        for (const cpg::NeuronSpec& n : network.neurons)
            if (!drivenJoints.insert({n.module, n.joint}).second)
                ctx.error(*where.neurons[n.id],
                          QStringLiteral("joint %1 of module '%2' already has a neuron")
                              .arg(n.joint)
                              .arg(n.module));
        for (const auto& [node, child] : links) {
            Attributes la(ctx, *node, {"from"});
            const QString from = la.text("from");
            if (!from.isEmpty() && !where.neurons.count(from))
                ctx.error(*node, QStringLiteral("neuron '%1' has a link from unknown neuron '%2'")
                                     .arg(child, from.left(40)));
        }
    }

    // open parameters with one share name must agree on their bounds
    void checkShares() {
        std::map<QString, std::pair<double, double>> bounds;
        auto check = [&](const cpg::ParamSpec& p, const Node& at, const QString& what) {
            if (!p.open || p.share.isEmpty())
                return;
            const auto it = bounds.find(p.share);
            if (it == bounds.end())
                bounds[p.share] = {p.min, p.max};
            else if (it->second.first != p.min || it->second.second != p.max)
                ctx.error(at,
                          QStringLiteral(
                              "%1: share group '%2' has bounds [%3, %4] elsewhere, not [%5, %6]")
                              .arg(what, p.share)
                              .arg(it->second.first)
                              .arg(it->second.second)
                              .arg(p.min)
                              .arg(p.max));
        };
        for (const auto& [name, p] : network.globals)
            check(p, *cpgNode, QStringLiteral("cpg parameter '%1'").arg(name));
        for (const cpg::NeuronSpec& n : network.neurons) {
            for (const auto& [name, p] : n.params)
                check(p, *where.neurons[n.id],
                      QStringLiteral("neuron '%1' parameter '%2'").arg(n.id, name));
            for (const cpg::LinkSpec& l : n.links)
                for (const auto& [name, p] : l.params)
                    check(
                        p, *where.neurons[n.id],
                        QStringLiteral("link '%1' -> '%2' parameter '%3'").arg(l.from, n.id, name));
        }
    }
};

void readSimulation(Context& ctx, const Node& n, SimulationSettings& s) {
    checkChildren(ctx, n, {});
    Attributes a(ctx, n,
                 {"duration",    "time_step",         "control_step",    "settle_time",
                  "gravity",     "friction",          "solver",          "solver_iterations",
                  "idle_joints", "contact_stiffness", "contact_damping", "friction_creep",
                  "mass_scale",  "robustness",        "robustness_seed", "trials",
                  "cpg",         "bus_delay",         "bus_loss",        "bus_seed",
                  "engine",      "mujoco_time_step"});
    s.engine = a.choice("engine", s.engine);
    s.mujocoTimeStep = a.number("mujoco_time_step", s.mujocoTimeStep, 1e-5, 0.1);
    s.duration = a.number("duration", s.duration, 1e-3, 1e5);
    s.timeStep = a.number("time_step", s.timeStep, 1e-5, 0.1);
    s.controlStep = a.number("control_step", s.controlStep, 1e-5, 1.0);
    if (a.text("settle_time") == QLatin1String("auto")) {
        s.settleAuto = true;
        s.settleTime = 0;
    } else if (a.has("settle_time")) {
        s.settleAuto = false;
        s.settleTime = a.number("settle_time", s.settleTime, 0, 1e5);
    }
    s.gravity = a.number("gravity", s.gravity, 0, 100);
    s.friction = a.number("friction", s.friction, 0, 100);
    s.solver = a.choice("solver", s.solver);
    s.solverIterations =
        static_cast<int>(a.integer("solver_iterations", s.solverIterations, 1, 10000));
    s.idleJoints = a.choice("idle_joints", s.idleJoints);
    s.contactStiffness = a.number("contact_stiffness", s.contactStiffness, 1, 1e9);
    s.contactDamping = a.number("contact_damping", s.contactDamping, 0, 1e7);
    s.frictionCreep = a.number("friction_creep", s.frictionCreep, 0, 1);
    s.massScale = a.number("mass_scale", s.massScale, 0.01, 100);
    s.robustness = static_cast<int>(a.integer("robustness", s.robustness, 0, kMaxRobustness));
    s.robustnessSeed =
        static_cast<int>(a.integer("robustness_seed", s.robustnessSeed, 0, 2147483647));
    s.trials = static_cast<int>(a.integer("trials", s.trials, 1, 1000));
    s.cpg = a.choice("cpg", s.cpg);
    s.busDelay = a.number("bus_delay", s.busDelay, 0, 10);
    s.busLoss = a.number("bus_loss", s.busLoss, 0, 1);
    s.busSeed = static_cast<int>(a.integer("bus_seed", s.busSeed, 0, 2147483647));
    for (const QString& problem : simulationSettingsProblems(s))
        ctx.error(n, QStringLiteral("<simulation>: ") + problem);
}

void readServo(Context& ctx, const Node& n, ServoSettings& s) {
    checkChildren(ctx, n, {});
    Attributes a(ctx, n,
                 {"controller", "kp", "ki", "kd", "max_speed", "max_torque", "brake_torque"});
    s.controller = a.choice("controller", s.controller);
    s.kp = a.number("kp", s.kp, 0, 1e6);
    s.ki = a.number("ki", s.ki, 0, 1e6);
    s.kd = a.number("kd", s.kd, 0, 1e6);
    s.maxSpeed = a.number("max_speed", s.maxSpeed, 1e-3, 1e3);
    s.maxTorque = a.number("max_torque", s.maxTorque, 1e-3, 1e4);
    s.brakeTorque = a.number("brake_torque", s.brakeTorque, 1e-3, 1e4);
}

void readOptimizer(Context& ctx, const Node& n, OptimizerSpec& o) {
    checkChildren(ctx, n, {{"setting", 0}});
    Attributes a(ctx, n, {"algorithm", "seed", "iterations"});
    o.algorithm = a.choice("algorithm", o.algorithm,
                           {QStringLiteral("pso"), QStringLiteral("cmaes"),
                            QStringLiteral("powell"), QStringLiteral("random")});
    o.seed = static_cast<quint64>(
        a.integer("seed", static_cast<qint64>(o.seed), 0, std::numeric_limits<qint64>::max()));
    o.iterations = static_cast<int>(a.integer("iterations", o.iterations, 1, 1000000));
    std::map<QString, const Node*> where;
    for (const Node& c : n.children) {
        if (c.name != QLatin1String("setting"))
            continue;
        checkChildren(ctx, c, {});
        Attributes sa(ctx, c, {"name", "value"});
        const QString name = sa.required("name");
        const QString value = sa.required("value");
        if (o.settings.count(name))
            ctx.error(c, QStringLiteral("optimizer setting '%1' is given twice").arg(name));
        o.settings[name] = value;
        where[name] = &c;
    }
    if (ctx.failed())
        return;
    // the settings as the optimizer will read them: names known, values in their ranges
    optim::SettingsMap map;
    for (const auto& [name, value] : o.settings)
        map[name] = value;
    if (!map.contains(QStringLiteral("max_iterations")))
        map[QStringLiteral("max_iterations")] = QString::number(o.iterations);
    try {
        optim::checkSettings(o.algorithm, map);
    } catch (const Error& e) {
        const auto at = where.find(e.subject());
        ctx.error(at != where.end() ? *at->second : n, e.message());
    }
}

}  // namespace

QString ConfigReadResult::errorText() const {
    QStringList lines;
    for (const Diagnostic& d : errors)
        lines << d.toString();
    return lines.join(QLatin1Char('\n'));
}

ConfigReadResult parseConfig(const QByteArray& data, const QString& fileName) {
    Context ctx{fileName, {}};
    ConfigReadResult result;
    Node root;
    QString description;
    if (data.size() > kMaxConfigFileBytes) {
        ctx.error(1, 1,
                  QStringLiteral("the file is larger than %1 MiB").arg(kMaxConfigFileBytes >> 20));
        result.errors = ctx.errors;
        return result;
    }
    if (!scanTags(data, ctx) || !buildTree(data, ctx, root, description)) {
        result.errors = ctx.errors;
        return result;
    }
    if (root.name != QLatin1String("roombot_config")) {
        ctx.error(
            root,
            QStringLiteral("the root element must be <roombot_config>, not <%1>").arg(root.name));
        result.errors = ctx.errors;
        return result;
    }

    RobotConfig config;
    config.description = description;
    // a file that gives no settle_time measures the distance from rest
    config.simulation.settleAuto = true;
    checkChildren(ctx, root, {{"module_tree", 1}, {"parameter", 1}, {"optimizer", 1}});
    {
        Attributes a(ctx, root, {"version", "name"});
        const QString version = a.required("version");
        if (!version.isEmpty() && version != QString::number(kConfigVersion))
            ctx.error(root, QStringLiteral(
                                "unsupported format version '%1' (this program reads version %2)")
                                .arg(version.left(20))
                                .arg(kConfigVersion));
        config.name = a.text("name");
    }

    Reader reader{ctx, {}, {}, {}, {}, {}, nullptr};
    const Node* tree = firstChild(root, "module_tree");
    if (!tree) {
        ctx.error(root, QStringLiteral("<roombot_config> needs a <module_tree>"));
    } else {
        checkChildren(ctx, *tree, {{"cpg", 1}, {"module", 1}});
        Attributes(ctx, *tree, {});
        if (const Node* cpg = firstChild(*tree, "cpg"))
            reader.readCpg(*cpg);
        if (const Node* rootModule = firstChild(*tree, "module"))
            reader.readModule(*rootModule, QString());
        else
            ctx.error(*tree, QStringLiteral("<module_tree> needs a root <module>"));
    }
    if (const Node* parameter = firstChild(root, "parameter")) {
        checkChildren(ctx, *parameter, {{"simulation", 1}, {"servo", 1}});
        Attributes(ctx, *parameter, {});
        if (const Node* s = firstChild(*parameter, "simulation"))
            readSimulation(ctx, *s, config.simulation);
        if (const Node* s = firstChild(*parameter, "servo"))
            readServo(ctx, *s, config.servo);
    }
    if (const Node* optimizer = firstChild(root, "optimizer"))
        readOptimizer(ctx, *optimizer, config.optimizer);

    if (!ctx.failed()) {
        reader.checkReferences();
        reader.checkShares();
    }
    if (!ctx.failed()) {
        // a problem is reported at the element of the module or neuron it is about
        const auto locate = [&](const QString& subject, const Node* fallback) {
            if (const auto n = reader.where.neurons.find(subject); n != reader.where.neurons.end())
                return n->second;
            if (const auto m = reader.where.modules.find(subject); m != reader.where.modules.end())
                return m->second;
            return fallback;
        };
        QString why;
        QString subject;
        auto built = RobotDesign::fromModules(reader.modules, reader.rootPose, reader.network, &why,
                                              &subject);
        if (!built) {
            ctx.error(*locate(subject, tree), why);
        } else {
            config.design = *built;
            // the CPG must build: parameter names and values for its model, at the neuron
            try {
                cpg::Network network(config.design.network());
            } catch (const Error& e) {
                ctx.error(*locate(e.subject(), reader.cpgNode ? reader.cpgNode : tree),
                          e.message());
            }
        }
    }
    if (ctx.failed()) {
        result.errors = ctx.errors;
        return result;
    }
    for (const auto& [id, node] : reader.where.modules)
        result.places[id] = {fileName, node->line, node->column, QString()};
    for (const auto& [id, node] : reader.where.neurons)
        result.places[id] = {fileName, node->line, node->column, QString()};
    if (const Node* rootModule = tree ? firstChild(*tree, "module") : nullptr)
        result.places[QString()] = {fileName, rootModule->line, rootModule->column, QString()};
    if (const Node* parameter = firstChild(root, "parameter"))
        for (const char* element : {"simulation", "servo"})
            if (const Node* s = firstChild(*parameter, element))
                result.places[QStringLiteral("<%1>").arg(QLatin1String(element))] = {
                    fileName, s->line, s->column, QString()};
    result.config = std::move(config);
    return result;
}

Diagnostic ConfigReadResult::at(const QString& subject, const QString& message) const {
    auto place = places.find(subject);
    if (place == places.end())
        place = places.find(QString());
    Diagnostic d = place != places.end() ? place->second : Diagnostic{};
    d.message = message;
    return d;
}

ConfigReadResult readConfigFile(const QString& path) {
    ConfigReadResult result;
    QString error;
    const std::optional<QByteArray> bytes = readRegularFile(path, kMaxConfigFileBytes, &error);
    if (!bytes) {
        result.errors.push_back({QString(), 0, 0, error});
        return result;
    }
    return parseConfig(*bytes, path);
}

namespace {

QString num(double v) {
    return QString::number(v, 'g', QLocale::FloatingPointShortest);
}

void writeParams(QXmlStreamWriter& w, const cpg::ParamMap& params) {
    for (const auto& [name, p] : params) {
        w.writeEmptyElement(QStringLiteral("param"));
        w.writeAttribute(QStringLiteral("name"), name);
        w.writeAttribute(QStringLiteral("value"), num(p.value));
        if (p.open) {
            w.writeAttribute(QStringLiteral("open"), QStringLiteral("true"));
            w.writeAttribute(QStringLiteral("min"), num(p.min));
            w.writeAttribute(QStringLiteral("max"), num(p.max));
            if (!p.share.isEmpty())
                w.writeAttribute(QStringLiteral("share"), p.share);
        }
    }
}

void writeModule(QXmlStreamWriter& w, const RobotDesign& d, int index) {
    const Module& m = d.modules()[static_cast<size_t>(index)];
    w.writeStartElement(QStringLiteral("module"));
    w.writeAttribute(QStringLiteral("id"), m.id);
    if (!m.name.isEmpty())
        w.writeAttribute(QStringLiteral("name"), m.name);
    if (!m.connection) {
        const RootPose& p = d.rootPose();
        w.writeEmptyElement(QStringLiteral("pose"));
        w.writeAttribute(QStringLiteral("x"), num(p.x));
        w.writeAttribute(QStringLiteral("y"), num(p.y));
        w.writeAttribute(QStringLiteral("z"), num(p.z));
        w.writeAttribute(QStringLiteral("roll"), num(p.roll));
        w.writeAttribute(QStringLiteral("pitch"), num(p.pitch));
        w.writeAttribute(QStringLiteral("yaw"), num(p.yaw));
    } else {
        w.writeEmptyElement(QStringLiteral("connection"));
        w.writeAttribute(QStringLiteral("parent_face"), faceName(m.connection->parentFace));
        w.writeAttribute(QStringLiteral("face"), faceName(m.connection->childFace));
        w.writeAttribute(QStringLiteral("rotation"), QString::number(m.connection->rotation * 90));
    }
    w.writeEmptyElement(QStringLiteral("joints"));
    w.writeAttribute(QStringLiteral("j0"), num(m.joints[0]));
    w.writeAttribute(QStringLiteral("j1"), num(m.joints[1]));
    w.writeAttribute(QStringLiteral("j2"), num(m.joints[2]));

    bool hasNeurons = false;
    for (const cpg::NeuronSpec& n : d.network().neurons)
        hasNeurons = hasNeurons || n.module == m.id;
    if (hasNeurons) {
        w.writeStartElement(QStringLiteral("neuron_list"));
        for (const cpg::NeuronSpec& n : d.network().neurons) {
            if (n.module != m.id)
                continue;
            w.writeStartElement(QStringLiteral("neuron"));
            w.writeAttribute(QStringLiteral("id"), n.id);
            w.writeAttribute(QStringLiteral("joint"), QString::number(n.joint));
            w.writeAttribute(QStringLiteral("sign"),
                             n.sign < 0 ? QStringLiteral("-1") : QStringLiteral("1"));
            w.writeAttribute(QStringLiteral("servo_offset"), num(n.servoOffset));
            writeParams(w, n.params);
            for (const cpg::LinkSpec& l : n.links) {
                w.writeStartElement(QStringLiteral("link"));
                w.writeAttribute(QStringLiteral("from"), l.from);
                writeParams(w, l.params);
                w.writeEndElement();
            }
            w.writeEndElement();
        }
        w.writeEndElement();
    }
    for (int c : d.children(index))
        writeModule(w, d, c);
    w.writeEndElement();
}

}  // namespace

QByteArray writeConfig(const RobotConfig& config) {
    QByteArray out;
    QXmlStreamWriter w(&out);
    w.setAutoFormatting(true);
    w.setAutoFormattingIndent(2);
    w.writeStartDocument();
    w.writeDTD(QStringLiteral("<!DOCTYPE roombot_config PUBLIC \"%1\" \"roombot_config.dtd\">")
                   .arg(QLatin1String(kConfigPublicId)));
    if (!config.description.isEmpty()) {
        // a comment cannot hold "--"
        QString text = config.description.simplified();
        text.replace(QStringLiteral("--"), QStringLiteral("- -"));
        // wrapped at 90 columns; reading joins the lines again
        QString wrapped;
        int lineLength = 0;
        for (const QString& word : text.split(QLatin1Char(' '))) {
            if (lineLength > 0 && lineLength + word.size() > 90) {
                wrapped += QStringLiteral("\n     ");
                lineLength = 0;
            } else if (!wrapped.isEmpty()) {
                wrapped += QLatin1Char(' ');
            }
            wrapped += word;
            lineLength += word.size() + 1;
        }
        w.writeComment(QLatin1Char(' ') + wrapped + QLatin1Char(' '));
    }
    w.writeStartElement(QStringLiteral("roombot_config"));
    w.writeAttribute(QStringLiteral("version"), QString::number(kConfigVersion));
    if (!config.name.isEmpty())
        w.writeAttribute(QStringLiteral("name"), config.name);

    w.writeStartElement(QStringLiteral("module_tree"));
    const cpg::NetworkSpec& net = config.design.network();
    w.writeStartElement(QStringLiteral("cpg"));
    w.writeAttribute(QStringLiteral("model"), net.model);
    if (!net.gait.isEmpty())
        w.writeAttribute(QStringLiteral("gait"), net.gait);
    writeParams(w, net.globals);
    w.writeEndElement();
    writeModule(w, config.design, 0);
    w.writeEndElement();

    w.writeStartElement(QStringLiteral("parameter"));
    const SimulationSettings& s = config.simulation;
    w.writeEmptyElement(QStringLiteral("simulation"));
    w.writeAttribute(QStringLiteral("duration"), num(s.duration));
    w.writeAttribute(QStringLiteral("time_step"), num(s.timeStep));
    w.writeAttribute(QStringLiteral("control_step"), num(s.controlStep));
    w.writeAttribute(QStringLiteral("settle_time"),
                     s.settleAuto ? QStringLiteral("auto") : num(s.settleTime));
    w.writeAttribute(QStringLiteral("gravity"), num(s.gravity));
    w.writeAttribute(QStringLiteral("friction"), num(s.friction));
    w.writeAttribute(QStringLiteral("solver"), choiceName(s.solver));
    w.writeAttribute(QStringLiteral("solver_iterations"), QString::number(s.solverIterations));
    w.writeAttribute(QStringLiteral("idle_joints"), choiceName(s.idleJoints));
    w.writeAttribute(QStringLiteral("contact_stiffness"), num(s.contactStiffness));
    w.writeAttribute(QStringLiteral("contact_damping"), num(s.contactDamping));
    if (s.frictionCreep != kFrictionCreep)
        w.writeAttribute(QStringLiteral("friction_creep"), num(s.frictionCreep));
    if (s.massScale != 1.0)
        w.writeAttribute(QStringLiteral("mass_scale"), num(s.massScale));
    if (s.robustness != 0 || s.robustnessSeed != 1) {
        w.writeAttribute(QStringLiteral("robustness"), QString::number(s.robustness));
        w.writeAttribute(QStringLiteral("robustness_seed"), QString::number(s.robustnessSeed));
    }
    w.writeAttribute(QStringLiteral("trials"), QString::number(s.trials));
    if (s.cpg != CpgMode::Central) {
        w.writeAttribute(QStringLiteral("cpg"), choiceName(s.cpg));
        w.writeAttribute(QStringLiteral("bus_delay"), num(s.busDelay));
        w.writeAttribute(QStringLiteral("bus_loss"), num(s.busLoss));
        w.writeAttribute(QStringLiteral("bus_seed"), QString::number(s.busSeed));
    }
    if (s.engine != Engine::Ode)
        w.writeAttribute(QStringLiteral("engine"), choiceName(s.engine));
    if (s.engine != Engine::Ode || s.mujocoTimeStep != kMujocoTimeStep)
        w.writeAttribute(QStringLiteral("mujoco_time_step"), num(s.mujocoTimeStep));
    const ServoSettings& v = config.servo;
    w.writeEmptyElement(QStringLiteral("servo"));
    w.writeAttribute(QStringLiteral("controller"), choiceName(v.controller));
    w.writeAttribute(QStringLiteral("kp"), num(v.kp));
    w.writeAttribute(QStringLiteral("ki"), num(v.ki));
    w.writeAttribute(QStringLiteral("kd"), num(v.kd));
    w.writeAttribute(QStringLiteral("max_speed"), num(v.maxSpeed));
    w.writeAttribute(QStringLiteral("max_torque"), num(v.maxTorque));
    if (v.brakeTorque != kServoBrakeTorque)
        w.writeAttribute(QStringLiteral("brake_torque"), num(v.brakeTorque));
    w.writeEndElement();

    const OptimizerSpec& o = config.optimizer;
    w.writeStartElement(QStringLiteral("optimizer"));
    w.writeAttribute(QStringLiteral("algorithm"), o.algorithm);
    w.writeAttribute(QStringLiteral("seed"), QString::number(o.seed));
    w.writeAttribute(QStringLiteral("iterations"), QString::number(o.iterations));
    for (const auto& [name, value] : o.settings) {
        w.writeEmptyElement(QStringLiteral("setting"));
        w.writeAttribute(QStringLiteral("name"), name);
        w.writeAttribute(QStringLiteral("value"), value);
    }
    w.writeEndElement();

    w.writeEndElement();
    w.writeEndDocument();
    return out;
}

bool saveConfigFile(const RobotConfig& config, const QString& path, QString* error) {
    return writeFileSafely(path, writeConfig(config), error);
}

}  // namespace roombots::model
