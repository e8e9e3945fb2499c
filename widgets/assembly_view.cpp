#include "widgets/assembly_view.h"

#include "widgets/part_mesh.h"

#include <QGuiApplication>
#include <QLabel>
#include <QMatrix4x4>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QScreen>
#include <QTimer>
#include <QVBoxLayout>
#include <QWheelEvent>
#include <Qt3DCore/QEntity>
#include <Qt3DCore/QTransform>
#include <Qt3DExtras/QForwardRenderer>
#include <Qt3DExtras/QPhongAlphaMaterial>
#include <Qt3DExtras/QPhongMaterial>
#include <Qt3DExtras/Qt3DWindow>
#include <Qt3DRender/QAttribute>
#include <Qt3DRender/QBuffer>
#include <Qt3DRender/QCamera>
#include <Qt3DRender/QDirectionalLight>
#include <Qt3DRender/QGeometry>
#include <Qt3DRender/QGeometryRenderer>
#include <Qt3DRender/QRenderCapture>
#include <Qt3DRender/QRenderSettings>

#include <cmath>
#include <memory>

namespace roombots::widgets {

namespace {
// part colours: two shades per half-module (A blue, B orange), and their selected variants
const QColor kPartColours[4] = {QColor(52, 101, 164), QColor(114, 159, 207), QColor(206, 92, 0),
                                QColor(245, 149, 60)};
const QColor kSelectedColours[4] = {QColor(78, 154, 6), QColor(138, 226, 52), QColor(78, 154, 6),
                                    QColor(138, 226, 52)};
const QColor kBackground(236, 239, 243);

QMatrix4x4 toMatrix(const Eigen::Isometry3d& pose) {
    const Eigen::Matrix4d m = pose.matrix();
    QMatrix4x4 q;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
            q(r, c) = static_cast<float>(m(r, c));
    return q;
}

// a flat-shaded mesh as a Qt3D geometry: interleaved positions and normals
Qt3DRender::QGeometryRenderer* makeRenderer(const TriangleMesh& mesh, Qt3DCore::QNode* parent) {
    auto* renderer = new Qt3DRender::QGeometryRenderer(parent);
    auto* geometry = new Qt3DRender::QGeometry(renderer);
    QByteArray bytes;
    bytes.resize(static_cast<int>(mesh.positions.size() * 6 * sizeof(float)));
    float* out = reinterpret_cast<float*>(bytes.data());
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
        for (int k = 0; k < 3; ++k)
            *out++ = mesh.positions[i][k];
        for (int k = 0; k < 3; ++k)
            *out++ = mesh.normals[i][k];
    }
    auto* buffer = new Qt3DRender::QBuffer(geometry);
    buffer->setData(bytes);
    const auto count = static_cast<uint>(mesh.positions.size());
    auto addAttribute = [&](const QString& name, uint offset) {
        auto* a = new Qt3DRender::QAttribute(geometry);
        a->setName(name);
        a->setAttributeType(Qt3DRender::QAttribute::VertexAttribute);
        a->setVertexBaseType(Qt3DRender::QAttribute::Float);
        a->setVertexSize(3);
        a->setByteOffset(offset);
        a->setByteStride(6 * sizeof(float));
        a->setCount(count);
        a->setBuffer(buffer);
        geometry->addAttribute(a);
    };
    addAttribute(Qt3DRender::QAttribute::defaultPositionAttributeName(), 0);
    addAttribute(Qt3DRender::QAttribute::defaultNormalAttributeName(), 3 * sizeof(float));
    renderer->setGeometry(geometry);
    renderer->setPrimitiveType(Qt3DRender::QGeometryRenderer::Triangles);
    return renderer;
}

Qt3DRender::QMaterial* makePhong(const QColor& colour, Qt3DCore::QNode* parent) {
    auto* m = new Qt3DExtras::QPhongMaterial(parent);
    m->setDiffuse(colour);
    m->setAmbient(colour.darker(250));
    m->setSpecular(QColor(40, 40, 40));
    m->setShininess(20);
    return m;
}
}  // namespace

AssemblyView::AssemblyView(QWidget* parent) : QWidget(parent), picker_(design_), preview_(design_) {
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    if (renderingAvailable()) {
        setUp3d();
        layout->addWidget(container_);
    } else {
        // without OpenGL: a note in place of the drawing; picking still works on it
        note_ = new QLabel(tr("The 3D view needs OpenGL, which is not available here.\n"
                              "Use the module tree and the property panel to edit."),
                           this);
        note_->setAlignment(Qt::AlignCenter);
        note_->setMinimumSize(320, 240);
        note_->installEventFilter(this);
        layout->addWidget(note_);
    }
    setDesign(design_);
    frameAll();
}

