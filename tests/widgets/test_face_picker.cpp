// FacePicker, OrbitCamera and the part meshes: picking and drawing geometry without a GPU.
#include "core/model/config_xml.h"
#include "widgets/face_picker.h"
#include "widgets/orbit_camera.h"
#include "widgets/part_mesh.h"

#include <QtTest>
#include <cmath>

using namespace roombots;
using widgets::FacePicker;
using widgets::OrbitCamera;
using widgets::PickRay;

namespace {
// a ray that comes from outside along the face's normal and hits its centre
PickRay rayOnto(const Eigen::Isometry3d& facePose, double offset = 0.0) {
    const Eigen::Vector3d n = facePose.linear().col(2);
    const Eigen::Vector3d x = facePose.linear().col(0);
    PickRay r;
    r.origin = facePose.translation() + offset * x + 0.5 * n;
    r.direction = -n;
    return r;
}
}  // namespace

class TestFacePicker : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void cameraRayAndProjectionAreInverse() {
        OrbitCamera cam;
        cam.target = Eigen::Vector3d(0.1, -0.2, 0.05);
        cam.distance = 0.8;
        cam.azimuth = 37;
        cam.elevation = 25;
        const QSize viewport(800, 500);
        // the target sits in the middle of the image
        QPointF centre;
        QVERIFY(cam.project(cam.target, viewport, &centre));
        QVERIFY(std::abs(centre.x() - 400) < 1e-6 && std::abs(centre.y() - 250) < 1e-6);
        // a pixel's ray passes through the points that project onto it
        const QPointF pixel(123, 456);
        const PickRay r = cam.ray(pixel, viewport);
        QPointF back;
        QVERIFY(cam.project(r.origin + 0.7 * r.direction, viewport, &back));
        QVERIFY((back - pixel).manhattanLength() < 1e-6);
        // up in the world is up in the image; behind the eye projects nowhere
        QPointF above;
        QVERIFY(cam.project(cam.target + Eigen::Vector3d(0, 0, 0.1), viewport, &above));
        QVERIFY(above.y() < centre.y());
        QVERIFY(!cam.project(cam.position() - cam.forward(), viewport, &back));
    }

    void framingPutsTheSphereInView() {
        OrbitCamera cam;
        const QSize viewport(400, 300);
        cam.frame(Eigen::Vector3d(1, 2, 3), 0.5, viewport);
        QCOMPARE(cam.target, Eigen::Vector3d(1, 2, 3));
        for (const Eigen::Vector3d& d :
             {cam.right(), cam.up(), Eigen::Vector3d(cam.right() * -1)}) {
            QPointF p;
            QVERIFY(cam.project(cam.target + 0.5 * d, viewport, &p));
            QVERIFY(p.x() >= 0 && p.x() <= 400 && p.y() >= 0 && p.y() <= 300);
        }
    }

    void picksEachFreeFaceOfALoneModule() {
        model::RobotDesign d;
        FacePicker picker(d);
        for (model::Face f : model::allFaces()) {
            const auto hit = picker.pickFreeFace(rayOnto(model::facePose(picker.poses()[0], f)));
            QVERIFY2(hit, qPrintable(model::faceName(f)));
            QCOMPARE(hit->module, 0);
            QCOMPARE(hit->face, f);
            QVERIFY(std::abs(hit->distance - 0.5) < 1e-9);
        }
    }

    void missesBesideTheDiskAndFromInside() {
        model::RobotDesign d;
        FacePicker picker(d);
        const Eigen::Isometry3d pose = model::facePose(picker.poses()[0], model::Face::AmX);
        // just inside and just outside the disk's rim
        QVERIFY(FacePicker::intersectFaceDisk(rayOnto(pose, model::flatDiskRadius() * 0.95), pose));
        QVERIFY(
            !FacePicker::intersectFaceDisk(rayOnto(pose, model::flatDiskRadius() * 1.05), pose));
        // a ray leaving the face from inside does not click it
        PickRay out = rayOnto(pose);
        out.origin = pose.translation() - 0.01 * pose.linear().col(2);
        out.direction = pose.linear().col(2);
        QVERIFY(!FacePicker::intersectFaceDisk(out, pose));
        // a ray that passes by the module hits nothing
        PickRay away;
        away.origin = Eigen::Vector3d(0, 0, 1);
        away.direction = Eigen::Vector3d(1, 0, 0);
        QVERIFY(!picker.pickPart(away));
        QVERIFY(!picker.pickFreeFace(away));
    }

    void connectedFacesAreNotFreeAndHiddenFacesNotPicked() {
        const auto r = model::readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml"));
        QVERIFY(r.config);
        const model::RobotDesign& d = r.config->design;
        FacePicker picker(d);
        const int body = d.indexOf(QStringLiteral("body"));
        const int legA = d.indexOf(QStringLiteral("leg_a"));
        // a ray onto the body's connected face A-x enters leg_a first
        const Eigen::Isometry3d used = model::facePose(picker.poses()[body], model::Face::AmX);
        const PickRay ray = rayOnto(used);
        const auto part = picker.pickPart(ray);
        QVERIFY(part);
        QCOMPARE(part->module, legA);
        const auto face = picker.pickFreeFace(ray);
        QVERIFY(!face || face->module == legA);
        // a free face seen from the far side of the robot is hidden by the parts in between
        const Eigen::Isometry3d far = model::facePose(picker.poses()[legA], model::Face::BpX);
        PickRay through = rayOnto(far);
        through.origin = far.translation() - 1.0 * far.linear().col(2);
        through.direction = far.linear().col(2);
        const auto seen = picker.pickFreeFace(through);
        QVERIFY(!seen || seen->module != legA || seen->face != model::Face::BpX);
    }

    void partMeshLiesOnThePartWithOutwardNormals() {
        for (int k = 0; k < model::kPartCount; ++k) {
            const widgets::TriangleMesh mesh = widgets::buildPartMesh(k, 32);
            QVERIFY(mesh.positions.size() > 300);
            QCOMPARE(mesh.positions.size() % 3, size_t(0));
            QCOMPARE(mesh.normals.size(), mesh.positions.size());
            const model::PartShape& s = model::partShape(k);
            double extentAlongCut = 0;
            for (size_t i = 0; i < mesh.positions.size(); ++i) {
                const Eigen::Vector3d p = mesh.positions[i].cast<double>() - s.centre;
                // inside the ball, on the cut's side, inside the three face planes
                QVERIFY(p.norm() <= model::kSphereRadius + 1e-6);
                QVERIFY(p.dot(s.cut) >= -1e-6);
                for (const Eigen::Vector3d& n : s.faceNormals)
                    QVERIFY(p.dot(n) <= model::kHalfEdge + 1e-6);
                // normals point away from a point inside the part
                QVERIFY(mesh.normals[i].cast<double>().dot(p - 0.02 * s.cut) > -1e-6);
                extentAlongCut = std::max(extentAlongCut, p.dot(s.cut));
            }
            // the dome reaches out towards the corner
            QVERIFY(extentAlongCut > 0.05);
            // smooth: unit normals, radial on the sphere, the plane's on a flat face
            int radial = 0, flat = 0;
            for (size_t i = 0; i < mesh.positions.size(); ++i) {
                const Eigen::Vector3d p = mesh.positions[i].cast<double>() - s.centre;
                const Eigen::Vector3d n = mesh.normals[i].cast<double>();
                QVERIFY(qAbs(n.norm() - 1.0) < 1e-5);
                if (n.dot(p.normalized()) > 1 - 1e-5)
                    ++radial;
                else if (n.dot(-s.cut) > 1 - 1e-5 ||
                         std::any_of(
                             s.faceNormals.begin(), s.faceNormals.end(),
                             [&n](const Eigen::Vector3d& f) { return n.dot(f) > 1 - 1e-5; }))
                    ++flat;
            }
            QCOMPARE(radial + flat, int(mesh.positions.size()));
            QVERIFY(radial > int(mesh.positions.size()) / 4);
            QVERIFY(flat > int(mesh.positions.size()) / 10);
        }
    }
};

QTEST_MAIN(TestFacePicker)
#include "test_face_picker.moc"
