// The Roombots module's geometry: faces, frames, parts, the 180-degree symmetry.
#include "core/model/module.h"

#include <QtTest>

using namespace roombots::model;

namespace {
const Eigen::Matrix3d kHalfTurnZ =
    Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

class TestModule : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void constants() {
        QCOMPARE(kEdge, 0.110);
        QCOMPARE(kSphereRadius, 0.061);
        QCOMPARE(kPartMass * 4, kModuleMass);
        QVERIFY(std::abs(flatDiskRadius() - std::sqrt(0.061 * 0.061 - 0.055 * 0.055)) < 1e-12);
    }

    void faceNamesRoundTrip() {
        QSet<QString> names;
        for (Face f : allFaces()) {
            const QString n = faceName(f);
            names.insert(n);
            QCOMPARE(faceFromName(n), std::optional<Face>(f));
        }
        QCOMPARE(names.size(), kFaceCount);
        QVERIFY(!faceFromName(QStringLiteral("A+x")));  // inside the module: no connector
        QVERIFY(!faceFromName(QStringLiteral("C-q")));
        QVERIFY(!faceFromName(QString()));
    }

    void facesLieOnTheirCubeAndPart() {
        int perPart[kPartCount] = {0, 0, 0, 0};
        for (Face f : allFaces()) {
            const Eigen::Isometry3d& t = faceFrame(f);
            // orthonormal, right-handed
            QVERIFY((t.linear().transpose() * t.linear() - Eigen::Matrix3d::Identity()).norm() <
                    1e-12);
            QVERIFY(std::abs(t.linear().determinant() - 1) < 1e-12);
            // the centre is half an edge from its cube centre along the normal
            const Eigen::Vector3d normal = t.linear().col(2);
            const Eigen::Vector3d fromCentre = t.translation() - halfCentre(halfOfFace(f));
            QVERIFY((fromCentre - kHalfEdge * normal).norm() < 1e-12);
            // the normal is one of the three flat faces of the part that carries it
            const PartShape& s = partShape(partOfFace(f));
            bool onPart = false;
            for (const auto& n : s.faceNormals)
                onPart = onPart || (n - normal).norm() < 1e-12;
            QVERIFY2(onPart, qPrintable(faceName(f)));
            // and the face centre is on the part's side of the diagonal cut
            QVERIFY(s.cut.dot(fromCentre) > 0);
            ++perPart[partOfFace(f)];
        }
        QCOMPARE(perPart[0], 3);
        QCOMPARE(perPart[1], 2);
        QCOMPARE(perPart[2], 2);
        QCOMPARE(perPart[3], 3);
    }

    void halfTurnMapsFacesOfAOntoB() {
        // the 180-degree turn about z maps every face frame of A onto one of B
        for (Face f : allFaces()) {
            Eigen::Isometry3d turned = Eigen::Isometry3d::Identity();
            turned.linear() = kHalfTurnZ;
            turned = turned * faceFrame(f);
            int matches = 0;
            for (Face g : allFaces())
                if ((turned.matrix() - faceFrame(g).matrix()).norm() < 1e-12) {
                    ++matches;
                    QCOMPARE(partOfFace(g), kPartCount - 1 - partOfFace(f));
                }
            QVERIFY2(matches == 1, qPrintable(faceName(f)));
        }
    }

    void halfTurnMapsPartsOntoParts() {
        for (int k = 0; k < kPartCount; ++k) {
            const PartShape& a = partShape(k);
            const PartShape& b = partShape(kPartCount - 1 - k);
            QVERIFY((kHalfTurnZ * a.centre - b.centre).norm() < 1e-12);
            QVERIFY((kHalfTurnZ * a.cut - b.cut).norm() < 1e-12);
            for (const auto& n : a.faceNormals) {
                bool found = false;
                for (const auto& m : b.faceNormals)
                    found = found || (kHalfTurnZ * n - m).norm() < 1e-12;
                QVERIFY(found);
            }
        }
    }

    void partsOfACubeAreComplementary() {
        // P0 and P1 are the two halves of cube A: opposite cuts, opposite corners
        QVERIFY((partShape(0).cut + partShape(1).cut).norm() < 1e-12);
        QVERIFY((partShape(2).cut + partShape(3).cut).norm() < 1e-12);
        // the outer joints turn about the cut normals through the cube centres
        QVERIFY(std::abs(std::abs(jointAxis(0).direction.dot(partShape(1).cut)) - 1) < 1e-12);
        QVERIFY(std::abs(std::abs(jointAxis(2).direction.dot(partShape(2).cut)) - 1) < 1e-12);
        QVERIFY((jointAxis(0).point - halfCentre(0)).norm() < 1e-12);
        QVERIFY((jointAxis(2).point - halfCentre(1)).norm() < 1e-12);
        QVERIFY((jointAxis(1).direction - Eigen::Vector3d::UnitX()).norm() < 1e-12);
    }

    void jointTransformKeepsItsAxis() {
        for (int j = 0; j < kJointCount; ++j) {
            const Eigen::Isometry3d t = jointTransform(j, 0.7);
            const JointAxis& axis = jointAxis(j);
            QVERIFY((t * axis.point - axis.point).norm() < 1e-12);
            QVERIFY((t * (axis.point + axis.direction) - (axis.point + axis.direction)).norm() <
                    1e-12);
            QVERIFY((jointTransform(j, 0).matrix() - Eigen::Matrix4d::Identity()).norm() < 1e-12);
        }
    }
};

QTEST_GUILESS_MAIN(TestModule)
#include "test_module.moc"
