#include "widgets/main_window.h"

#include "core/model/config_xml.h"
#include "core/model/cpg_edit.h"
#include "core/symmetry/cpg_design.h"
#include "core/symmetry/structural_graph.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "sim/export/exporters.h"
#include "sim/gait_evaluation.h"
#include "widgets/assembly_view.h"
#include "widgets/attach_panel.h"
#include "widgets/cpg_editor.h"
#include "widgets/design_document.h"
#include "widgets/module_tree_model.h"
#include "widgets/optimization_panel.h"
#include "widgets/property_panel.h"
#include "widgets/simulation_panel.h"
#include "widgets/simulation_settings_dialog.h"
#include "widgets/symmetry_panel.h"

#include <QAction>
#include <QCloseEvent>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QHeaderView>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPainter>
#include <QPushButton>
#include <QSettings>
#include <QStatusBar>
#include <QTimer>
#include <QTreeView>

namespace roombots::widgets {

namespace {
const char* const kRecentFilesKey = "recentFiles";
constexpr int kMaxRecentFiles = 8;
}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
    resize(1280, 800);
    document_ = new DesignDocument(this);
    view_ = new AssemblyView(this);
    setCentralWidget(view_);
    createDocks();
    createActions();
    statusBar()->showMessage(tr("Click a free face (yellow) to attach a module."));

    // the document drives every view
    connect(document_, &DesignDocument::designChanged, this, &MainWindow::designChanged);
    connect(document_, &DesignDocument::simulationChanged, this, [this] {
        simulation_->setConfig(document_->config());
        optimization_->setConfig(document_->config());
    });
    connect(document_, &DesignDocument::modifiedChanged, this, &MainWindow::updateTitle);
    connect(document_, &DesignDocument::filePathChanged, this, &MainWindow::updateTitle);

    // the 3D view selects
    connect(view_, &AssemblyView::faceClicked, this, &MainWindow::selectFace);
    connect(view_, &AssemblyView::moduleClicked, this, &MainWindow::selectModule);
    connect(view_, &AssemblyView::emptyClicked, this, [this] { selectModule(QString()); });

    // the property panel asks for edits
    connect(properties_, &PropertyPanel::renameRequested, this,
            [this](const QString& id, const QString& name) {
                const auto r = document_->edit(tr("Rename %1").arg(id),
                                               [&](auto& d) { return d.renameModule(id, name); });
                reportRefusal(tr("Cannot rename %1").arg(id), r.reason());
            });
    connect(properties_, &PropertyPanel::jointRequested, this,
            [this](const QString& id, int joint, double degrees) {
                const auto r = document_->edit(
                    tr("Set %1 J%2 to %3\u00b0").arg(id).arg(joint).arg(degrees),
                    [&](auto& d) { return d.setJoint(id, joint, degrees); },
                    QStringLiteral("joint:%1:%2").arg(id).arg(joint));
                reportRefusal(tr("Cannot move J%1 of %2").arg(joint).arg(id), r.reason());
            });
    connect(properties_, &PropertyPanel::rotationRequested, this,
            [this](const QString& id, int rotation) {
                const auto r =
                    document_->edit(tr("Rotate %1 to %2\u00b0").arg(id).arg(rotation * 90),
                                    [&](auto& d) { return d.setRotation(id, rotation); });
                reportRefusal(tr("Cannot rotate %1").arg(id), r.reason());
            });
    connect(properties_, &PropertyPanel::rootPoseRequested, this,
            [this](const model::RootPose& pose) {
                const auto r = document_->edit(
                    tr("Move the root module"), [&](auto& d) { return d.setRootPose(pose); },
                    QStringLiteral("rootPose"));
                reportRefusal(tr("Cannot move the root module"), r.reason());
            });
    connect(properties_, &PropertyPanel::removeRequested, this, [this](const QString& id) {
        const auto r =
            document_->edit(tr("Delete %1").arg(id), [&](auto& d) { return d.removeModule(id); });
        reportRefusal(tr("Cannot delete %1").arg(id), r.reason());
    });

    // the attach panel previews and confirms
    connect(attach_, &AttachPanel::previewChanged, this, &MainWindow::updatePreview);
    connect(attach_, &AttachPanel::attachRequested, this, &MainWindow::attachSelected);
    connect(attach_, &AttachPanel::cancelled, this, [this] { selectModule(selectedModule_); });

