#include "widgets/orbit_camera.h"

#include <algorithm>
#include <cmath>

namespace roombots::widgets {

namespace {
constexpr double kDegToRad = M_PI / 180.0;

double aspectOf(const QSize& viewport) {
    return viewport.height() > 0 ? double(viewport.width()) / viewport.height() : 1.0;
}
}  // namespace

Eigen::Vector3d OrbitCamera::position() const {
    return target - distance * forward();
}

Eigen::Vector3d OrbitCamera::forward() const {
    // the eye sits at azimuth/elevation seen from the target; forward points back at it
    const double az = azimuth * kDegToRad, el = elevation * kDegToRad;
    const Eigen::Vector3d eyeDir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                 std::sin(el));
    return -eyeDir;
}

Eigen::Vector3d OrbitCamera::right() const {
    // the horizontal direction to the right of the view (well defined for |elevation| < 90)
    const double az = azimuth * kDegToRad;
    return Eigen::Vector3d(-std::sin(az), std::cos(az), 0.0);
}

Eigen::Vector3d OrbitCamera::up() const {
    return right().cross(forward()).normalized();
}

PickRay OrbitCamera::ray(const QPointF& pixel, const QSize& viewport) const {
    // normalized device coordinates, y up
    const double w = std::max(1, viewport.width()), h = std::max(1, viewport.height());
    const double nx = 2.0 * pixel.x() / w - 1.0;
    const double ny = 1.0 - 2.0 * pixel.y() / h;
    const double t = std::tan(fieldOfView * kDegToRad / 2);
    PickRay r;
    r.origin = position();
    r.direction = (forward() + nx * t * aspectOf(viewport) * right() + ny * t * up()).normalized();
    return r;
}

bool OrbitCamera::project(const Eigen::Vector3d& point, const QSize& viewport,
                          QPointF* pixel) const {
    // camera coordinates, then the inverse of ray()
    const Eigen::Vector3d d = point - position();
    const double depth = d.dot(forward());
    if (depth <= 1e-9)
        return false;
    const double t = std::tan(fieldOfView * kDegToRad / 2);
    const double nx = d.dot(right()) / depth / (t * aspectOf(viewport));
    const double ny = d.dot(up()) / depth / t;
    *pixel = QPointF((nx + 1.0) / 2.0 * viewport.width(), (1.0 - ny) / 2.0 * viewport.height());
    return true;
}

void OrbitCamera::orbit(double dAzimuth, double dElevation) {
    azimuth = std::fmod(azimuth + dAzimuth, 360.0);
    elevation = std::clamp(elevation + dElevation, -89.0, 89.0);
}

void OrbitCamera::pan(const QPointF& pixelDelta, const QSize& viewport) {
    // one pixel moves the target by the size of a pixel at the target's depth
    const double h = std::max(1, viewport.height());
    const double perPixel = 2.0 * distance * std::tan(fieldOfView * kDegToRad / 2) / h;
    target += (-pixelDelta.x() * right() + pixelDelta.y() * up()) * perPixel;
}

void OrbitCamera::zoom(double factor) {
    distance = std::clamp(distance * factor, 0.05, 100.0);
}

void OrbitCamera::frame(const Eigen::Vector3d& centre, double radius, const QSize& viewport) {
    // the sphere must fit the narrower of the two fields of view
    const double halfV = fieldOfView * kDegToRad / 2;
    const double halfH = std::atan(std::tan(halfV) * aspectOf(viewport));
    const double half = std::min(halfV, halfH);
    target = centre;
    distance = std::clamp(std::max(radius, 0.01) / std::sin(half) * 1.1, 0.05, 100.0);
}

}  // namespace roombots::widgets
