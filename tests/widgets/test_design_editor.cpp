// The studio's edits on their own: each is one undo step named after what it did (a dragged
// joint's step after its last value), reports once what it did or why it refused, and a
// refused edit changes nothing; deleting a subtree names what went, the root is refused with
// a remedy; copy, paste and mirror attach copies; the posture and the generated CPG say what
// they changed.
#include "core/model/config_xml.h"
#include "widgets/design_document.h"
#include "widgets/design_editor.h"

#include <QSignalSpy>
#include <QtTest>

using namespace roombots;
using widgets::DesignDocument;
using widgets::DesignEditor;

namespace {

model::RobotConfig quadruped() {
    const auto r = model::readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml"));
    if (!r.config)
        qFatal("%s", qPrintable(r.errorText()));
    return *r.config;
}

// the last report: its message and whether it was a refusal
struct Reports {
    explicit Reports(DesignEditor* editor) : spy(editor, &DesignEditor::reported) {}
    QString message() const { return spy.isEmpty() ? QString() : spy.last().at(0).toString(); }
    bool refused() const { return !spy.isEmpty() && spy.last().at(1).toBool(); }
    QSignalSpy spy;
};

}  // namespace

class TestDesignEditor : public QObject {
    Q_OBJECT
private Q_SLOTS:
    // a dragged joint is one step, named after the value it ended at
    void draggedJointIsOneStepNamedAfterItsLastValue() {
        DesignDocument doc;
        doc.reset(quadruped(), QString());
        DesignEditor editor(&doc);
        Reports reports(&editor);
        for (double v : {10.0, 62.0, 120.0, 160.0})
            QVERIFY(editor.setJoint(QStringLiteral("leg_a"), 0, v).ok());
        QCOMPARE(reports.spy.count(), 4);
        QCOMPARE(doc.undoStack()->count(), 1);
        QCOMPARE(doc.undoStack()->undoText(), QStringLiteral("Set leg_a J0 to 160\u00b0"));
        QCOMPARE(doc.design().module(QStringLiteral("leg_a"))->joints[0], 160.0);
        // another joint is another step
        QVERIFY(editor.setJoint(QStringLiteral("leg_a"), 1, 5).ok());
        QCOMPARE(doc.undoStack()->count(), 2);
        doc.undoStack()->undo();
        doc.undoStack()->undo();
        QCOMPARE(doc.design().module(QStringLiteral("leg_a"))->joints[0], 0.0);
    }

    // a refused edit says why and changes nothing
    void refusedEditSaysWhyAndChangesNothing() {
        DesignDocument doc;
        doc.reset(quadruped(), QString());
        DesignEditor editor(&doc);
        Reports reports(&editor);
        const model::RobotDesign before = doc.design();
        // a body joint turned until two modules would share space
        bool refusedOnce = false;
        for (int joint = 0; joint < 3 && !refusedOnce; ++joint)
            for (double v = -180; v <= 180 && !refusedOnce; v += 15) {
                const model::EditResult r = editor.setJoint(QStringLiteral("body"), joint, v);
                if (r.ok())
                    continue;
                refusedOnce = true;
                QVERIFY(reports.refused());
                QVERIFY2(reports.message().startsWith(
                             QStringLiteral("Cannot move J%1 of body: ").arg(joint)),
                         qPrintable(reports.message()));
                QVERIFY(reports.message().contains(r.reason()));
            }
        QVERIFY(refusedOnce);
        const model::EditResult r = editor.rename(QStringLiteral("nobody"), QStringLiteral("x"));
        QVERIFY(!r.ok());
        QVERIFY(reports.refused());
        QVERIFY(reports.message().contains(QStringLiteral("nobody")));
        doc.undoStack()->setIndex(0);
        QCOMPARE(doc.design(), before);
    }