    // the symmetry view colours, highlights and applies its posture
    connect(symmetry_, &SymmetryPanel::pairSelected, this,
            [this](const QString& a, const QString& b) {
                view_->setHighlight(a.isEmpty() ? QStringList() : QStringList{a, b});
            });
    connect(symmetry_, &SymmetryPanel::applyPostureRequested, this,
            [this](const std::vector<std::array<double, 3>>& joints) {
                const auto r =
                    document_->edit(tr("Apply the most symmetric posture"), [&](auto& d) {
                        if (joints.size() != static_cast<size_t>(d.moduleCount()))
                            return model::EditResult::refused(tr("the design changed"));
                        for (int i = 0; i < d.moduleCount(); ++i) {
                            const QString id = d.modules()[static_cast<size_t>(i)].id;
                            const auto ok = d.setJoints(id, joints[static_cast<size_t>(i)]);
                            if (!ok.ok())
                                return ok;
                        }
                        return model::EditResult::done();
                    });
                reportRefusal(tr("Cannot apply the posture"), r.reason());
            });

    // the simulation view draws its snapshots in the 3D view
    connect(simulation_, &SimulationPanel::posesChanged, view_, &AssemblyView::setLivePoses);
    connect(simulation_, &SimulationPanel::designShown, view_, &AssemblyView::clearLivePoses);

    // the CPG editor asks for CPG edits
    connectCpgEditor();

    // the optimization view's best parameters go to the design or the simulation
    connect(optimization_, &OptimizationPanel::applyBestRequested, this,
            &MainWindow::applyParameters);
    connect(optimization_, &OptimizationPanel::watchBestRequested, this,
            &MainWindow::watchParameters);

    designChanged();
    view_->frameAll();
    updateTitle();
}

MainWindow::~MainWindow() = default;

void MainWindow::createDocks() {
    // module tree
    treeModel_ = new ModuleTreeModel(this);
    tree_ = new QTreeView(this);
    tree_->setModel(treeModel_);
    tree_->setSelectionMode(QAbstractItemView::SingleSelection);
    tree_->header()->setSectionResizeMode(QHeaderView::ResizeToContents);
    auto* treeDock = new QDockWidget(tr("Modules"), this);
    treeDock->setObjectName(QStringLiteral("modulesDock"));
    treeDock->setWidget(tree_);
    addDockWidget(Qt::LeftDockWidgetArea, treeDock);
    connect(tree_->selectionModel(), &QItemSelectionModel::currentChanged, this,
            [this](const QModelIndex& current) {
                if (!syncingTree_)
                    selectModule(treeModel_->moduleId(current));
            });

    // properties and attach panels
    properties_ = new PropertyPanel(this);
    auto* propertiesDock = new QDockWidget(tr("Properties"), this);
    propertiesDock->setObjectName(QStringLiteral("propertiesDock"));
    propertiesDock->setWidget(properties_);
    addDockWidget(Qt::RightDockWidgetArea, propertiesDock);
    attach_ = new AttachPanel(this);
    auto* attachDock = new QDockWidget(tr("Attach module"), this);
    attachDock->setObjectName(QStringLiteral("attachDock"));
    attachDock->setWidget(attach_);
    addDockWidget(Qt::RightDockWidgetArea, attachDock);

    // the symmetry view
    symmetry_ = new SymmetryPanel(this);
    symmetryDock_ = new QDockWidget(tr("Symmetry"), this);
    symmetryDock_->setObjectName(QStringLiteral("symmetryDock"));
    symmetryDock_->setWidget(symmetry_);
    addDockWidget(Qt::LeftDockWidgetArea, symmetryDock_);

    // the live simulation, below the 3D view only
    setCorner(Qt::BottomLeftCorner, Qt::LeftDockWidgetArea);
    setCorner(Qt::BottomRightCorner, Qt::RightDockWidgetArea);
    simulation_ = new SimulationPanel(this);
    simulationDock_ = new QDockWidget(tr("Simulation"), this);
    simulationDock_->setObjectName(QStringLiteral("simulationDock"));
    simulationDock_->setWidget(simulation_);
    addDockWidget(Qt::BottomDockWidgetArea, simulationDock_);

    // the optimization, in a tab beside the simulation
    optimization_ = new OptimizationPanel(this);
    optimizationDock_ = new QDockWidget(tr("Optimization"), this);
    optimizationDock_->setObjectName(QStringLiteral("optimizationDock"));
    optimizationDock_->setWidget(optimization_);
    addDockWidget(Qt::BottomDockWidgetArea, optimizationDock_);
    tabifyDockWidget(simulationDock_, optimizationDock_);

    // the CPG graph, in a tab too
    cpg_ = new CpgEditor(this);
    cpgDock_ = new QDockWidget(tr("CPG"), this);
    cpgDock_->setObjectName(QStringLiteral("cpgDock"));
    cpgDock_->setWidget(cpg_);
    addDockWidget(Qt::BottomDockWidgetArea, cpgDock_);
    tabifyDockWidget(optimizationDock_, cpgDock_);
    simulationDock_->raise();
    // the 3D view keeps most of the height
    resizeDocks({simulationDock_}, {200}, Qt::Vertical);
}

