// The 3D view on its own (offscreen: picking and the camera without a GPU): the legend names
// the colours drawn, the camera follows a simulated robot (or not, when toggled off), and F
// frames what is shown, the simulation as much as the design.
#include "core/model/config_xml.h"
#include "core/symmetry/structural_graph.h"
#include "widgets/assembly_view.h"

#include <QCheckBox>
#include <QLabel>
#include <QtTest>

using namespace roombots;
using widgets::AssemblyView;

namespace {

model::RobotDesign quadruped() {
    const auto r = model::readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml"));
    if (!r.config)
        qFatal("%s", qPrintable(r.errorText()));
    return r.config->design;
}

// every part moved by shift
std::vector<model::PartPoses> shifted(std::vector<model::PartPoses> poses,
                                      const Eigen::Vector3d& shift) {
    for (model::PartPoses& p : poses)
        for (Eigen::Isometry3d& part : p)
            part.pretranslate(shift);
    return poses;
}

QString legendText(const AssemblyView& view) {
    const auto* label = view.legend()->findChild<QLabel*>();
    return label ? label->text() : QString();
}

}  // namespace

class TestAssemblyView : public QObject {
    Q_OBJECT
private Q_SLOTS:
    // a simulated robot draws its path on the ground from where it started: a point per
    // centimetre of its centre, started anew after a jump (a new run), gone with the design
    void drawsThePathOfTheRun() {
        AssemblyView view;
        view.setDesign(quadruped());
        const std::vector<model::PartPoses> start = view.shownPoses();
        QVERIFY(view.trail().empty());
        view.setLivePoses(start);
        QCOMPARE(view.trail().size(), size_t(1));
        QVERIFY(legendText(view).contains(QStringLiteral("path from the start")));
        view.setLivePoses(shifted(start, {0.004, 0, 0}));  // (less than a centimetre)
        QCOMPARE(view.trail().size(), size_t(1));
        for (int i = 1; i <= 10; ++i)
            view.setLivePoses(shifted(start, {0.02 * i, 0.01 * i, 0}));
        QCOMPARE(view.trail().size(), size_t(11));
        // on the ground, under the centre
        const Eigen::Vector3f& last = view.trail().back();
        QVERIFY(std::abs(last.z()) < 0.001f);
        QVERIFY(std::abs(last.x() - view.trail().front().x() - 0.2f) < 1e-4f);
        QVERIFY(std::abs(last.y() - view.trail().front().y() - 0.1f) < 1e-4f);
        // a jump: a new path
        view.setLivePoses(shifted(start, {2, 0, 0}));
        QCOMPARE(view.trail().size(), size_t(1));
        view.clearLivePoses();
        QVERIFY(view.trail().empty());
        QVERIFY(!legendText(view).contains(QStringLiteral("path from the start")));
    }

    // the legend names what the colours mean as drawn now
    void legendNamesTheColours() {
        AssemblyView view;
        view.setDesign(quadruped());
        QVERIFY(!view.showsRoles());
        QVERIFY(legendText(view).contains(QStringLiteral("half A")));
        QVERIFY(legendText(view).contains(QStringLiteral("free face")));
        QVERIFY(legendText(view).contains(QStringLiteral("grid 10 cm")));
        // roles: body and effector colours
        std::vector<bool> effector;
        for (symmetry::Role r : symmetry::moduleRoles(quadruped()))
            effector.push_back(r == symmetry::Role::Effector);
        QCOMPARE(effector, (std::vector<bool>{false, true, true, true, true}));
        view.setRoles(effector);
        QVERIFY(view.showsRoles());
        QVERIFY(legendText(view).contains(QStringLiteral("body")));
        QVERIFY(legendText(view).contains(QStringLiteral("effector")));
        QVERIFY(!legendText(view).contains(QStringLiteral("half A")));
        QVERIFY(!legendText(view).contains(QStringLiteral("selected")));
        // the selection is an outline: named, and the role colours stay
        view.setSelection(QStringLiteral("leg_a"), std::nullopt);
        QVERIFY(legendText(view).contains(QStringLiteral("selected")));
        QVERIFY(!legendText(view).contains(QStringLiteral("chosen face")));
        // a chosen free face is red, and named
        view.setSelection(QStringLiteral("body"), model::Face::AmZ);
        QVERIFY(legendText(view).contains(QStringLiteral("chosen face")));
        view.setSelection(QStringLiteral("leg_a"), std::nullopt);
        QVERIFY(legendText(view).contains(QStringLiteral("effector")));
        view.setHighlight({QStringLiteral("leg_a"), QStringLiteral("leg_c")});
        QVERIFY(legendText(view).contains(QStringLiteral("symmetric pair")));
        // simulating: no free faces are drawn, none named
        view.setLivePoses(view.shownPoses());
        QVERIFY(!legendText(view).contains(QStringLiteral("free face")));
        // roles of another number of modules are not drawn
        view.setRoles({true});
        QVERIFY(!view.showsRoles());
    }

    // while a simulation is shown the camera moves with the robot, horizontally
    void cameraFollowsTheRobot() {
        AssemblyView view;
        view.setDesign(quadruped());
        view.frameAll();
        const auto design = view.shownPoses();
        QVERIFY(view.follows());
        QVERIFY(view.followBox()->isChecked());
        const Eigen::Vector3d start = view.camera().target;
        view.setLivePoses(design);
        QVERIFY((view.camera().target - start).norm() < 1e-12);
        view.setLivePoses(shifted(design, Eigen::Vector3d(0.5, -0.2, 0.1)));
        QVERIFY((view.camera().target - (start + Eigen::Vector3d(0.5, -0.2, 0))).norm() < 1e-9);
        QVERIFY((view.shownCentre() - view.camera().target).head<2>().norm() < 0.2);
        // back to the design (a reset, the next loop): the camera where it was
        view.clearLivePoses();
        QVERIFY((view.camera().target - start).norm() < 1e-9);
        view.setLivePoses(design);
        view.setLivePoses(shifted(design, Eigen::Vector3d(0.5, -0.2, 0.1)));

        // toggled off: the camera stays
        view.followBox()->setChecked(false);
        QVERIFY(!view.follows());
        const Eigen::Vector3d held = view.camera().target;
        view.setLivePoses(shifted(design, Eigen::Vector3d(2.0, 0, 0)));
        QVERIFY((view.camera().target - held).norm() < 1e-12);
    }

    // F frames what is shown: a robot that walked away is brought back into view
    void frameAllFramesTheSimulation() {
        AssemblyView view;
        view.setDesign(quadruped());
        view.setFollow(false);
        view.frameAll();
        const Eigen::Vector3d designCentre = view.camera().target;
        view.setLivePoses(shifted(view.shownPoses(), Eigen::Vector3d(3, 4, 0)));
        view.frameAll();
        QVERIFY((view.camera().target - (designCentre + Eigen::Vector3d(3, 4, 0))).norm() < 1e-9);
        // the robot's centre projects into the middle of the view
        QPointF pixel;
        QVERIFY(view.camera().project(view.shownCentre(), view.viewportSize(), &pixel));
        const QSize size = view.viewportSize();
        QVERIFY(qAbs(pixel.x() - size.width() / 2.0) < size.width() / 4.0);
        QVERIFY(qAbs(pixel.y() - size.height() / 2.0) < size.height() / 4.0);
        // back to the design
        view.clearLivePoses();
        view.frameAll();
        QVERIFY((view.camera().target - designCentre).norm() < 1e-9);
    }
};

QTEST_MAIN(TestAssemblyView)
#include "test_assembly_view.moc"
