#include "core/optim/parameter_space.h"

#include "core/util/error.h"

#include <algorithm>
#include <cmath>

namespace roombots::optim {

ParameterSpace::ParameterSpace(const std::vector<Dimension>& dimensions) {
    for (const Dimension& d : dimensions)
        add(d);
}

ParameterSpace ParameterSpace::box(int n, double min, double max) {
    ParameterSpace space;
    for (int i = 0; i < n; ++i)
        space.add({QStringLiteral("x%1").arg(i), min, max, {}});
    return space;
}

void ParameterSpace::add(const Dimension& dimension) {
    // every check names the dimension so the user finds it in the config
    if (dimension.name.trimmed().isEmpty())
        throw Error(QStringLiteral("parameter %1: the name is empty").arg(size() + 1));
    if (indexOf(dimension.name) >= 0)
        throw Error(QStringLiteral("parameter '%1': the name is used twice").arg(dimension.name));
    if (!std::isfinite(dimension.min) || !std::isfinite(dimension.max))
        throw Error(QStringLiteral("parameter '%1': the bounds must be finite numbers")
                        .arg(dimension.name));
    if (!(dimension.min < dimension.max))
        throw Error(QStringLiteral("parameter '%1': min (%2) must be smaller than max (%3)")
                        .arg(dimension.name)
                        .arg(dimension.min)
                        .arg(dimension.max));
    Dimension d = dimension;
    if (d.targets.isEmpty())
        d.targets = QStringList{d.name};
    dimensions_.push_back(d);
}

QStringList ParameterSpace::names() const {
    QStringList list;
    for (const Dimension& d : dimensions_)
        list << d.name;
    return list;
}

int ParameterSpace::indexOf(const QString& name) const {
    for (int i = 0; i < size(); ++i)
        if (dimensions_[static_cast<size_t>(i)].name == name)
            return i;
    return -1;
}

Eigen::VectorXd ParameterSpace::lower() const {
    Eigen::VectorXd v(size());
    for (int i = 0; i < size(); ++i)
        v[i] = dimension(i).min;
    return v;
}

Eigen::VectorXd ParameterSpace::upper() const {
    Eigen::VectorXd v(size());
    for (int i = 0; i < size(); ++i)
        v[i] = dimension(i).max;
    return v;
}

Eigen::VectorXd ParameterSpace::toReal(const Eigen::VectorXd& normalized) const {
    Eigen::VectorXd x(size());
    for (int i = 0; i < size(); ++i) {
        const Dimension& d = dimension(i);
        const double u = std::clamp(normalized[i], 0.0, 1.0);
        // exact at both ends: u = 0 gives min, u = 1 gives max
        x[i] = u == 1.0 ? d.max : d.min + u * (d.max - d.min);
    }
    return x;
}

Eigen::VectorXd ParameterSpace::toNormalized(const Eigen::VectorXd& real) const {
    Eigen::VectorXd u(size());
    for (int i = 0; i < size(); ++i) {
        const Dimension& d = dimension(i);
        u[i] = (real[i] - d.min) / (d.max - d.min);
    }
    return u;
}

std::vector<std::pair<QString, double>> ParameterSpace::targetValues(
    const Eigen::VectorXd& real) const {
    std::vector<std::pair<QString, double>> values;
    for (int i = 0; i < size(); ++i)
        for (const QString& t : dimension(i).targets)
            values.emplace_back(t, real[i]);
    return values;
}

bool ParameterSpace::operator==(const ParameterSpace& other) const {
    if (size() != other.size())
        return false;
    for (int i = 0; i < size(); ++i) {
        const Dimension& a = dimension(i);
        const Dimension& b = other.dimension(i);
        if (a.name != b.name || a.min != b.min || a.max != b.max || a.targets != b.targets)
            return false;
    }
    return true;
}

QDataStream& operator<<(QDataStream& out, const ParameterSpace& space) {
    out << qint32(space.size());
    for (const Dimension& d : space.dimensions())
        out << d.name << d.min << d.max << d.targets;
    return out;
}

QDataStream& operator>>(QDataStream& in, ParameterSpace& space) {
    qint32 n = 0;
    in >> n;
    if (in.status() != QDataStream::Ok || n < 0 || n > 1000000) {
        in.setStatus(QDataStream::ReadCorruptData);
        return in;
    }
    ParameterSpace read;
    for (qint32 i = 0; i < n; ++i) {
        Dimension d;
        in >> d.name >> d.min >> d.max >> d.targets;
        if (in.status() != QDataStream::Ok)
            return in;
        try {
            read.add(d);
        } catch (const Error&) {
            in.setStatus(QDataStream::ReadCorruptData);
            return in;
        }
    }
    space = read;
    return in;
}

}  // namespace roombots::optim