void MainWindow::connectCpgEditor() {
    // a CPG edit as one undo step; a refused one says why and the editor shows the design as is
    const auto edit = [this](const QString& text, const QString& refusal,
                             const DesignDocument::Edit& apply) {
        const auto r = document_->edit(text, apply);
        if (!r.ok()) {
            reportRefusal(refusal, r.reason());
            cpg_->setDesign(document_->design());
        }
        return r.ok();
    };
    connect(cpg_, &CpgEditor::linkParamRequested, this,
            [this, edit](const QString& child, const QString& from, const QString& name,
                         const cpg::ParamSpec& spec) {
                edit(tr("Set %1 of the link %2 \u2192 %3").arg(name, from, child),
                     tr("Cannot edit the link %1 \u2192 %2").arg(from, child),
                     [&](auto& d) { return model::setLinkParam(d, child, from, name, spec); });
            });
    connect(cpg_, &CpgEditor::neuronParamRequested, this,
            [this, edit](const QString& id, const QString& name, const cpg::ParamSpec& spec) {
                edit(tr("Set %1 of neuron %2").arg(name, id), tr("Cannot edit neuron %1").arg(id),
                     [&](auto& d) { return model::setNeuronParam(d, id, name, spec); });
            });
    connect(cpg_, &CpgEditor::neuronServoRequested, this,
            [this, edit](const QString& id, double sign, double servoOffset) {
                edit(tr("Set the servo of neuron %1").arg(id), tr("Cannot edit neuron %1").arg(id),
                     [&](auto& d) { return model::setNeuronServo(d, id, sign, servoOffset); });
            });
    connect(cpg_, &CpgEditor::addNeuronRequested, this,
            [this, edit](const QString& module, int joint) {
                const QString id = model::newNeuronId(document_->design(), module, joint);
                if (edit(tr("Add neuron %1").arg(id),
                         tr("Cannot add a neuron on J%1 of %2").arg(joint).arg(module),
                         [&](auto& d) { return model::addNeuron(d, id, module, joint); })) {
                    cpg_->selectNeuron(id);
                    statusBar()->showMessage(
                        tr("Added neuron %1 on J%2 of %3.").arg(id).arg(joint).arg(module));
                }
            });
    connect(cpg_, &CpgEditor::removeNeuronRequested, this, [this, edit](const QString& id) {
        edit(tr("Remove neuron %1").arg(id), tr("Cannot remove neuron %1").arg(id),
             [&](auto& d) { return model::removeNeuron(d, id); });
    });
    connect(cpg_, &CpgEditor::addLinkRequested, this,
            [this, edit](const QString& child, const QString& from) {
                if (edit(tr("Add the link %1 \u2192 %2").arg(from, child),
                         tr("Cannot add the link %1 \u2192 %2").arg(from, child),
                         [&](auto& d) { return model::addLink(d, child, from); }))
                    cpg_->selectLink(child, from);
            });
    connect(cpg_, &CpgEditor::removeLinkRequested, this,
            [this, edit](const QString& child, const QString& from) {
                edit(tr("Remove the link %1 \u2192 %2").arg(from, child),
                     tr("Cannot remove the link %1 \u2192 %2").arg(from, child),
                     [&](auto& d) { return model::removeLink(d, child, from); });
            });
    connect(cpg_, &CpgEditor::modelRequested, this, [this, edit](const QString& name) {
        edit(tr("Switch the CPG to the %1 model").arg(name),
             tr("Cannot switch to the %1 model").arg(name),
             [&](auto& d) { return model::setCpgModel(d, name); });
    });
    connect(cpg_, &CpgEditor::gaitRequested, this, [this, edit](const QString& gait) {
        edit(gait.isEmpty() ? tr("Remove the gait template") : tr("Apply the %1 gait").arg(gait),
             gait.isEmpty() ? tr("Cannot remove the gait template")
                            : tr("Cannot apply the %1 gait").arg(gait),
             [&](auto& d) { return model::setCpgGait(d, gait); });
    });

    // the automatic design of core/symmetry, as roombots design-cpg makes it
    connect(cpg_, &CpgEditor::generateRequested, this, [this, edit](const QString& gait) {
        symmetry::CpgDesign generated;
        const bool done =
            edit(tr("Generate the CPG from the structure (%1)").arg(gait),
                 tr("Cannot generate a CPG (%1)").arg(gait), [&](model::RobotDesign& d) {
                     symmetry::CpgDesignSettings settings;
                     settings.gait = gait;
                     try {
                         generated = symmetry::designCpg(d, settings);
                     } catch (const Error& e) {
                         return model::EditResult::refused(e.message());
                     }
                     model::RobotDesign next = generated.design;
                     const auto r = model::setCpgNetwork(next, next.network());
                     if (r.ok())
                         d = next;
                     return r;
                 });
        if (done)
            statusBar()->showMessage(
                tr("Generated a CPG: %1 neurons, %2 %3, gait %4, %5 open parameters.")
                    .arg(generated.design.network().neurons.size())
                    .arg(generated.legs.size())
                    .arg(generated.chain ? tr("chain") : tr("legs"))
                    .arg(generated.gait)
                    .arg(generated.openParameterCount));
    });
}