    // deleting a subtree names what went; the root is refused with a remedy
    void deletingSaysWhatWent() {
        DesignDocument doc;
        model::RobotConfig config = quadruped();
        QVERIFY(config.design
                    .addModule(QStringLiteral("leg_a"), model::Face::BpX, QStringLiteral("toe"),
                               model::Face::AmX, 0)
                    .ok());
        doc.reset(config, QString());
        DesignEditor editor(&doc);
        Reports reports(&editor);
        QCOMPARE(editor.modulesBelow(QStringLiteral("leg_a")), QStringList{QStringLiteral("toe")});
        QVERIFY(editor.removeSubtree(QStringLiteral("leg_a")).ok());
        QVERIFY(!reports.refused());
        QCOMPARE(reports.message(), QStringLiteral("Deleted leg_a and the module below it: toe "
                                                   "(Undo brings them back)."));
        QCOMPARE(doc.undoStack()->count(), 1);
        QCOMPARE(doc.undoStack()->undoText(),
                 QStringLiteral("Delete leg_a and the module below it"));
        QVERIFY(!doc.design().module(QStringLiteral("toe")));
        doc.undoStack()->undo();
        QVERIFY(doc.design().module(QStringLiteral("toe")));

        // the root
        QVERIFY(!editor.removeSubtree(QStringLiteral("body")).ok());
        QVERIFY(reports.refused());
        QVERIFY2(reports.message().contains(QStringLiteral("root module")) &&
                     reports.message().contains(QStringLiteral("File > New")),
                 qPrintable(reports.message()));
        QCOMPARE(doc.undoStack()->count(), 1);
    }

    // copy, paste on a free face, and mirror: one step each, with fresh ids
    void copyPasteAndMirror() {
        DesignDocument doc;
        model::RobotConfig config = quadruped();
        QVERIFY(config.design.removeModule(QStringLiteral("leg_d")).ok());
        doc.reset(config, QString());
        DesignEditor editor(&doc);
        Reports reports(&editor);
        QVERIFY(!editor.canPaste());
        QVERIFY(!editor.paste(QStringLiteral("body"), model::Face::BpX).ok());
        QVERIFY(reports.message().contains(QStringLiteral("copy a module first")));
        QVERIFY(!editor.copy(QStringLiteral("body")));
        QVERIFY(reports.refused());
        QVERIFY(editor.copy(QStringLiteral("leg_a")));
        QCOMPARE(editor.copiedModule(), QStringLiteral("leg_a"));
        QStringList ids;
        QVERIFY(editor.paste(QStringLiteral("body"), model::Face::BpX, &ids).ok());
        QCOMPARE(ids, QStringList{QStringLiteral("leg_a_2")});
        QCOMPARE(doc.undoStack()->count(), 1);
        QVERIFY(reports.message().contains(QStringLiteral("Pasted a copy of leg_a")));
        doc.undoStack()->undo();
        QVERIFY(!doc.design().module(QStringLiteral("leg_a_2")));

        // mirror: where leg_d was
        QVERIFY(editor.mirror(QStringLiteral("leg_a"), &ids).ok());
        QCOMPARE(doc.design().module(ids.first())->connection->parentFace, model::Face::BpX);
        QVERIFY2(
            reports.message().startsWith(QStringLiteral("Mirrored leg_a onto face B+x of body")),
            qPrintable(reports.message()));
        QVERIFY(!reports.message().contains(QStringLiteral("not an exact image")));
        // again: no symmetric face is free any more
        QVERIFY(!editor.mirror(QStringLiteral("leg_a")).ok());
        QVERIFY(reports.refused());
    }

    // the posture and the generated CPG say what they changed
    void postureAndGeneratedCpgSayWhatChanged() {
        DesignDocument doc;
        doc.reset(quadruped(), QString());
        DesignEditor editor(&doc);
        Reports reports(&editor);
        std::vector<std::array<double, 3>> joints;
        for (const model::Module& m : doc.design().modules())
            joints.push_back(m.joints);
        QVERIFY(editor.applyPosture(joints).ok());
        QCOMPARE(reports.message(),
                 QStringLiteral("The design already has the most symmetric posture."));
        joints[1][0] = 30;
        QVERIFY(editor.applyPosture(joints).ok());
        QVERIFY2(reports.message().contains(QStringLiteral("1 module(s) moved")),
                 qPrintable(reports.message()));
        joints.pop_back();
        QVERIFY(!editor.applyPosture(joints).ok());
        QVERIFY(reports.refused());

        QVERIFY(editor.generateCpg(QStringLiteral("auto")).ok());
        QVERIFY2(reports.message().startsWith(QStringLiteral("Generated a CPG: ")),
                 qPrintable(reports.message()));
        QVERIFY(reports.message().contains(QStringLiteral("open parameters")));
    }
};

QTEST_MAIN(TestDesignEditor)
#include "test_design_editor.moc"
