#pragma once
// AssemblyView: the 3D view of the robot being assembled. Qt3D only draws: the parts with
// their real, smoothly shaded shape in their role's colour (body or effector), free connector
// faces as markers, the selection as an outline that keeps the colour, a translucent preview
// of a module about to be attached, on a ground with a 10-cm grid, the world axes and a
// contact shadow under every cube; a legend below names the colours. Clicks are resolved by
// FacePicker on the core kinematics, so the view works, and can be tested, without a GPU.
// While a simulation is shown the camera follows the robot (a toggle), and F frames whatever
// is shown. When OpenGL is missing the view shows a note instead of the drawing and keeps
// picking and its camera.

#include "core/model/robot_design.h"
#include "widgets/face_picker.h"
#include "widgets/orbit_camera.h"

#include <QImage>
#include <QStringList>
#include <QWidget>
#include <functional>
#include <optional>

namespace Qt3DCore {
class QEntity;
class QTransform;
class QComponent;
}  // namespace Qt3DCore
namespace Qt3DExtras {
class Qt3DWindow;
}
namespace Qt3DRender {
class QBuffer;
class QGeometryRenderer;
class QMaterial;
class QRenderCapture;
}  // namespace Qt3DRender
class QCheckBox;
class QLabel;
class QTimer;

namespace roombots::widgets {

class AssemblyView : public QWidget {
    Q_OBJECT
public:
    /// A view; it draws with Qt3D only when renderingAvailable().
    explicit AssemblyView(QWidget* parent = nullptr);
    ~AssemblyView() override;

    /// Whether this process can draw with OpenGL (false on the offscreen and minimal
    /// platforms, or when ROOMBOTS_NO_3D is set).
    static bool renderingAvailable();
    /// Whether this view draws the robot (Qt3D is running).
    bool isRendering() const { return window3d_ != nullptr; }

    /// Shows design at its own joint positions.
    void setDesign(const model::RobotDesign& design);
    /// Draws the modules at these part poses (by module index, e.g. a simulation snapshot)
    /// instead of the design's posture, without face markers or preview.
    void setLivePoses(const std::vector<model::PartPoses>& poses);
    /// Draws the design's own posture again.
    void clearLivePoses();
    /// Whether live poses are drawn.
    bool showsLivePoses() const { return !livePoses_.empty(); }
    /// The points of the path the simulated robot's centre drew on the ground (one per
    /// centimetre, from the start of the run; none for the design).
    const std::vector<Eigen::Vector3f>& trail() const { return trail_; }
    /// The part poses drawn: the live ones when set, else the design's.
    const std::vector<model::PartPoses>& shownPoses() const;
    /// Highlights a module (empty: none) and optionally one of its faces.
    void setSelection(const QString& moduleId, std::optional<model::Face> face);
    /// Shows module ghostId of preview translucently (the module an attach would add);
    /// an empty id hides the preview.
    void setPreview(const model::RobotDesign& preview, const QString& ghostId);
    /// Colours modules by role (by module index, true: effector); empty: by half-module.
    void setRoles(const std::vector<bool>& effector);
    /// Whether modules are coloured by role (roles known for every module).
    bool showsRoles() const;
    /// Highlights these modules besides the selection (e.g. a symmetric pair).
    void setHighlight(const QStringList& ids);
    /// The modules highlighted besides the selection.
    const QStringList& highlighted() const { return highlighted_; }
    /// The highlighted module, or empty.
    const QString& selectedModule() const { return selectedModule_; }
    /// The highlighted face, if any.
    std::optional<model::Face> selectedFace() const { return selectedFace_; }
    /// The module shown as preview, or empty.
    const QString& previewModule() const { return ghostId_; }

    /// The camera; call cameraChanged() after changing it directly.
    OrbitCamera& camera() { return camera_; }
    const OrbitCamera& camera() const { return camera_; }
    /// Applies the camera to the drawing.
    void cameraChanged();
    /// The size of the drawing area in pixels.
    QSize viewportSize() const;
    /// The widget that receives the mouse: the 3D window's container, or the note.
    QWidget* viewportWidget() const;
    /// The drawing area (3D window container or note) in this widget's coordinates.
    QRect viewportRect() const;
    /// Moves the camera so that the whole robot, as shown (design or simulation), is in view.
    void frameAll();
    /// While live poses are shown, keep the robot in view by moving the camera with it.
    void setFollow(bool on);
    bool follows() const { return follow_; }
    /// The centre of the robot as shown: the mean of its cube centres [m].
    Eigen::Vector3d shownCentre() const;
    /// The legend below the drawing (its text names every colour shown).
    QWidget* legend() const { return legend_; }
    /// The follow toggle of the legend bar.
    QCheckBox* followBox() const { return followBox_; }
    /// The ground grid's spacing [m].
    static constexpr double kGridSpacing = 0.1;