void MainWindow::createActions() {
    // file menu
    QMenu* file = menuBar()->addMenu(tr("&File"));
    QAction* newAction = file->addAction(tr("&New"), this, [this] { newDocument(); });
    newAction->setShortcut(QKeySequence::New);
    QAction* openAction = file->addAction(tr("&Open\u2026"), this, [this] {
        const QString path = askOpenFileName();
        if (!path.isEmpty())
            openFile(path);
    });
    openAction->setShortcut(QKeySequence::Open);
    recentMenu_ = file->addMenu(tr("Open &Recent"));
    QAction* saveAction = file->addAction(tr("&Save"), this, [this] { save(); });
    saveAction->setShortcut(QKeySequence::Save);
    QAction* saveAsAction = file->addAction(tr("Save &As\u2026"), this, [this] { saveAs(); });
    saveAsAction->setShortcut(QKeySequence::SaveAs);
    // export for other simulators (the seed's worldMaker, URDF, MuJoCo)
    QMenu* exportMenu = file->addMenu(tr("&Export"));
    const std::pair<const char*, QString> formats[] = {{"wbt", tr("&Webots World\u2026")},
                                                       {"urdf", tr("&URDF\u2026")},
                                                       {"mjcf", tr("&MuJoCo MJCF\u2026")}};
    for (const auto& [format, label] : formats) {
        const QString name = QLatin1String(format);
        exportMenu->addAction(label, this, [this, name] {
            const QString path = askExportFileName(name);
            if (!path.isEmpty())
                exportFile(name, path);
        });
    }
    file->addSeparator();
    QAction* quitAction = file->addAction(tr("&Quit"), this, &QWidget::close);
    quitAction->setShortcut(QKeySequence::Quit);
    updateRecentMenu();

    // edit menu: undo and redo name what they will do
    QMenu* edit = menuBar()->addMenu(tr("&Edit"));
    QAction* undo = document_->undoStack()->createUndoAction(this, tr("&Undo"));
    undo->setShortcut(QKeySequence::Undo);
    QAction* redo = document_->undoStack()->createRedoAction(this, tr("&Redo"));
    redo->setShortcuts(
        {QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z), QKeySequence(Qt::CTRL | Qt::Key_Y)});
    edit->addAction(undo);
    edit->addAction(redo);
    edit->addSeparator();
    deleteAction_ = edit->addAction(tr("&Delete Module"), this, [this] {
        if (!selectedModule_.isEmpty())
            Q_EMIT properties_->removeRequested(selectedModule_);
    });
    deleteAction_->setShortcut(QKeySequence::Delete);
    edit->addSeparator();
    QAction* settings = edit->addAction(tr("Simulation &Settings\u2026"), this,
                                        &MainWindow::editSimulationSettings);
    settings->setObjectName(QStringLiteral("simulationSettingsAction"));

    // view menu
    QMenu* viewMenu = menuBar()->addMenu(tr("&View"));
    QAction* frame = viewMenu->addAction(tr("&Frame All"), view_, &AssemblyView::frameAll);
    frame->setShortcut(Qt::Key_F);
    viewMenu->addSeparator();
    for (QDockWidget* dock : findChildren<QDockWidget*>())
        viewMenu->addAction(dock->toggleViewAction());
}