AssemblyView::~AssemblyView() = default;

bool AssemblyView::renderingAvailable() {
    if (qEnvironmentVariableIsSet("ROOMBOTS_NO_3D"))
        return false;
    const QString platform = QGuiApplication::platformName();
    if (platform == QLatin1String("offscreen") || platform == QLatin1String("minimal"))
        return false;
    QOpenGLContext context;
    return context.create();
}

void AssemblyView::setUp3d() {
    window3d_ = new Qt3DExtras::Qt3DWindow();
    window3d_->defaultFrameGraph()->setClearColor(kBackground);
    // frames only when something changed: an idle view costs the GUI thread nothing
    window3d_->renderSettings()->setRenderPolicy(Qt3DRender::QRenderSettings::OnDemand);
    window3d_->installEventFilter(this);
    container_ = QWidget::createWindowContainer(window3d_, this);
    container_->setMinimumSize(320, 240);
    container_->setFocusPolicy(Qt::StrongFocus);

    // a render capture above the default frame graph, for screenshots
    capture_ = new Qt3DRender::QRenderCapture();
    Qt3DRender::QFrameGraphNode* frameGraph = window3d_->activeFrameGraph();
    window3d_->setActiveFrameGraph(capture_);
    frameGraph->setParent(capture_);

    // the scene root with two lights that follow no camera
    root_ = new Qt3DCore::QEntity();
    const QVector3D lightDirections[2] = {QVector3D(-0.4f, -0.6f, -1.0f),
                                          QVector3D(0.7f, 0.5f, -0.3f)};
    const float intensities[2] = {0.9f, 0.45f};
    for (int i = 0; i < 2; ++i) {
        auto* lightEntity = new Qt3DCore::QEntity(root_);
        auto* light = new Qt3DRender::QDirectionalLight(lightEntity);
        light->setWorldDirection(lightDirections[i]);
        light->setIntensity(intensities[i]);
        lightEntity->addComponent(light);
    }

    // shared meshes and materials, built once
    for (int k = 0; k < model::kPartCount; ++k) {
        partMeshes_[k] = makeRenderer(buildPartMesh(k), root_);
        partMaterials_[k] = makePhong(kPartColours[k], root_);
        selectedMaterials_[k] = makePhong(kSelectedColours[k], root_);
    }
    bodyMaterial_ = makePhong(QColor(136, 138, 133), root_);
    effectorMaterial_ = makePhong(QColor(173, 127, 168), root_);
    faceMarker_ = makeRenderer(buildDiskMesh(model::flatDiskRadius() * 0.75), root_);
    markerMaterial_ = makePhong(QColor(252, 233, 79), root_);
    selectedMarkerMaterial_ = makePhong(QColor(204, 0, 0), root_);
    auto* ghost = new Qt3DExtras::QPhongAlphaMaterial(root_);
    ghost->setDiffuse(QColor(117, 80, 123));
    ghost->setAmbient(QColor(117, 80, 123));
    ghost->setAlpha(0.45f);
    ghostMaterial_ = ghost;

    window3d_->camera()->setUpVector(QVector3D(0, 0, 1));
    window3d_->setRootEntity(root_);
}

void AssemblyView::setDesign(const model::RobotDesign& design) {
    design_ = design;
    picker_ = FacePicker(design_);
    livePoses_.clear();
    if (effector_.size() != static_cast<size_t>(design_.moduleCount()))
        effector_.clear();
    if (!design_.module(selectedModule_)) {
        selectedModule_.clear();
        selectedFace_.reset();
    }
    rebuildScene();
}

void AssemblyView::setLivePoses(const std::vector<model::PartPoses>& poses) {
    // the same modules: move the parts without rebuilding the scene
    const bool same = livePoses_.size() == poses.size() &&
                      partTransforms_.size() == poses.size() * model::kPartCount;
    livePoses_ = poses;
    if (!same) {
        rebuildScene();
        return;
    }
    for (size_t i = 0; i < poses.size(); ++i)
        for (int k = 0; k < model::kPartCount; ++k)
            partTransforms_[i * model::kPartCount + static_cast<size_t>(k)]->setMatrix(
                toMatrix(poses[i][static_cast<size_t>(k)]));
}

void AssemblyView::clearLivePoses() {
    if (livePoses_.empty())
        return;
    livePoses_.clear();
    rebuildScene();
}

const std::vector<model::PartPoses>& AssemblyView::shownPoses() const {
    return livePoses_.empty() ? picker_.poses() : livePoses_;
}