    /// Handles a click at a pixel of the drawing area, as the mouse does: emits
    /// faceClicked for a free face, moduleClicked for a part, emptyClicked otherwise.
    void clickAt(const QPointF& pixel);
    /// The picker for the design shown.
    const FacePicker& picker() const { return picker_; }

    /// Renders the drawing into an image and calls done with it (a null image when the
    /// view does not render or the capture fails).
    void captureImage(const std::function<void(const QImage&)>& done);

Q_SIGNALS:
    /// A free connector face was clicked.
    void faceClicked(const QString& moduleId, model::Face face);
    /// A part of a module was clicked (not on a free face).
    void moduleClicked(const QString& moduleId);
    /// The click hit nothing.
    void emptyClicked();

protected:
    bool eventFilter(QObject* watched, QEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;

private:
    void setUp3d();
    void buildGround();
    /// Adds the shown centre to the path (a point per centimetre) and draws it.
    void extendTrail();
    void drawTrail();
    void rebuildScene();
    void updateLegend();
    void placeShadows(const std::vector<model::PartPoses>& poses);
    void recentreGround(const Eigen::Vector3d& at);
    Qt3DCore::QEntity* addMesh(Qt3DCore::QEntity* parent, Qt3DRender::QGeometryRenderer* mesh,
                               Qt3DRender::QMaterial* material, const Eigen::Isometry3d& pose);

    model::RobotDesign design_;
    FacePicker picker_;
    QString selectedModule_;
    std::optional<model::Face> selectedFace_;
    model::RobotDesign preview_;
    QString ghostId_;
    OrbitCamera camera_;
    std::vector<bool> effector_;
    QStringList highlighted_;
    std::vector<model::PartPoses> livePoses_;
    std::vector<Qt3DCore::QTransform*> partTransforms_;     // by 4 * module + part
    std::vector<Qt3DCore::QTransform*> outlineTransforms_;  // (module, part) of outlines
    std::vector<std::pair<int, int>> outlineParts_;
    std::vector<Qt3DCore::QTransform*> shadowTransforms_;  // by 2 * module + cube
    bool follow_ = true;
    std::optional<Eigen::Vector3d> followFrom_;  // the robot's centre the camera last followed
    Eigen::Vector3d followShift_ = Eigen::Vector3d::Zero();  // how far the camera followed it

    // drawing (null without OpenGL)
    Qt3DExtras::Qt3DWindow* window3d_ = nullptr;
    QWidget* container_ = nullptr;
    QLabel* note_ = nullptr;
    std::vector<Eigen::Vector3f> trail_;              // the path of the simulated robot
    int trailGeneration_ = 0;                         // another path (new run, thinned) each time
    int drawnGeneration_ = 0;                         // the path its lines are of
    std::vector<Qt3DCore::QEntity*> trailChunks_;     // its lines, kTrailChunk segments each
    std::vector<Qt3DRender::QBuffer*> trailBuffers_;  // their vertices
    Qt3DCore::QEntity* startCross_ = nullptr;         // where it started
    Qt3DRender::QMaterial* trailMaterial_ = nullptr;
    QTimer* trailTimer_ = nullptr;  // draws it a few times a second
    Qt3DCore::QEntity* root_ = nullptr;
    Qt3DCore::QEntity* scene_ = nullptr;
    Qt3DCore::QTransform* groundTransform_ = nullptr;
    Qt3DRender::QRenderCapture* capture_ = nullptr;
    Qt3DRender::QGeometryRenderer* partMeshes_[4] = {};
    Qt3DRender::QGeometryRenderer* faceMarker_ = nullptr;
    Qt3DRender::QGeometryRenderer* shadowDisk_ = nullptr;
    Qt3DRender::QMaterial* partMaterials_[4] = {};
    Qt3DRender::QMaterial* bodyMaterials_[2] = {};
    Qt3DRender::QMaterial* effectorMaterials_[2] = {};
    Qt3DRender::QMaterial* selectedOutline_ = nullptr;
    Qt3DRender::QMaterial* highlightOutline_ = nullptr;
    Qt3DRender::QMaterial* ghostMaterial_ = nullptr;
    Qt3DRender::QMaterial* markerMaterial_ = nullptr;
    Qt3DRender::QMaterial* selectedMarkerMaterial_ = nullptr;
    Qt3DRender::QMaterial* shadowMaterial_ = nullptr;
    QWidget* legend_ = nullptr;
    QLabel* legendText_ = nullptr;
    QCheckBox* followBox_ = nullptr;

    // mouse gesture state
    QPointF pressPos_;
    QPointF lastPos_;
    Qt::MouseButton pressButton_ = Qt::NoButton;
    bool dragged_ = false;
};

}  // namespace roombots::widgets