void MainWindow::editSimulationSettings() {
    SimulationSettingsDialog dialog(document_->config().simulation, this);
    dialog.setObjectName(QStringLiteral("simulationSettings"));
    if (dialog.exec() != QDialog::Accepted)
        return;
    // OK is disabled while the settings break a rule; a refusal here would be a bug
    const QStringList problems = document_->editSimulation(dialog.settings());
    if (!problems.isEmpty())
        QMessageBox::warning(this, tr("Simulation Settings"), problems.join(QLatin1Char('\n')));
    else
        statusBar()->showMessage(tr("Simulation settings changed (Undo reverts them)."), 5000);
}

void MainWindow::designChanged() {
    const model::RobotDesign& d = document_->design();
    treeModel_->setDesign(d);
    tree_->expandAll();
    view_->setDesign(d);
    // the roles colour the modules (seed Algorithm 1 on the elected root: cheap)
    std::vector<bool> effector;
    for (symmetry::Role role : symmetry::moduleRoles(d))
        effector.push_back(role == symmetry::Role::Effector);
    view_->setRoles(effector);
    symmetry_->setDesign(d);
    simulation_->setConfig(document_->config());
    optimization_->setConfig(document_->config());
    cpg_->setDesign(d);
    view_->setHighlight({});
    // keep the selection when it still exists
    if (!d.module(selectedModule_))
        selectedModule_.clear();
    if (selectedFace_ && !d.isFaceFree(selectedModule_, *selectedFace_))
        selectedFace_.reset();
    if (selectedFace_)
        selectFace(selectedModule_, *selectedFace_);
    else
        selectModule(selectedModule_);
}

void MainWindow::selectModule(const QString& id) {
    selectedModule_ = document_->design().module(id) ? id : QString();
    selectedFace_.reset();
    view_->setSelection(selectedModule_, std::nullopt);
    properties_->showModule(document_->design(), selectedModule_);
    attach_->setTarget(document_->design(), QString(), model::Face::AmX);
    view_->setPreview(document_->design(), QString());
    deleteAction_->setEnabled(properties_->deleteButton()->isEnabled());

    // the tree follows without feeding back
    syncingTree_ = true;
    const QModelIndex index = treeModel_->indexOfModule(selectedModule_);
    if (index.isValid())
        tree_->setCurrentIndex(index);
    else
        tree_->clearSelection();
    syncingTree_ = false;
}

void MainWindow::selectFace(const QString& id, model::Face face) {
    if (!document_->design().isFaceFree(id, face)) {
        selectModule(id);
        return;
    }
    selectModule(id);
    selectedFace_ = face;
    view_->setSelection(id, face);
    attach_->setTarget(document_->design(), id, face);
    statusBar()->showMessage(
        tr("Face %1 of %2: choose the new module's face and rotation, then Attach.")
            .arg(model::faceName(face), id));
}

void MainWindow::updatePreview() {
    QString reason;
    const auto preview = attach_->previewDesign(document_->design(), &reason);
    if (preview) {
        view_->setPreview(*preview, attach_->newId());
        attach_->setNote(QString());
    } else {
        view_->setPreview(document_->design(), QString());
        attach_->setNote(attach_->hasTarget() ? tr("Not possible: %1").arg(reason) : QString());
    }
}

