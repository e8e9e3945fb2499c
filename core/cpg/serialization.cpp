#include "core/cpg/serialization.h"

#include "core/util/error.h"

#include <QDataStream>
#include <cmath>

namespace roombots::cpg {

namespace {

enum class Kind : quint8 { State = 1, Link = 2, Param = 3 };

// at most this many values per item: more is garbage
constexpr int kMaxValues = 255;

const char* kindName(Kind kind) {
    switch (kind) {
        case Kind::State:
            return "states";
        case Kind::Link:
            return "links";
        case Kind::Param:
            return "params";
    }
    return "?";
}

QDataStream& configure(QDataStream& s) {
    s.setVersion(QDataStream::Qt_5_15);
    s.setByteOrder(QDataStream::BigEndian);
    s.setFloatingPointPrecision(QDataStream::DoublePrecision);
    return s;
}

// header and item count
void writeHeader(QDataStream& out, Kind kind, const QString& model, size_t count) {
    const QByteArray name = model.toUtf8().left(255);
    out << kSerializationMagic << kSerializationVersion << quint8(kind) << quint8(name.size());
    out.writeRawData(name.constData(), name.size());
    out << quint32(count);
}

void writeValues(QDataStream& out, const std::vector<double>& values) {
    Q_ASSERT(values.size() <= size_t(kMaxValues));
    out << quint8(values.size());
    for (double v : values)
        out << v;
}

// a reader that turns every problem into an Error naming what was read
class Reader {
public:
    Reader(const QByteArray& bytes, Kind kind) : bytes_(bytes), in_(bytes), kind_(kind) {
        configure(in_);
    }

    [[noreturn]] void fail(const QString& what) const {
        throw Error(QStringLiteral("cannot read CPG %1: %2")
                        .arg(QString::fromLatin1(kindName(kind_)), what));
    }

    void check() {
        if (in_.status() != QDataStream::Ok)
            fail(QStringLiteral("the data is truncated"));
    }

    // header; returns the item count
    quint32 header(const QString& model, int minItemSize) {
        quint32 magic = 0;
        quint16 version = 0;
        quint8 kind = 0, nameSize = 0;
        in_ >> magic;
        check();
        if (magic != kSerializationMagic)
            fail(QStringLiteral("not CPG data (bad magic number)"));
        in_ >> version;
        check();
        if (version != kSerializationVersion)
            fail(QStringLiteral("unsupported version %1 (this program reads version %2)")
                     .arg(version)
                     .arg(kSerializationVersion));
        in_ >> kind;
        check();
        if (kind != quint8(kind_))
            fail(QStringLiteral("the data holds something else (kind %1)").arg(kind));
        in_ >> nameSize;
        check();
        QByteArray name(nameSize, '\0');
        if (in_.readRawData(name.data(), nameSize) != nameSize)
            fail(QStringLiteral("the data is truncated"));
        if (QString::fromUtf8(name) != model)
            fail(QStringLiteral("the data is for model '%1', expected '%2'")
                     .arg(QString::fromUtf8(name), model));
        quint32 count = 0;
        in_ >> count;
        check();
        // each item needs at least minItemSize bytes: a larger count is garbage
        if (qint64(count) * minItemSize > remaining())
            fail(QStringLiteral("the data is truncated (%1 items announced)").arg(count));
        return count;
    }

    qint64 remaining() const { return bytes_.size() - in_.device()->pos(); }

    int index(const char* what) {
        qint32 i = 0;
        in_ >> i;
        check();
        if (i < 0)
            fail(QStringLiteral("negative %1 index %2").arg(QString::fromLatin1(what)).arg(i));
        return i;
    }

    double number() {
        double v = 0.0;
        in_ >> v;
        check();
        if (!std::isfinite(v))
            fail(QStringLiteral("a value is not a finite number"));
        return v;
    }

    std::vector<double> values() {
        quint8 n = 0;
        in_ >> n;
        check();
        if (qint64(n) * 8 > remaining())
            fail(QStringLiteral("the data is truncated"));
        std::vector<double> v(n);
        for (double& x : v)
            x = number();
        return v;
    }

    void end() {
        if (!in_.atEnd())
            fail(QStringLiteral("%1 unexpected bytes after the data").arg(remaining()));
    }

private:
    const QByteArray& bytes_;
    QDataStream in_;
    Kind kind_;
};

}  // namespace

QByteArray serializeStates(const QString& model, const std::vector<State>& states) {
    QByteArray bytes;
    QDataStream out(&bytes, QIODevice::WriteOnly);
    configure(out);
    writeHeader(out, Kind::State, model, states.size());
    for (const State& s : states) {
        out << qint32(s.neuron) << s.time;
        writeValues(out, s.values);
    }
    return bytes;
}

std::vector<State> deserializeStates(const QByteArray& bytes, const QString& model) {
    Reader r(bytes, Kind::State);
    const quint32 count = r.header(model, 4 + 8 + 1);
    std::vector<State> states(count);
    for (State& s : states) {
        s.neuron = r.index("neuron");
        s.time = r.number();
        s.values = r.values();
    }
    r.end();
    return states;
}

QByteArray serializeLinks(const QString& model, const std::vector<Link>& links) {
    QByteArray bytes;
    QDataStream out(&bytes, QIODevice::WriteOnly);
    configure(out);
    writeHeader(out, Kind::Link, model, links.size());
    for (const Link& l : links) {
        out << qint32(l.from) << qint32(l.to);
        writeValues(out, l.values);
    }
    return bytes;
}

std::vector<Link> deserializeLinks(const QByteArray& bytes, const QString& model) {
    Reader r(bytes, Kind::Link);
    const quint32 count = r.header(model, 4 + 4 + 1);
    std::vector<Link> links(count);
    for (Link& l : links) {
        l.from = r.index("parent neuron");
        l.to = r.index("child neuron");
        l.values = r.values();
    }
    r.end();
    return links;
}

QByteArray serializeParams(const QString& model, const std::vector<Param>& params) {
    QByteArray bytes;
    QDataStream out(&bytes, QIODevice::WriteOnly);
    configure(out);
    writeHeader(out, Kind::Param, model, params.size());
    for (const Param& p : params) {
        out << qint32(p.neuron);
        writeValues(out, p.values);
    }
    return bytes;
}

std::vector<Param> deserializeParams(const QByteArray& bytes, const QString& model) {
    Reader r(bytes, Kind::Param);
    const quint32 count = r.header(model, 4 + 1);
    std::vector<Param> params(count);
    for (Param& p : params) {
        p.neuron = r.index("neuron");
        p.values = r.values();
    }
    r.end();
    return params;
}

}  // namespace roombots::cpg
