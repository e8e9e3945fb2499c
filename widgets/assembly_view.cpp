#include "widgets/assembly_view.h"

#include "widgets/part_mesh.h"
#include "widgets/role_colours.h"

#include <QCheckBox>
#include <QGuiApplication>
#include <QHBoxLayout>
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
#include <Qt3DExtras/QCylinderMesh>
#include <Qt3DExtras/QForwardRenderer>
#include <Qt3DExtras/QPhongAlphaMaterial>
#include <Qt3DExtras/QPhongMaterial>
#include <Qt3DExtras/QPlaneMesh>
#include <Qt3DExtras/Qt3DWindow>
#include <Qt3DRender/QAttribute>
#include <Qt3DRender/QBuffer>
#include <Qt3DRender/QCamera>
#include <Qt3DRender/QCullFace>
#include <Qt3DRender/QDirectionalLight>
#include <Qt3DRender/QEffect>
#include <Qt3DRender/QFilterKey>
#include <Qt3DRender/QGeometry>
#include <Qt3DRender/QGeometryRenderer>
#include <Qt3DRender/QGraphicsApiFilter>
#include <Qt3DRender/QParameter>
#include <Qt3DRender/QRenderCapture>
#include <Qt3DRender/QRenderPass>
#include <Qt3DRender/QRenderSettings>
#include <Qt3DRender/QShaderProgram>
#include <Qt3DRender/QTechnique>

#include <cmath>
#include <memory>

