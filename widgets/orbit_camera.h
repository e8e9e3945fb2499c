#pragma once
// OrbitCamera: the assembly view's camera as plain math (no Qt3D), so that picking and the
// mapping between pixels and world points can be tested without a GPU. World z is up.

#include <Eigen/Geometry>
#include <QPointF>
#include <QSize>

namespace roombots::widgets {

/// A ray in world coordinates [m]; direction is a unit vector.
struct PickRay {
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
};

/// A perspective camera orbiting a target point: distance [m], azimuth and elevation [deg]
/// about the world z axis, vertical field of view [deg].
class OrbitCamera {
public:
    Eigen::Vector3d target = Eigen::Vector3d::Zero();  ///< the point the camera looks at [m]
    double distance = 1.0;                             ///< from target to eye [m]
    double azimuth = -60.0;                            ///< turn about world z [deg]
    double elevation = 30.0;                           ///< above the xy plane [deg]
    double fieldOfView = 45.0;                         ///< vertical [deg]

    /// The eye position [m].
    Eigen::Vector3d position() const;
    /// Unit vector from the eye to the target.
    Eigen::Vector3d forward() const;
    /// Unit up vector of the image (perpendicular to forward).
    Eigen::Vector3d up() const;
    /// Unit vector to the right of the image.
    Eigen::Vector3d right() const;

    /// The ray from the eye through pixel (in a viewport of the given size, y down).
    PickRay ray(const QPointF& pixel, const QSize& viewport) const;
    /// The pixel where a world point appears (it may lie outside the viewport); nothing
    /// when the point is behind the eye.
    bool project(const Eigen::Vector3d& point, const QSize& viewport, QPointF* pixel) const;

    /// Turns the camera about the target by degrees of azimuth and elevation.
    void orbit(double dAzimuth, double dElevation);
    /// Moves camera and target sideways by a pixel drag in a viewport.
    void pan(const QPointF& pixelDelta, const QSize& viewport);
    /// Multiplies the distance by factor (clamped to sensible bounds).
    void zoom(double factor);
    /// Looks at a sphere (centre, radius [m]) so that it fills the viewport.
    void frame(const Eigen::Vector3d& centre, double radius, const QSize& viewport);
};

}  // namespace roombots::widgets