void MainWindow::attachSelected() {
    if (!attach_->hasTarget())
        return;
    const QString parent = attach_->parentModule();
    const model::Face parentFace = attach_->parentFace();
    const QString id = attach_->newId();
    const auto r = document_->edit(
        tr("Attach %1 to %2 %3").arg(id, parent, model::faceName(parentFace)), [&](auto& d) {
            return d.addModule(parent, parentFace, id, attach_->childFace(), attach_->rotation(),
                               attach_->newName());
        });
    if (!r.ok()) {
        reportRefusal(tr("Cannot attach %1").arg(id), r.reason());
        return;
    }
    selectModule(id);
    statusBar()->showMessage(
        tr("Attached %1 to face %2 of %3.").arg(id, model::faceName(parentFace), parent));
}

void MainWindow::applyParameters(const Eigen::VectorXd& parameters) {
    // the parameters set into the design's open parameters, as one undoable edit
    const auto r = document_->edit(tr("Apply the best gait"), [&](model::RobotDesign& d) {
        model::RobotConfig config = document_->config();
        config.design = d;
        try {
            if (sim::parameterSpace(config).size() != parameters.size())
                return model::EditResult::refused(tr("the open parameters changed"));
            d = sim::withParameters(config, parameters).design;
        } catch (const Error& e) {
            return model::EditResult::refused(e.message());
        }
        return model::EditResult::done();
    });
    reportRefusal(tr("Cannot apply the best gait"), r.reason());
    if (r.ok())
        statusBar()->showMessage(tr("Applied the best gait to the design."));
}

void MainWindow::watchParameters(const Eigen::VectorXd& parameters) {
    // the design with these parameters, playing in the simulation view
    try {
        const model::RobotConfig& config = document_->config();
        if (sim::parameterSpace(config).size() != parameters.size()) {
            reportRefusal(tr("Cannot watch the best gait"), tr("the open parameters changed"));
            return;
        }
        simulation_->setConfig(sim::withParameters(config, parameters));
    } catch (const Error& e) {
        reportRefusal(tr("Cannot watch the best gait"), e.message());
        return;
    }
    simulationDock_->show();
    simulationDock_->raise();
    simulation_->play();
}

void MainWindow::reportRefusal(const QString& what, const QString& reason) {
    if (reason.isEmpty())
        return;
    statusBar()->showMessage(QStringLiteral("%1: %2").arg(what, reason));
    // the panels show the design as it is, not the refused value
    properties_->showModule(document_->design(), selectedModule_);
}

void MainWindow::updateTitle() {
    const QString path = document_->filePath();
    const QString name = path.isEmpty() ? tr("untitled") : QFileInfo(path).fileName();
    setWindowTitle(tr("%1[*] \u2014 Roombots Studio").arg(name));
    setWindowModified(document_->isModified());
}

bool MainWindow::maybeSave() {
    if (!document_->isModified() || batchMode_)
        return true;
    switch (askUnsavedChanges()) {
        case UnsavedChoice::Save:
            return save();
        case UnsavedChoice::Discard:
            return true;
        case UnsavedChoice::Cancel:
        default:
            return false;
    }
}

bool MainWindow::newDocument() {
    if (!maybeSave())
        return false;
    model::RobotConfig config;
    config.name = QStringLiteral("robot");
    document_->reset(config, QString());
    selectModule(QString());
    view_->frameAll();
    return true;
}

bool MainWindow::openFile(const QString& path) {
    if (!maybeSave())
        return false;
    QString error;
    if (!document_->open(path, &error)) {
        // the current design stays as it was
        lastError_ = error;
        statusBar()->showMessage(tr("Could not open %1").arg(path));
        if (batchMode_)
            qWarning("%s", qPrintable(error));
        else
            showError(tr("Could not open %1").arg(QFileInfo(path).fileName()), error);
        return false;
    }
    addRecentFile(path);
    selectModule(QString());
    view_->frameAll();
    statusBar()->showMessage(tr("Opened %1").arg(path));
    return true;
}

bool MainWindow::saveFile(const QString& path) {
    QString error;
    if (!document_->save(path, &error)) {
        lastError_ = error;
        showError(tr("Could not save %1").arg(QFileInfo(path).fileName()), error);
        return false;
    }
    addRecentFile(path);
    statusBar()->showMessage(tr("Saved %1").arg(path));
    return true;
}