namespace roombots::widgets {

namespace {
// part colours by half-module when roles are unknown (A blue, B orange, two shades each for
// the two parts of a cube), and by role: body blue, effector orange (darker and lighter parts)
const QColor kPartColours[4] = {QColor(52, 101, 164), QColor(114, 159, 207), QColor(206, 92, 0),
                                QColor(245, 149, 60)};
const QColor kBodyColours[2] = {bodyColour(0), bodyColour(1)};
const QColor kEffectorColours[2] = {effectorColour(0), effectorColour(1)};
const QColor kSelectedOutline(78, 200, 6);
const QColor kHighlightOutline(200, 0, 200);
const QColor kMarker(252, 233, 79);
const QColor kSelectedMarker(204, 0, 0);
const QColor kGhost(160, 120, 170);
const QColor kGround(226, 229, 233);
const QColor kGridMinor(200, 204, 210);
const QColor kGridMajor(150, 156, 165);
const QColor kAxisColours[3] = {QColor(204, 0, 0), QColor(0, 160, 0), QColor(0, 70, 220)};
// the grid: minor lines over +-kGridHalf m, major lines every metre over +-kMajorHalf m
constexpr double kGridHalf = 2.0;
constexpr double kMajorHalf = 6.0;
// the selection outline: the part's mesh, front faces culled, scaled about the cube centre
constexpr float kOutlineScale = 1.07f;
const QColor kBackground(236, 239, 243);
// the path of a simulated robot's centre on the ground, and the cross where it started
const QColor kTrail(117, 80, 123);
constexpr double kTrailSpacing = 0.01;  // a point every centimetre [m]
constexpr double kTrailJump = 0.3;      // a jump this long (a new run, a loop) starts anew [m]
constexpr size_t kTrailMaxPoints = 4000;
constexpr size_t kTrailChunk = 200;  // segments per line entity
constexpr int kTrailRedrawMs = 200;
constexpr float kStartCross = 0.05f;  // half its width [m]

QMatrix4x4 toMatrix(const Eigen::Isometry3d& pose) {
    const Eigen::Matrix4d m = pose.matrix();
    QMatrix4x4 q;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
            q(r, c) = static_cast<float>(m(r, c));
    return q;
}

// a flat-shaded mesh as a Qt3D geometry: interleaved positions and normals
// the vertex buffer of a mesh: position and normal of each vertex, interleaved
QByteArray vertexBytes(const TriangleMesh& mesh) {
    QByteArray bytes;
    bytes.resize(static_cast<int>(mesh.positions.size() * 6 * sizeof(float)));
    float* out = reinterpret_cast<float*>(bytes.data());
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
        for (int k = 0; k < 3; ++k)
            *out++ = mesh.positions[i][k];
        for (int k = 0; k < 3; ++k)
            *out++ = mesh.normals[i][k];
    }
    return bytes;
}

Qt3DRender::QGeometryRenderer* makeRenderer(const TriangleMesh& mesh, Qt3DCore::QNode* parent) {
    auto* renderer = new Qt3DRender::QGeometryRenderer(parent);
    auto* geometry = new Qt3DRender::QGeometry(renderer);
    auto* buffer = new Qt3DRender::QBuffer(geometry);
    buffer->setData(vertexBytes(mesh));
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
    m->setSpecular(QColor(30, 30, 30));
    m->setShininess(30);
    return m;
}

// a colour that no light changes (Qt3D's Phong multiplies every term by the diffuse colour):
// a shader of its own, for OpenGL 3.2 core and 2.0; cullFront draws only the back faces
Qt3DRender::QMaterial* makeFlat(const QColor& colour, Qt3DCore::QNode* parent,
                                bool cullFront = false) {
    static const char* const kVertex32 =
        "#version 150 core\n"
        "in vec3 vertexPosition;\n"
        "uniform mat4 modelViewProjection;\n"
        "void main() { gl_Position = modelViewProjection * vec4(vertexPosition, 1.0); }\n";
    static const char* const kFragment32 =
        "#version 150 core\n"
        "uniform vec4 colour;\n"
        "out vec4 fragColor;\n"
        "void main() { fragColor = colour; }\n";
    static const char* const kVertex20 =
        "attribute highp vec3 vertexPosition;\n"
        "uniform highp mat4 modelViewProjection;\n"
        "void main() { gl_Position = modelViewProjection * vec4(vertexPosition, 1.0); }\n";
    static const char* const kFragment20 =
        "uniform highp vec4 colour;\n"
        "void main() { gl_FragColor = colour; }\n";
    auto* material = new Qt3DRender::QMaterial(parent);
    auto* effect = new Qt3DRender::QEffect(material);
    effect->addParameter(new Qt3DRender::QParameter(QStringLiteral("colour"), colour, effect));
    const struct {
        int major, minor;
        Qt3DRender::QGraphicsApiFilter::OpenGLProfile profile;
        const char* vertex;
        const char* fragment;
    } apis[] = {{3, 2, Qt3DRender::QGraphicsApiFilter::CoreProfile, kVertex32, kFragment32},
                {2, 0, Qt3DRender::QGraphicsApiFilter::NoProfile, kVertex20, kFragment20}};
    for (const auto& api : apis) {
        auto* technique = new Qt3DRender::QTechnique(effect);
        technique->graphicsApiFilter()->setApi(Qt3DRender::QGraphicsApiFilter::OpenGL);
        technique->graphicsApiFilter()->setMajorVersion(api.major);
        technique->graphicsApiFilter()->setMinorVersion(api.minor);
        technique->graphicsApiFilter()->setProfile(api.profile);
        // (the forward renderer draws the passes of techniques filtered "renderingStyle")
        auto* key = new Qt3DRender::QFilterKey(technique);
        key->setName(QStringLiteral("renderingStyle"));
        key->setValue(QStringLiteral("forward"));
        technique->addFilterKey(key);
        auto* pass = new Qt3DRender::QRenderPass(technique);
        auto* program = new Qt3DRender::QShaderProgram(pass);
        program->setVertexShaderCode(api.vertex);
        program->setFragmentShaderCode(api.fragment);
        pass->setShaderProgram(program);
        if (cullFront) {
            auto* cull = new Qt3DRender::QCullFace(pass);
            cull->setMode(Qt3DRender::QCullFace::Front);
            pass->addRenderState(cull);
        }
        technique->addRenderPass(pass);
        effect->addTechnique(technique);
    }
    material->setEffect(effect);
    return material;
}

// a flat colour drawn only where a mesh shows its back faces: around a slightly larger copy
// of a part, the outline of its silhouette
Qt3DRender::QMaterial* makeOutline(const QColor& colour, Qt3DCore::QNode* parent) {
    return makeFlat(colour, parent, true);
}

// line segments (pairs of points) as a Qt3D geometry, with upward normals
Qt3DRender::QGeometryRenderer* makeLines(const std::vector<Eigen::Vector3f>& points,
                                         Qt3DCore::QNode* parent) {
    TriangleMesh lines;
    lines.positions = points;
    lines.normals.assign(points.size(), Eigen::Vector3f::UnitZ());
    Qt3DRender::QGeometryRenderer* r = makeRenderer(lines, parent);
    r->setPrimitiveType(Qt3DRender::QGeometryRenderer::Lines);
    return r;
}

// the grid lines every step over [-half, half]^2 at height z, skipping those every skip steps
std::vector<Eigen::Vector3f> gridLines(double step, double half, int skip, float z) {
    std::vector<Eigen::Vector3f> p;
    const int n = static_cast<int>(std::lround(half / step));
    const float h = static_cast<float>(half);
    for (int i = -n; i <= n; ++i) {
        if (skip > 0 && i % skip == 0)
            continue;
        const float c = static_cast<float>(i * step);
        p.push_back({c, -h, z});
        p.push_back({c, h, z});
        p.push_back({-h, c, z});
        p.push_back({h, c, z});
    }
    return p;
}

// the pose of part k's outline: the part's, scaled about its cube centre
QMatrix4x4 outlineMatrix(const Eigen::Isometry3d& pose, int k) {
    const Eigen::Vector3d c = model::partShape(k).centre;
    QMatrix4x4 scale;
    scale.translate(float(c.x()), float(c.y()), float(c.z()));
    scale.scale(kOutlineScale);
    scale.translate(-float(c.x()), -float(c.y()), -float(c.z()));
    return toMatrix(pose) * scale;
}

QString swatch(const QColor& c, const QString& label) {
    return QStringLiteral("<span style=\"color:%1\">&#9632;</span>&nbsp;%2")
        .arg(c.name(), label.toHtmlEscaped());
}
}  // namespace

