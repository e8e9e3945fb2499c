// A part's mass properties against analysis, and its exact contact with a plane.
#include "sim/part_geometry.h"

#include <Eigen/Eigenvalues>
#include <QtTest>
#include <random>

using namespace roombots;
using namespace roombots::sim;
using Eigen::Vector3d;

namespace {

constexpr double kRho = model::kSphereRadius;
constexpr double kH = model::kHalfEdge;

// volume of a spherical cap of height t
double capVolume(double t) {
    return M_PI * t * t * (3 * kRho - t) / 3;
}

Eigen::Isometry3d rotation(const Vector3d& axis, double angle) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.rotate(Eigen::AngleAxisd(angle, axis.normalized()));
    return t;
}

}  // namespace

class TestPartGeometry : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void volumeMatchesAnalysis() {
        // half ball minus three caps of height rho - a/2
        const double expected = 2 * M_PI * kRho * kRho * kRho / 3 - 3 * capVolume(kRho - kH);
        for (int k = 0; k < model::kPartCount; ++k)
            QVERIFY2(std::abs(partMass(k).volume / expected - 1) < 5e-3,
                     qPrintable(QString::number(partMass(k).volume)));
    }

    void massPropertiesMatchNumericalIntegration() {
        // an independent midpoint-rule integration over a grid of the bounding cube
        for (int k = 0; k < model::kPartCount; ++k) {
            const model::PartShape& s = model::partShape(k);
            constexpr int n = 100;
            const double h = 2 * kRho / n;
            double volume = 0;
            Vector3d first = Vector3d::Zero();
            Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j)
                    for (int l = 0; l < n; ++l) {
                        const Vector3d r(-kRho + (i + 0.5) * h, -kRho + (j + 0.5) * h,
                                         -kRho + (l + 0.5) * h);
                        bool in = r.norm() <= kRho && s.cut.dot(r) >= 0;
                        for (const Vector3d& f : s.faceNormals)
                            in = in && f.dot(r) <= kH;
                        if (!in)
                            continue;
                        volume += 1;
                        first += r;
                        second += r * r.transpose();
                    }
            const Vector3d c = first / volume;
            const Eigen::Matrix3d cov = second / volume - c * c.transpose();
            const Eigen::Matrix3d inertia =
                model::kPartMass * (cov.trace() * Eigen::Matrix3d::Identity() - cov);
            const PartMass& m = partMass(k);
            QVERIFY(std::abs(volume * h * h * h / m.volume - 1) < 5e-3);
            QVERIFY(((s.centre + c) - m.centroid).norm() < 2e-4);
            QVERIFY2((inertia - m.inertia).norm() < 1e-2 * m.inertia.norm(),
                     qPrintable(QString::number((inertia - m.inertia).norm() / m.inertia.norm())));
        }
    }

    void centroidAndInertiaAreSymmetric() {
        for (int k = 0; k < model::kPartCount; ++k) {
            const PartMass& m = partMass(k);
            QCOMPARE(m.mass, model::kPartMass);
            const model::PartShape& s = model::partShape(k);
            const Vector3d c = m.centroid - s.centre;
            // the centroid lies on the cut normal (the shape is symmetric about that axis under
            // the 120-degree turns that permute its faces), about 3 rho / 8 from the centre
            QVERIFY((c - c.dot(s.cut) * s.cut).norm() < 1e-4);
            QVERIFY(c.dot(s.cut) > 0.8 * 3 * kRho / 8 && c.dot(s.cut) < 1.05 * 3 * kRho / 8);
            // the inertia is invariant under the 120-degree turn about the cut normal
            const Eigen::Matrix3d r = Eigen::AngleAxisd(2 * M_PI / 3, s.cut).toRotationMatrix();
            QVERIFY((r * m.inertia * r.transpose() - m.inertia).norm() < 1e-3 * m.inertia.norm());
            // and bounded by a solid half ball's, about its centroid
            const double halfBall = 0.4 * m.mass * kRho * kRho;  // about the centre
            QVERIFY(m.inertia.trace() < 3 * halfBall);
            QVERIFY(m.inertia.eigenvalues().real().minCoeff() > 0);
        }
    }

    void sphereContact() {
        // part P1 (corner +,+,+) above the plane with its round side down
        Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        pose.linear() = Eigen::Quaterniond::FromTwoVectors(Vector3d(1, 1, 1), -Vector3d::UnitZ())
                            .toRotationMatrix();
        const Vector3d c = pose * model::partShape(1).centre;
        const Vector3d down = pose.linear() * model::partShape(1).cut;
        QVERIFY(down.z() < -0.5);
        std::array<PlaneContact, kMaxPlaneContacts> out;
        // a plane 1 mm into the sphere's bottom point along -z
        const double offset = c.z() - kRho + 0.001;
        const int n = collidePartWithPlane(1, pose, Vector3d::UnitZ(), offset, out);
        // the bottom point (c - rho z) is on the sphere only if it passes the cut and faces
        QCOMPARE(n, 1);
        QVERIFY(std::abs(out[0].depth - 0.001) < 1e-12);
        QVERIFY((out[0].position - (c - kRho * Vector3d::UnitZ())).norm() < 1e-12);
        // lifted clear: no contact
        QCOMPARE(collidePartWithPlane(1, pose, Vector3d::UnitZ(), offset - 0.01, out), 0);
    }

    void gapsWithinTheMarginAreContactsAheadOfImpact() {
        std::array<PlaneContact, kMaxPlaneContacts> out;
        std::array<double, kMaxPlaneContacts> depths, weights;
        // P0's A-z face 1 mm above the plane: nothing without a margin, with 2 mm the three
        // fixed rim points and the deepest one, each at a gap of exactly 1 mm
        const Eigen::Isometry3d flat = Eigen::Isometry3d::Identity();
        QCOMPARE(collidePartWithPlane(0, flat, Vector3d::UnitZ(), -kH - 0.001, out), 0);
        QCOMPARE(collidePartWithPlane(0, flat, Vector3d::UnitZ(), -kH - 0.001, out, 0.0009), 0);
        int n = collidePartWithPlane(0, flat, Vector3d::UnitZ(), -kH - 0.001, out, 0.002);
        QCOMPARE(n, 4);
        for (int i = 0; i < n; ++i) {
            QVERIFY(std::abs(out[size_t(i)].depth + 0.001) < 1e-12);
            depths[size_t(i)] = out[size_t(i)].depth;
        }
        // a gap carries its whole spring: it is what lands first
        contactWeights(depths.data(), n, weights.data());
        for (int i = 0; i < n; ++i)
            QCOMPARE(weights[size_t(i)], 1.0);
        // tilted by 0.1 rad about x: the rim points reach down differently, and only those
        // within the margin count
        Eigen::Isometry3d tilted = Eigen::Isometry3d::Identity();
        tilted.linear() = Eigen::AngleAxisd(0.1, Vector3d::UnitX()).toRotationMatrix();
        std::array<PlaneContact, kMaxPlaneContacts> all;
        const int every = collidePartWithPlane(0, tilted, Vector3d::UnitZ(), 0.0, all, 1.0);
        double lowest = 1, highest = -1;
        for (int i = 0; i < every; ++i) {
            lowest = std::min(lowest, -all[size_t(i)].depth);
            highest = std::max(highest, -all[size_t(i)].depth);
        }
        QVERIFY(highest - lowest > 0.005);
        // the plane 0.1 mm below the lowest point, the margin half way up to the highest
        const double margin = (highest - lowest) / 2;
        n = collidePartWithPlane(0, tilted, Vector3d::UnitZ(), lowest - 1e-4, out, margin);
        QVERIFY(n >= 1 && n < every);
        for (int i = 0; i < n; ++i)
            QVERIFY(out[size_t(i)].depth > -margin && out[size_t(i)].depth < 0);
        // the sphere: a point 3 mm clear counts with a 5 mm margin, as a 3 mm gap
        Eigen::Isometry3d round = Eigen::Isometry3d::Identity();
        round.linear() = Eigen::Quaterniond::FromTwoVectors(Vector3d(1, 1, 1), -Vector3d::UnitZ())
                             .toRotationMatrix();
        const double bottom = (round * model::partShape(1).centre).z() - kRho;
        QCOMPARE(collidePartWithPlane(1, round, Vector3d::UnitZ(), bottom - 0.003, out, 0.002), 0);
        QCOMPARE(collidePartWithPlane(1, round, Vector3d::UnitZ(), bottom - 0.003, out, 0.005), 1);
        QVERIFY(std::abs(out[0].depth + 0.003) < 1e-12);
    }

    void lyingOnAFaceRestsOnThreeRimPoints() {
        // P0 at rest: its A-z face (normal -z) flat on the plane z = -a/2 + depth
        const Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        std::array<PlaneContact, kMaxPlaneContacts> out;
        const double depth = 0.0005;
        const int n = collidePartWithPlane(0, pose, Vector3d::UnitZ(), -kH + depth, out);
        // the deepest rim point, which counts for nothing lying flat, and the three fixed ones
        QCOMPARE(n, 4);
        std::array<double, kMaxPlaneContacts> depths, weights;
        for (int i = 0; i < n; ++i)
            depths[static_cast<size_t>(i)] = out[static_cast<size_t>(i)].depth;
        contactWeights(depths.data(), n, weights.data());
        QCOMPARE(weights[0], 0.0);
        for (int i = 1; i < n; ++i)
            QCOMPARE(weights[static_cast<size_t>(i)], 1.0);
        const Vector3d faceCentre = model::partShape(0).centre - kH * Vector3d::UnitZ();
        for (int i = 0; i < n; ++i) {
            QVERIFY(std::abs(out[static_cast<size_t>(i)].depth - depth) < 1e-12);
            // on the rim of the flat disk
            QVERIFY(std::abs((out[static_cast<size_t>(i)].position - faceCentre).norm() -
                             model::flatDiskRadius()) < 1e-12);
            QVERIFY(std::abs(out[static_cast<size_t>(i)].position.z() + kH) < 1e-12);
        }
        // the fixed points stand 120 degrees apart around the face centre, so each carries
        // a third of a load on the centre (a stool, not a redundant table)
        Vector3d sum = Vector3d::Zero();
        for (int i = 1; i < n; ++i) {
            sum += out[static_cast<size_t>(i)].position - faceCentre;
            for (int j = i + 1; j < n; ++j)
                QVERIFY(std::abs((out[static_cast<size_t>(i)].position -
                                  out[static_cast<size_t>(j)].position)
                                     .norm() -
                                 std::sqrt(3.0) * model::flatDiskRadius()) < 1e-12);
        }
        QVERIFY(sum.norm() < 1e-12);
    }

    void tiltedFaceTouchesOnTheRim() {
        // tilt P0 by 10 degrees about x: the A-z disk touches along its lowest rim point first
        const Eigen::Isometry3d pose = rotation(Vector3d::UnitX(), 10 * M_PI / 180);
        const Vector3d faceNormal = pose.linear() * Vector3d(0, 0, -1);
        const Vector3d faceCentre = pose * (model::partShape(0).centre - kH * Vector3d::UnitZ());
        const Vector3d down =
            (Vector3d(0, 0, -1) - Vector3d(0, 0, -1).dot(faceNormal) * faceNormal).normalized();
        const Vector3d lowest = faceCentre + model::flatDiskRadius() * down;
        std::array<PlaneContact, kMaxPlaneContacts> out;
        const int n = collidePartWithPlane(0, pose, Vector3d::UnitZ(), lowest.z() + 0.0002, out);
        QVERIFY(n >= 1);
        QVERIFY((out[0].position - lowest).norm() < 1e-12);
        QVERIFY(std::abs(out[0].depth - 0.0002) < 1e-12);
        // the fixed rim points far above do not touch; one fixed at the lowest point may
        // come too, and then the two push like one spring there
        std::array<double, kMaxPlaneContacts> depths, weights;
        for (int i = 0; i < n; ++i)
            depths[static_cast<size_t>(i)] = out[static_cast<size_t>(i)].depth;
        contactWeights(depths.data(), n, weights.data());
        double force = 0;
        for (int i = 0; i < n; ++i) {
            QVERIFY((out[static_cast<size_t>(i)].position - lowest).norm() < 1e-9);
            force += weights[static_cast<size_t>(i)] * depths[static_cast<size_t>(i)];
        }
        QVERIFY(std::abs(force - 0.0002) < 1e-12);
    }

    void contactForceIsContinuousAsADiskTilts() {
        // P0 on its A-z face, tilted step by step about three axes, through and between
        // fixed rim points: the spring force (sum of weight * depth) and its moment
        // change smoothly, with no jump where a contact appears or the deepest point moves
        for (const Vector3d& axis : std::array<Vector3d, 3>{Vector3d(1, 1, 0).normalized(),
                                                            Vector3d(1, 0.2, 0).normalized(),
                                                            Vector3d(Vector3d::UnitX())}) {
            double lastForce = -1, lastMoment = -1;
            for (int step = -200; step <= 200; ++step) {
                const double angle = step * 0.01 * M_PI / 180;  // -2 .. 2 degrees
                const Vector3d centre = model::partShape(0).centre - kH * Vector3d::UnitZ();
                const Eigen::Isometry3d pose = Eigen::Translation3d(centre) *
                                               rotation(axis, angle) *
                                               Eigen::Translation3d(-centre);
                std::array<PlaneContact, kMaxPlaneContacts> out;
                const int n = collidePartWithPlane(0, pose, Vector3d::UnitZ(), -kH + 0.0005, out);
                QVERIFY(n >= 1);
                std::array<double, kMaxPlaneContacts> depths, weights;
                for (int i = 0; i < n; ++i)
                    depths[static_cast<size_t>(i)] = out[static_cast<size_t>(i)].depth;
                contactWeights(depths.data(), n, weights.data());
                double force = 0;
                Vector3d moment = Vector3d::Zero();
                for (int i = 0; i < n; ++i) {
                    const double f =
                        weights[static_cast<size_t>(i)] * depths[static_cast<size_t>(i)];
                    force += f;
                    moment += (out[static_cast<size_t>(i)].position - centre)
                                  .cross(f * Vector3d::UnitZ());
                }
                if (lastForce >= 0) {
                    // 0.01 degree on a 26 mm disk moves a rim point by 4.5 um
                    QVERIFY2(std::abs(force - lastForce) < 2e-5,
                             qPrintable(QStringLiteral("%1 deg: %2 -> %3")
                                            .arg(angle * 180 / M_PI)
                                            .arg(lastForce)
                                            .arg(force)));
                    QVERIFY2(std::abs(moment.norm() - lastMoment) < 2e-6,
                             qPrintable(QStringLiteral("%1 deg: moment %2 -> %3")
                                            .arg(angle * 180 / M_PI)
                                            .arg(lastMoment)
                                            .arg(moment.norm())));
                }
                lastForce = force;
                lastMoment = moment.norm();
            }
        }
    }

    void deepestPointIsReallyTheDeepest() {
        // against brute force: sample the part's surface densely for random orientations
        std::mt19937 rng(5);
        std::normal_distribution<double> g;
        for (int trial = 0; trial < 40; ++trial) {
            const Vector3d axis(g(rng), g(rng), g(rng));
            const Eigen::Isometry3d pose = rotation(axis, std::abs(g(rng)) * 2);
            const int part = trial % 4;
            const model::PartShape& s = model::partShape(part);
            // lowest point by sampling points inside the part
            double lowest = 1e9;
            for (int i = 0; i < 20000; ++i) {
                Vector3d r(g(rng), g(rng), g(rng));
                r = r.normalized() * kRho *
                    std::cbrt(std::uniform_real_distribution<double>(0.9, 1)(rng));
                bool in = s.cut.dot(r) >= 0;
                for (const Vector3d& f : s.faceNormals)
                    in = in && f.dot(r) <= kH;
                if (in)
                    lowest = std::min(lowest, (pose * (s.centre + r)).z());
            }
            std::array<PlaneContact, kMaxPlaneContacts> out;
            const double plane = lowest + 0.002;
            const int n = collidePartWithPlane(part, pose, Vector3d::UnitZ(), plane, out);
            QVERIFY(n >= 1);
            double deepest = 0;
            for (int i = 0; i < n; ++i)
                deepest = std::max(deepest, out[static_cast<size_t>(i)].depth);
            // never shallower than the sampled lowest point, and not deeper than the true one
            QVERIFY2(deepest >= 0.002 - 1e-9, qPrintable(QString::number(deepest)));
            QVERIFY(deepest < 0.002 + 0.002);
        }
    }
};

QTEST_GUILESS_MAIN(TestPartGeometry)
#include "test_part_geometry.moc"