void AssemblyView::setSelection(const QString& moduleId, std::optional<model::Face> face) {
    selectedModule_ = design_.module(moduleId) ? moduleId : QString();
    selectedFace_ = selectedModule_.isEmpty() ? std::nullopt : face;
    rebuildScene();
}

void AssemblyView::setRoles(const std::vector<bool>& effector) {
    effector_ = effector;
    rebuildScene();
}

void AssemblyView::setHighlight(const QStringList& ids) {
    highlighted_ = ids;
    rebuildScene();
}

void AssemblyView::setPreview(const model::RobotDesign& preview, const QString& ghostId) {
    preview_ = preview;
    ghostId_ = preview_.module(ghostId) ? ghostId : QString();
    rebuildScene();
}

Qt3DCore::QEntity* AssemblyView::addMesh(Qt3DCore::QEntity* parent,
                                         Qt3DRender::QGeometryRenderer* mesh,
                                         Qt3DRender::QMaterial* material,
                                         const Eigen::Isometry3d& pose) {
    auto* entity = new Qt3DCore::QEntity(parent);
    auto* transform = new Qt3DCore::QTransform(entity);
    transform->setMatrix(toMatrix(pose));
    entity->addComponent(mesh);
    entity->addComponent(material);
    entity->addComponent(transform);
    return entity;
}

void AssemblyView::rebuildScene() {
    if (!root_)
        return;
    // the scene is small: rebuild it whole
    delete scene_;
    scene_ = new Qt3DCore::QEntity(root_);
    partTransforms_.clear();
    // live poses that no longer fit the design are not drawn
    const bool live = livePoses_.size() == static_cast<size_t>(design_.moduleCount());
    const auto& poses = live ? livePoses_ : picker_.poses();
    for (int i = 0; i < design_.moduleCount(); ++i) {
        const model::Module& m = design_.modules()[static_cast<size_t>(i)];
        const bool selected = m.id == selectedModule_;
        const bool highlighted = selected || highlighted_.contains(m.id);
        const model::PartPoses& p = poses[static_cast<size_t>(i)];
        // selection first, then roles when known, else two colours per half-module
        const bool byRole = effector_.size() == static_cast<size_t>(design_.moduleCount());
        for (int k = 0; k < model::kPartCount; ++k) {
            Qt3DRender::QMaterial* material = partMaterials_[k];
            if (highlighted)
                material = selectedMaterials_[k];
            else if (byRole)
                material = effector_[static_cast<size_t>(i)] ? effectorMaterial_ : bodyMaterial_;
            Qt3DCore::QEntity* part =
                addMesh(scene_, partMeshes_[k], material, p[static_cast<size_t>(k)]);
            partTransforms_.push_back(part->componentsOfType<Qt3DCore::QTransform>().front());
        }
        // free faces as markers just above the surface (not while simulating)
        for (model::Face f : model::allFaces()) {
            if (live || !design_.isFaceFree(m.id, f))
                continue;
            const bool faceSelected = selected && selectedFace_ == f;
            Eigen::Isometry3d pose = model::facePose(p, f);
            pose.translate(Eigen::Vector3d(0, 0, 0.0008));
            addMesh(scene_, faceMarker_, faceSelected ? selectedMarkerMaterial_ : markerMaterial_,
                    pose);
        }
    }
    // the preview module, translucent
    const int ghost = ghostId_.isEmpty() || live ? -1 : preview_.indexOf(ghostId_);
    if (ghost >= 0) {
        const auto ghostPoses = model::forwardKinematics(preview_);
        for (int k = 0; k < model::kPartCount; ++k)
            addMesh(scene_, partMeshes_[k], ghostMaterial_,
                    ghostPoses[static_cast<size_t>(ghost)][static_cast<size_t>(k)]);
    }
}

void AssemblyView::cameraChanged() {
    if (!window3d_)
        return;
    const QSize size = viewportSize();
    Qt3DRender::QCamera* cam = window3d_->camera();
    cam->lens()->setPerspectiveProjection(static_cast<float>(camera_.fieldOfView),
                                          float(size.width()) / std::max(1, size.height()), 0.01f,
                                          100.0f);
    auto toQt = [](const Eigen::Vector3d& v) {
        return QVector3D(float(v.x()), float(v.y()), float(v.z()));
    };
    cam->setPosition(toQt(camera_.position()));
    cam->setViewCenter(toQt(camera_.target));
    cam->setUpVector(toQt(camera_.up()));
}