AssemblyView::AssemblyView(QWidget* parent) : QWidget(parent), picker_(design_), preview_(design_) {
    trailTimer_ = new QTimer(this);
    trailTimer_->setSingleShot(true);
    trailTimer_->setInterval(kTrailRedrawMs);
    connect(trailTimer_, &QTimer::timeout, this, &AssemblyView::drawTrail);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->setSpacing(0);
    if (renderingAvailable()) {
        setUp3d();
        layout->addWidget(container_, 1);
    } else {
        // without OpenGL: a note in place of the drawing; picking still works on it
        note_ = new QLabel(tr("The 3D view needs OpenGL, which is not available here.\n"
                              "Use the module tree and the property panel to edit."),
                           this);
        note_->setAlignment(Qt::AlignCenter);
        note_->setMinimumSize(320, 200);
        note_->installEventFilter(this);
        layout->addWidget(note_, 1);
    }
    // the legend: what the colours mean, the grid's scale, and the follow toggle
    legend_ = new QWidget(this);
    legend_->setObjectName(QStringLiteral("viewLegend"));
    auto* row = new QHBoxLayout(legend_);
    row->setContentsMargins(6, 2, 6, 2);
    legendText_ = new QLabel(legend_);
    legendText_->setTextFormat(Qt::RichText);
    // (a narrow view: the legend takes a second line rather than hiding items)
    legendText_->setWordWrap(true);
    legendText_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    followBox_ = new QCheckBox(tr("Follow the robot"), legend_);
    followBox_->setChecked(follow_);
    followBox_->setToolTip(tr("While a simulation is shown, the camera moves with the robot"));
    connect(followBox_, &QCheckBox::toggled, this, &AssemblyView::setFollow);
    row->addWidget(legendText_, 1);
    row->addWidget(followBox_);
    layout->addWidget(legend_);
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
    container_->setMinimumSize(240, 160);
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
    }
    for (int shade = 0; shade < 2; ++shade) {
        bodyMaterials_[shade] = makePhong(kBodyColours[shade], root_);
        effectorMaterials_[shade] = makePhong(kEffectorColours[shade], root_);
    }
    selectedOutline_ = makeOutline(kSelectedOutline, root_);
    highlightOutline_ = makeOutline(kHighlightOutline, root_);
    faceMarker_ = makeRenderer(buildDiskMesh(model::flatDiskRadius() * 0.75), root_);
    markerMaterial_ = makePhong(kMarker, root_);
    selectedMarkerMaterial_ = makePhong(kSelectedMarker, root_);
    auto* ghost = new Qt3DExtras::QPhongAlphaMaterial(root_);
    ghost->setDiffuse(kGhost);
    ghost->setAmbient(kGhost.darker(200));
    ghost->setAlpha(0.3f);
    ghostMaterial_ = ghost;
    // contact shadows: a dark translucent disk on the ground under every cube
    shadowDisk_ = makeRenderer(buildDiskMesh(model::kSphereRadius, 24), root_);
    auto* shadow = new Qt3DExtras::QPhongAlphaMaterial(root_);
    shadow->setDiffuse(Qt::black);
    shadow->setAmbient(Qt::black);
    shadow->setSpecular(Qt::black);
    shadow->setAlpha(0.22f);
    shadowMaterial_ = shadow;
    buildGround();

    window3d_->camera()->setUpVector(QVector3D(0, 0, 1));
    window3d_->setRootEntity(root_);
}