bool MainWindow::exportFile(const QString& format, const QString& path) {
    QString error;
    try {
        const QByteArray bytes = sim::exportRobot(document_->config(), format);
        if (writeFileAtomically(path, bytes, &error)) {
            statusBar()->showMessage(tr("Exported %1").arg(path));
            return true;
        }
    } catch (const Error& e) {
        error = e.message();
    }
    lastError_ = error;
    showError(tr("Could not export %1").arg(QFileInfo(path).fileName()), error);
    return false;
}

bool MainWindow::save() {
    if (document_->filePath().isEmpty())
        return saveAs();
    return saveFile(document_->filePath());
}

bool MainWindow::saveAs() {
    const QString path = askSaveFileName();
    return !path.isEmpty() && saveFile(path);
}

QStringList MainWindow::recentFiles() const {
    return QSettings().value(QLatin1String(kRecentFilesKey)).toStringList();
}

void MainWindow::addRecentFile(const QString& path) {
    QStringList files = recentFiles();
    const QString absolute = QFileInfo(path).absoluteFilePath();
    files.removeAll(absolute);
    files.prepend(absolute);
    while (files.size() > kMaxRecentFiles)
        files.removeLast();
    QSettings().setValue(QLatin1String(kRecentFilesKey), files);
    updateRecentMenu();
}

void MainWindow::updateRecentMenu() {
    recentMenu_->clear();
    const QStringList files = recentFiles();
    for (const QString& f : files)
        recentMenu_->addAction(QFileInfo(f).fileName(), this, [this, f] { openFile(f); })
            ->setToolTip(f);
    recentMenu_->setEnabled(!files.isEmpty());
}

MainWindow::UnsavedChoice MainWindow::askUnsavedChanges() {
    const auto answer = QMessageBox::warning(
        this, tr("Unsaved changes"), tr("The design has unsaved changes. Save them?"),
        QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
    if (answer == QMessageBox::Save)
        return UnsavedChoice::Save;
    if (answer == QMessageBox::Discard)
        return UnsavedChoice::Discard;
    return UnsavedChoice::Cancel;
}

QString MainWindow::askOpenFileName() {
    return QFileDialog::getOpenFileName(this, tr("Open configuration"), QString(),
                                        tr("Roombots configurations (*.xml);;All files (*)"));
}

QString MainWindow::askSaveFileName() {
    return QFileDialog::getSaveFileName(this, tr("Save configuration"), document_->filePath(),
                                        tr("Roombots configurations (*.xml)"));
}

QString MainWindow::askExportFileName(const QString& format) {
    const auto f = sim::exportFormatFromName(format);
    const QString suffix = f ? sim::exportFileSuffix(*f) : format;
    QString suggestion = document_->filePath();
    if (!suggestion.isEmpty())
        suggestion = QFileInfo(suggestion).path() + QLatin1Char('/') +
                     QFileInfo(suggestion).completeBaseName() + QLatin1Char('.') + suffix;
    return QFileDialog::getSaveFileName(this, tr("Export"), suggestion,
                                        tr("%1 files (*.%2)").arg(format.toUpper(), suffix));
}

void MainWindow::showError(const QString& title, const QString& text) {
    QMessageBox::warning(this, title, text);
}

void MainWindow::closeEvent(QCloseEvent* event) {
    if (!maybeSave()) {
        event->ignore();
        return;
    }
    // the workers stop before the window goes
    simulation_->shutDown();
    optimization_->shutDown();
    event->accept();
}

void MainWindow::saveScreenshot(const QString& path, const std::function<void(bool)>& done) {
    // the widgets, with the 3D drawing painted where its window sits
    auto finish = [this, path, done](const QImage& drawing) {
        QPixmap shot = grab();
        if (!drawing.isNull()) {
            QPainter painter(&shot);
            QRect r = view_->viewportRect();
            r.moveTopLeft(view_->mapTo(this, r.topLeft()));
            painter.drawImage(r, drawing);
        }
        done(shot.save(path, "PNG"));
    };
    if (!view_->isRendering()) {
        // still from the event loop, so that done may quit it
        QTimer::singleShot(0, this, [finish] { finish(QImage()); });
        return;
    }
    // give Qt3D time to upload and draw the scene, and keep the second of two captures so
    // that at least one whole frame was drawn before
    QTimer::singleShot(1000, this, [this, finish] {
        view_->captureImage([this, finish](const QImage&) { view_->captureImage(finish); });
    });
}

}  // namespace roombots::widgets