QSize AssemblyView::viewportSize() const {
    const QRect r = viewportRect();
    return r.isEmpty() ? QSize(640, 480) : r.size();
}

QWidget* AssemblyView::viewportWidget() const {
    return container_ ? container_ : static_cast<QWidget*>(note_);
}

QRect AssemblyView::viewportRect() const {
    const QWidget* area = container_ ? container_ : static_cast<QWidget*>(note_);
    return area ? area->geometry() : rect();
}

void AssemblyView::frameAll() {
    // a sphere around all cube centres, padded by a cube
    std::vector<Eigen::Vector3d> centres;
    for (const model::PartPoses& p : picker_.poses())
        for (const Eigen::Vector3d& c : model::cubeCentres(p))
            centres.push_back(c);
    Eigen::Vector3d lo = centres.front(), hi = centres.front();
    for (const Eigen::Vector3d& c : centres) {
        lo = lo.cwiseMin(c);
        hi = hi.cwiseMax(c);
    }
    const Eigen::Vector3d centre = (lo + hi) / 2;
    double radius = 0;
    for (const Eigen::Vector3d& c : centres)
        radius = std::max(radius, (c - centre).norm());
    camera_.frame(centre, radius + model::kSphereRadius, viewportSize());
    cameraChanged();
}

void AssemblyView::clickAt(const QPointF& pixel) {
    const PickRay ray = camera_.ray(pixel, viewportSize());
    if (const auto face = picker_.pickFreeFace(ray)) {
        Q_EMIT faceClicked(design_.modules()[static_cast<size_t>(face->module)].id, face->face);
        return;
    }
    if (const auto part = picker_.pickPart(ray)) {
        Q_EMIT moduleClicked(design_.modules()[static_cast<size_t>(part->module)].id);
        return;
    }
    Q_EMIT emptyClicked();
}

void AssemblyView::captureImage(const std::function<void(const QImage&)>& done) {
    if (!capture_) {
        done(QImage());
        return;
    }
    // the render capture answers after the next frame; when it does not within a few
    // seconds, grab the 3D window from the screen instead
    auto answered = std::make_shared<bool>(false);
    Qt3DRender::QRenderCaptureReply* reply = capture_->requestCapture();
    connect(reply, &Qt3DRender::QRenderCaptureReply::completed, this, [reply, done, answered] {
        if (!*answered) {
            *answered = true;
            done(reply->image());
        }
        reply->deleteLater();
    });
    QTimer::singleShot(8000, this, [this, done, answered] {
        if (*answered)
            return;
        *answered = true;
        QScreen* screen = window3d_->screen();
        done(screen ? screen->grabWindow(window3d_->winId()).toImage() : QImage());
    });
}

bool AssemblyView::eventFilter(QObject* watched, QEvent* event) {
    if (watched != window3d_ && watched != note_)
        return QWidget::eventFilter(watched, event);
    switch (event->type()) {
        case QEvent::MouseButtonPress: {
            auto* e = static_cast<QMouseEvent*>(event);
            pressPos_ = lastPos_ = e->localPos();
            pressButton_ = e->button();
            dragged_ = false;
            return true;
        }
        case QEvent::MouseMove: {
            // left drag orbits, right or middle drag pans
            auto* e = static_cast<QMouseEvent*>(event);
            if (pressButton_ == Qt::NoButton)
                return false;
            const QPointF delta = e->localPos() - lastPos_;
            lastPos_ = e->localPos();
            if ((e->localPos() - pressPos_).manhattanLength() > 4)
                dragged_ = true;
            if (!dragged_)
                return true;
            if (pressButton_ == Qt::LeftButton)
                camera_.orbit(-delta.x() * 0.4, delta.y() * 0.4);
            else
                camera_.pan(delta, viewportSize());
            cameraChanged();
            return true;
        }
        case QEvent::MouseButtonRelease: {
            auto* e = static_cast<QMouseEvent*>(event);
            const bool click = !dragged_ && pressButton_ == Qt::LeftButton;
            pressButton_ = Qt::NoButton;
            if (click)
                clickAt(e->localPos());
            return true;
        }
        case QEvent::MouseButtonDblClick:
            frameAll();
            return true;
        case QEvent::Wheel: {
            auto* e = static_cast<QWheelEvent*>(event);
            camera_.zoom(std::pow(0.999, e->angleDelta().y()));
            cameraChanged();
            return true;
        }
        default:
            return QWidget::eventFilter(watched, event);
    }
}

void AssemblyView::resizeEvent(QResizeEvent* event) {
    QWidget::resizeEvent(event);
    cameraChanged();
}

}  // namespace roombots::widgets