void AssemblyView::buildGround() {
    // the ground (z = 0) with a grid every 10 cm (darker every metre) and the world axes; the
    // grid moves in whole metres with the robot, so it never ends under it
    auto* ground = new Qt3DCore::QEntity(root_);
    groundTransform_ = new Qt3DCore::QTransform(ground);
    ground->addComponent(groundTransform_);
    auto* plane = new Qt3DExtras::QPlaneMesh(ground);
    plane->setWidth(static_cast<float>(2 * kMajorHalf));
    plane->setHeight(static_cast<float>(2 * kMajorHalf));
    auto* planeEntity = new Qt3DCore::QEntity(ground);
    auto* planePose = new Qt3DCore::QTransform(planeEntity);
    // (the plane mesh lies in xz facing +y: turned to face +z, just below the grid)
    planePose->setRotation(QQuaternion::fromAxisAndAngle(1, 0, 0, 90));
    planePose->setTranslation(QVector3D(0, 0, -0.0008f));
    planeEntity->addComponent(plane);
    planeEntity->addComponent(makePhong(kGround, root_));
    planeEntity->addComponent(planePose);
    const int perMetre = static_cast<int>(std::lround(1.0 / kGridSpacing));
    auto* minor = new Qt3DCore::QEntity(ground);
    minor->addComponent(makeLines(gridLines(kGridSpacing, kGridHalf, perMetre, 0.0f), minor));
    minor->addComponent(makeFlat(kGridMinor, minor));
    auto* major = new Qt3DCore::QEntity(ground);
    major->addComponent(makeLines(gridLines(1.0, kMajorHalf, 0, 0.0002f), major));
    major->addComponent(makeFlat(kGridMajor, major));

    // the axes at the world origin: x red, y green, z blue, 35 cm (out from under a robot
    // standing there)
    for (int axis = 0; axis < 3; ++axis) {
        auto* entity = new Qt3DCore::QEntity(root_);
        auto* mesh = new Qt3DExtras::QCylinderMesh(entity);
        mesh->setRadius(0.0035f);
        mesh->setLength(0.35f);
        auto* pose = new Qt3DCore::QTransform(entity);
        // (a cylinder lies along y)
        const QVector3D along = axis == 0   ? QVector3D(1, 0, 0)
                                : axis == 1 ? QVector3D(0, 1, 0)
                                            : QVector3D(0, 0, 1);
        pose->setRotation(QQuaternion::rotationTo(QVector3D(0, 1, 0), along));
        pose->setTranslation(along * 0.175f + QVector3D(0, 0, 0.002f));
        entity->addComponent(mesh);
        entity->addComponent(makeFlat(kAxisColours[axis], entity));
        entity->addComponent(pose);
    }
}

void AssemblyView::recentreGround(const Eigen::Vector3d& at) {
    if (!groundTransform_)
        return;
    groundTransform_->setTranslation(QVector3D(static_cast<float>(std::round(at.x())),
                                               static_cast<float>(std::round(at.y())), 0));
}

