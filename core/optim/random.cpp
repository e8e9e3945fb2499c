#include "core/optim/random.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace roombots::optim {

Random::Random(quint64 seed) : engine_(seed) {}

quint64 Random::next() {
    return engine_();
}

double Random::uniform() {
    // top 53 bits scaled by 2^-53: exactly representable, never 1
    return static_cast<double>(next() >> 11) * 0x1.0p-53;
}

double Random::uniform(double low, double high) {
    return low + (high - low) * uniform();
}

quint64 Random::below(quint64 n) {
    // rejection of the incomplete last block keeps every value equally likely
    const quint64 limit =
        std::numeric_limits<quint64>::max() - std::numeric_limits<quint64>::max() % n;
    quint64 r = next();
    while (r >= limit)
        r = next();
    return r % n;
}

double Random::normal() {
    // the polar method yields two variates: hand out the cached one first
    if (hasSpare_) {
        hasSpare_ = false;
        return spare_;
    }
    double u, v, s;
    do {
        u = 2.0 * uniform() - 1.0;
        v = 2.0 * uniform() - 1.0;
        s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double factor = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * factor;
    hasSpare_ = true;
    return u * factor;
}

void Random::save(QDataStream& out) const {
    // the standard fixes the textual form of the engine state
    std::ostringstream text;
    text << engine_;
    out << QByteArray::fromStdString(text.str()) << hasSpare_ << spare_;
}

void Random::load(QDataStream& in) {
    QByteArray text;
    bool hasSpare = false;
    double spare = 0.0;
    in >> text >> hasSpare >> spare;
    if (in.status() != QDataStream::Ok)
        return;
    std::istringstream stream(text.toStdString());
    std::mt19937_64 engine;
    stream >> engine;
    if (stream.fail()) {
        in.setStatus(QDataStream::ReadCorruptData);
        return;
    }
    engine_ = engine;
    hasSpare_ = hasSpare;
    spare_ = spare;
}

bool Random::operator==(const Random& other) const {
    return engine_ == other.engine_ && hasSpare_ == other.hasSpare_ &&
           (!hasSpare_ || spare_ == other.spare_);
}

}  // namespace roombots::optim