void AssemblyView::setDesign(const model::RobotDesign& design) {
    design_ = design;
    picker_ = FacePicker(design_);
    livePoses_.clear();
    followFrom_.reset();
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
    } else {
        for (size_t i = 0; i < poses.size(); ++i)
            for (int k = 0; k < model::kPartCount; ++k)
                partTransforms_[i * model::kPartCount + static_cast<size_t>(k)]->setMatrix(
                    toMatrix(poses[i][static_cast<size_t>(k)]));
        for (size_t o = 0; o < outlineParts_.size(); ++o) {
            const auto [m, k] = outlineParts_[o];
            outlineTransforms_[o]->setMatrix(
                outlineMatrix(poses[static_cast<size_t>(m)][static_cast<size_t>(k)], k));
        }
        placeShadows(poses);
    }
    if (!poses.empty()) {
        const bool first = trail_.empty();
        extendTrail();
        if (first)
            updateLegend();
    }
    // the camera moves with the robot's centre (horizontally), the grid with it
    if (follow_ && !poses.empty()) {
        const Eigen::Vector3d centre = shownCentre();
        if (followFrom_) {
            const Eigen::Vector3d shift(centre.x() - followFrom_->x(),
                                        centre.y() - followFrom_->y(), 0);
            camera_.target += shift;
            followShift_ += shift;
            cameraChanged();
        }
        followFrom_ = centre;
        recentreGround(camera_.target);
    }
}

void AssemblyView::extendTrail() {
    // the centre's ground point, a point per centimetre; a jump starts a new path
    const Eigen::Vector3d c = shownCentre();
    const Eigen::Vector3f point(static_cast<float>(c.x()), static_cast<float>(c.y()), 0.0004f);
    if (!trail_.empty()) {
        const double step = (point - trail_.back()).head<2>().norm();
        if (step < kTrailSpacing)
            return;
        if (step > kTrailJump) {
            trail_.clear();
            ++trailGeneration_;
        }
    }
    trail_.push_back(point);
    if (trail_.size() > kTrailMaxPoints) {
        // (a long run keeps every other point: the path's shape, not its length, is lost)
        std::vector<Eigen::Vector3f> half;
        for (size_t i = 0; i < trail_.size(); i += 2)
            half.push_back(trail_[i]);
        half.push_back(trail_.back());
        trail_ = std::move(half);
        ++trailGeneration_;
    }
    // drawn a few times a second, not at every point
    if (!trailTimer_->isActive())
        trailTimer_->start();
}

void AssemblyView::drawTrail() {
    trailTimer_->stop();
    if (!root_)
        return;
    const auto drop = [](Qt3DCore::QEntity* e) {
        e->setParent(static_cast<Qt3DCore::QNode*>(nullptr));
        e->deleteLater();
    };
    // another path (a new run, a thinned one): nothing drawn of the old one stays
    if (drawnGeneration_ != trailGeneration_ || trail_.empty()) {
        for (Qt3DCore::QEntity* e : trailChunks_)
            drop(e);
        trailChunks_.clear();
        trailBuffers_.clear();
        if (startCross_)
            drop(startCross_);
        startCross_ = nullptr;
        drawnGeneration_ = trailGeneration_;
    }
    if (trail_.empty())
        return;
    // (one material for every chunk: a material of its own each would be a shader of its own)
    if (!trailMaterial_)
        trailMaterial_ = makeFlat(kTrail, root_);
    const auto addLines = [this](const std::vector<Eigen::Vector3f>& lines) {
        auto* e = new Qt3DCore::QEntity(root_);
        e->addComponent(makeLines(lines, e));
        e->addComponent(trailMaterial_);
        return e;
    };
    if (!startCross_) {
        const Eigen::Vector3f& s = trail_.front();
        const Eigen::Vector3f d1(kStartCross, kStartCross, 0), d2(kStartCross, -kStartCross, 0);
        startCross_ = addLines({s - d1, s + d1, s - d2, s + d2});
    }
    // the path in chunks of kTrailChunk segments, each made once at its full size (segments
    // not reached yet collapse onto the last point): a redraw replaces the vertices of the
    // chunks that grew, and the renderer's scene stays as it is
    const size_t segments = trail_.size() - 1;
    const size_t chunks = std::max<size_t>(1, (segments + kTrailChunk - 1) / kTrailChunk);
    const auto chunkLines = [&](size_t k) {
        TriangleMesh lines;
        for (size_t i = k * kTrailChunk; i < (k + 1) * kTrailChunk; ++i) {
            lines.positions.push_back(trail_[std::min(i, segments)]);
            lines.positions.push_back(trail_[std::min(i + 1, segments)]);
        }
        lines.normals.assign(lines.positions.size(), Eigen::Vector3f::UnitZ());
        return lines;
    };
    // (the last chunk drawn may have grown)
    const size_t from = trailChunks_.empty() ? 0 : trailChunks_.size() - 1;
    for (size_t k = from; k < chunks; ++k) {
        const TriangleMesh lines = chunkLines(k);
        if (k < trailChunks_.size()) {
            trailBuffers_[k]->setData(vertexBytes(lines));
            continue;
        }
        Qt3DCore::QEntity* e = addLines(lines.positions);
        trailChunks_.push_back(e);
        const auto* renderer = e->componentsOfType<Qt3DRender::QGeometryRenderer>().value(0);
        trailBuffers_.push_back(renderer->geometry()->attributes().value(0)->buffer());
    }
}

void AssemblyView::clearLivePoses() {
    // back to the design: the camera where it was before it followed the robot
    followFrom_.reset();
    if (!followShift_.isZero()) {
        camera_.target -= followShift_;
        followShift_.setZero();
        cameraChanged();
        recentreGround(camera_.target);
    }
    trail_.clear();
    ++trailGeneration_;
    drawTrail();
    if (livePoses_.empty())
        return;
    livePoses_.clear();
    rebuildScene();
}

void AssemblyView::setFollow(bool on) {
    follow_ = on;
    followFrom_.reset();
    followShift_.setZero();
    if (followBox_->isChecked() != on)
        followBox_->setChecked(on);
}

const std::vector<model::PartPoses>& AssemblyView::shownPoses() const {
    return livePoses_.empty() ? picker_.poses() : livePoses_;
}

Eigen::Vector3d AssemblyView::shownCentre() const {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (const model::PartPoses& p : shownPoses())
        for (const Eigen::Vector3d& c : model::cubeCentres(p)) {
            sum += c;
            ++n;
        }
    return n > 0 ? Eigen::Vector3d(sum / n) : Eigen::Vector3d::Zero();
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

bool AssemblyView::showsRoles() const {
    return !effector_.empty() && effector_.size() == static_cast<size_t>(design_.moduleCount());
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

void AssemblyView::placeShadows(const std::vector<model::PartPoses>& poses) {
    // under each cube, larger and lighter the higher it is (a blob, not a cast shadow)
    size_t t = 0;
    for (const model::PartPoses& p : poses)
        for (const Eigen::Vector3d& c : model::cubeCentres(p)) {
            if (t >= shadowTransforms_.size())
                return;
            const float height = static_cast<float>(std::max(0.0, c.z()));
            Qt3DCore::QTransform* s = shadowTransforms_[t++];
            s->setTranslation(QVector3D(float(c.x()), float(c.y()), 0.0006f));
            s->setScale(std::clamp(0.8f + height, 0.8f, 1.6f));
        }
}

void AssemblyView::rebuildScene() {
    updateLegend();
    if (!root_)
        return;
    // the robot is small: rebuild it whole
    delete scene_;
    scene_ = new Qt3DCore::QEntity(root_);
    partTransforms_.clear();
    outlineTransforms_.clear();
    outlineParts_.clear();
    shadowTransforms_.clear();
    // live poses that no longer fit the design are not drawn
    const bool live = livePoses_.size() == static_cast<size_t>(design_.moduleCount());
    const auto& poses = live ? livePoses_ : picker_.poses();
    const bool byRole = showsRoles();
    for (int i = 0; i < design_.moduleCount(); ++i) {
        const model::Module& m = design_.modules()[static_cast<size_t>(i)];
        const bool selected = m.id == selectedModule_;
        const bool highlighted = !selected && highlighted_.contains(m.id);
        const model::PartPoses& p = poses[static_cast<size_t>(i)];
        for (int k = 0; k < model::kPartCount; ++k) {
            // the role's colour (two shades along the chain of parts), else the half's
            Qt3DRender::QMaterial* material = partMaterials_[k];
            if (byRole)
                material = effector_[static_cast<size_t>(i)] ? effectorMaterials_[k % 2]
                                                             : bodyMaterials_[k % 2];
            const Eigen::Isometry3d& pose = p[static_cast<size_t>(k)];
            Qt3DCore::QEntity* part = addMesh(scene_, partMeshes_[k], material, pose);
            partTransforms_.push_back(part->componentsOfType<Qt3DCore::QTransform>().front());
            // the selection and highlights as outlines: the colour stays the role's
            if (selected || highlighted) {
                Qt3DCore::QEntity* outline =
                    addMesh(scene_, partMeshes_[k], selected ? selectedOutline_ : highlightOutline_,
                            Eigen::Isometry3d::Identity());
                outline->componentsOfType<Qt3DCore::QTransform>().front()->setMatrix(
                    outlineMatrix(pose, k));
                outlineTransforms_.push_back(
                    outline->componentsOfType<Qt3DCore::QTransform>().front());
                outlineParts_.emplace_back(i, k);
            }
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
        // a contact shadow under each cube
        for (int cube = 0; cube < 2; ++cube) {
            Qt3DCore::QEntity* shadow =
                addMesh(scene_, shadowDisk_, shadowMaterial_, Eigen::Isometry3d::Identity());
            shadowTransforms_.push_back(shadow->componentsOfType<Qt3DCore::QTransform>().front());
        }
    }
    placeShadows(poses);
    // the preview module, translucent
    const int ghost = ghostId_.isEmpty() || live ? -1 : preview_.indexOf(ghostId_);
    if (ghost >= 0) {
        const auto ghostPoses = model::forwardKinematics(preview_);
        for (int k = 0; k < model::kPartCount; ++k)
            addMesh(scene_, partMeshes_[k], ghostMaterial_,
                    ghostPoses[static_cast<size_t>(ghost)][static_cast<size_t>(k)]);
    }
}

void AssemblyView::updateLegend() {
    // what each colour means, as drawn now
    QStringList items;
    if (showsRoles())
        items << swatch(kBodyColours[0], tr("body")) << swatch(kEffectorColours[0], tr("effector"));
    else
        items << swatch(kPartColours[0], tr("half A")) << swatch(kPartColours[2], tr("half B"));
    if (livePoses_.empty())
        items << swatch(kMarker, tr("free face"));
    if (livePoses_.empty() && selectedFace_)
        items << swatch(kSelectedMarker, tr("chosen face"));
    if (!selectedModule_.isEmpty())
        items << swatch(kSelectedOutline, tr("selected"));
    if (!highlighted_.isEmpty())
        items << swatch(kHighlightOutline, tr("symmetric pair"));
    if (!ghostId_.isEmpty() && livePoses_.empty())
        items << swatch(kGhost, tr("module to attach"));
    if (!livePoses_.empty() && !trail_.empty())
        items << swatch(kTrail, tr("path from the start (\u00d7)"));
    items << tr("grid %1 cm").arg(kGridSpacing * 100, 0, 'g', 3)
          << QStringLiteral("%1 %2 %3")
                 .arg(swatch(kAxisColours[0], QStringLiteral("x")),
                      swatch(kAxisColours[1], QStringLiteral("y")),
                      swatch(kAxisColours[2], QStringLiteral("z")));
    legendText_->setText(items.join(QStringLiteral(" &nbsp; ")));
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
    // a sphere around all cube centres as shown, padded by a cube
    std::vector<Eigen::Vector3d> centres;
    for (const model::PartPoses& p : shownPoses())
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
    // (at least a module's reach around it, so that a module about to be attached is in view)
    camera_.frame(centre, std::max(radius + model::kSphereRadius, 0.3), viewportSize());
    cameraChanged();
    followFrom_.reset();
    followShift_.setZero();
    recentreGround(centre);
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
            camera_.zoom(std::pow(0.998, e->angleDelta().y()));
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
