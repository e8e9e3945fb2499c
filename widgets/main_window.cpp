#include "widgets/main_window.h"

#include "core/model/config_xml.h"
#include "core/model/cpg_edit.h"
#include "core/symmetry/cpg_design.h"
#include "core/symmetry/structural_graph.h"
#include "core/util/data_files.h"
#include "core/util/error.h"
#include "core/util/files.h"
#include "sim/export/exporters.h"
#include "sim/gait_evaluation.h"
#include "sim/learning.h"
#include "sim/remote_run.h"
#include "widgets/assembly_view.h"
#include "widgets/attach_panel.h"
#include "widgets/cpg_editor.h"
#include "widgets/design_document.h"
#include "widgets/design_editor.h"
#include "widgets/module_tree_model.h"
#include "widgets/optimization_panel.h"
#include "widgets/property_panel.h"
#include "widgets/simulation_panel.h"
#include "widgets/simulation_settings_dialog.h"
#include "widgets/symmetry_panel.h"

#include <QAbstractSpinBox>
#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QCloseEvent>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QHeaderView>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QMenuBar>
#include <QMessageBox>
#include <QPainter>
#include <QPushButton>
#include <QScrollArea>
#include <QSettings>
#include <QSpinBox>
#include <QStatusBar>
#include <QTimer>
#include <QTreeView>
#include <utility>

namespace roombots::widgets {

namespace {
const char* const kRecentFilesKey = "recentFiles";
// the window's geometry and its docks' arrangement, and the arrangement's version
const char* const kGeometryKey = "layout/geometry";
const char* const kLayoutKey = "layout/docks";
constexpr int kLayoutVersion = 3;
constexpr int kMaxRecentFiles = 8;
}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
    resize(1200, 760);
    document_ = new DesignDocument(this);
    document_->reset(newRobot(), QString());
    editor_ = new DesignEditor(document_, this);
    view_ = new AssemblyView(this);
    setCentralWidget(view_);
    createDocks();
    createActions();
    defaultLayout_ = saveState(kLayoutVersion);
    restoreLayout();
    statusBar()->showMessage(tr("Click a free face (yellow) to attach a module."));

    // the document drives every view
    connect(document_, &DesignDocument::designChanged, this, &MainWindow::designChanged);
    // another document: the last run's results were of the one before
    connect(document_, &DesignDocument::replaced, optimization_, &OptimizationPanel::forgetResults);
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

    // every edit goes through the editor, which names it and says why when it refuses
    connect(editor_, &DesignEditor::reported, this, &MainWindow::report);

    // the property panel asks for edits
    connect(properties_, &PropertyPanel::renameRequested, editor_, &DesignEditor::rename);
    connect(properties_, &PropertyPanel::jointRequested, editor_, &DesignEditor::setJoint);
    connect(properties_, &PropertyPanel::rotationRequested, editor_, &DesignEditor::setRotation);
    connect(properties_, &PropertyPanel::rootPoseRequested, editor_, &DesignEditor::setRootPose);
    connect(properties_, &PropertyPanel::removeRequested, this, &MainWindow::deleteModule);

    // the attach panel previews and confirms
    connect(attach_, &AttachPanel::previewChanged, this, &MainWindow::updatePreview);
    connect(attach_, &AttachPanel::attachRequested, this, &MainWindow::attachSelected);
    connect(attach_, &AttachPanel::cancelled, this, [this] { selectModule(selectedModule_); });

    // the symmetry view highlights pairs and applies its posture
    connect(symmetry_, &SymmetryPanel::pairSelected, this,
            [this](const QString& a, const QString& b) {
                view_->setHighlight(a.isEmpty() ? QStringList() : QStringList{a, b});
            });
    connect(symmetry_, &SymmetryPanel::applyPostureRequested, this,
            [this](const std::vector<std::array<double, 3>>& joints) {
                editor_->applyPosture(joints);
                // (the new design cleared the panel: the outcome stays below its button)
                symmetry_->showFeedback(lastMessage_);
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
    connect(optimization_, &OptimizationPanel::watchRobotRequested, this, &MainWindow::watchRobot);
    connect(optimization_, &OptimizationPanel::learnRequested, this, &MainWindow::learnToWalk);
    // a server's run, in the status bar too
    connect(optimization_, &OptimizationPanel::remoteConnected, this, [this] {
        report(tr("Connected to %1: watching its run in the Optimization dock.")
                   .arg(optimization_->remoteRun()->address()),
               false);
    });
    connect(optimization_, &OptimizationPanel::remoteFinished, this, [this] {
        report(tr("The run of %1 is over: its result is in the Optimization dock.")
                   .arg(optimization_->remoteRun()->address()),
               false);
    });
    connect(optimization_, &OptimizationPanel::runFinished, this, [this](bool cancelled) {
        // (the status bar said the design changes when it is done)
        if (std::exchange(learning_, false) && cancelled)
            report(tr("Learning stopped: the design is unchanged."), false);
    });
    connect(simulation_, &SimulationPanel::engineChosen, this, &MainWindow::chooseEngine);
    connect(optimization_, &OptimizationPanel::engineChosen, this, &MainWindow::chooseEngine);
    connect(optimization_, &OptimizationPanel::learned, this, &MainWindow::applyLearned);

    // undo from any focus
    qApp->installEventFilter(this);

    designChanged();
    view_->frameAll();
    updateTitle();
}

MainWindow::~MainWindow() = default;

QDockWidget* MainWindow::addDock(const QString& title, const QString& name, QWidget* content,
                                 Qt::DockWidgetArea area, bool scrolled) {
    // a tall form scrolls in a short window rather than setting the window's height
    QWidget* inside = content;
    if (scrolled) {
        auto* scroll = new QScrollArea(this);
        scroll->setWidget(content);
        scroll->setWidgetResizable(true);
        scroll->setFrameShape(QFrame::NoFrame);
        scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
        inside = scroll;
    }
    auto* dock = new QDockWidget(title, this);
    dock->setObjectName(name);
    dock->setWidget(inside);
    addDockWidget(area, dock);
    return dock;
}

void MainWindow::createDocks() {
    // the default arrangement fits a 1024x700 screen: the module tree on the left, the
    // properties and the attach form in tabs on the right, the simulation, optimization, CPG
    // and symmetry views in tabs along the whole bottom
    setCorner(Qt::BottomLeftCorner, Qt::BottomDockWidgetArea);
    setCorner(Qt::BottomRightCorner, Qt::BottomDockWidgetArea);
    setDockOptions(dockOptions() | QMainWindow::GroupedDragging);

    // module tree
    treeModel_ = new ModuleTreeModel(this);
    tree_ = new QTreeView(this);
    tree_->setModel(treeModel_);
    tree_->setSelectionMode(QAbstractItemView::SingleSelection);
    tree_->header()->setSectionResizeMode(QHeaderView::ResizeToContents);
    QDockWidget* treeDock =
        addDock(tr("Modules"), QStringLiteral("modulesDock"), tree_, Qt::LeftDockWidgetArea, false);
    connect(tree_->selectionModel(), &QItemSelectionModel::currentChanged, this,
            [this](const QModelIndex& current) {
                if (!syncingTree_)
                    selectModule(treeModel_->moduleId(current));
            });

    // properties and attach panels
    properties_ = new PropertyPanel(this);
    propertiesDock_ = addDock(tr("Properties"), QStringLiteral("propertiesDock"), properties_,
                              Qt::RightDockWidgetArea, true);
    attach_ = new AttachPanel(this);
    attachDock_ = addDock(tr("Attach module"), QStringLiteral("attachDock"), attach_,
                          Qt::RightDockWidgetArea, true);
    tabifyDockWidget(propertiesDock_, attachDock_);
    propertiesDock_->raise();

    // the live simulation, the optimization and the CPG graph, in tabs
    simulation_ = new SimulationPanel(this);
    simulationDock_ = addDock(tr("Simulation"), QStringLiteral("simulationDock"), simulation_,
                              Qt::BottomDockWidgetArea, false);
    optimization_ = new OptimizationPanel(this);
    optimizationDock_ = addDock(tr("Optimization"), QStringLiteral("optimizationDock"),
                                optimization_, Qt::BottomDockWidgetArea, false);
    tabifyDockWidget(simulationDock_, optimizationDock_);
    cpg_ = new CpgEditor(this);
    cpgDock_ = addDock(tr("CPG"), QStringLiteral("cpgDock"), cpg_, Qt::BottomDockWidgetArea, false);
    tabifyDockWidget(optimizationDock_, cpgDock_);
    // the symmetry view's three columns need the width of the bottom row
    symmetry_ = new SymmetryPanel(this);
    symmetryDock_ = addDock(tr("Symmetry"), QStringLiteral("symmetryDock"), symmetry_,
                            Qt::BottomDockWidgetArea, true);
    tabifyDockWidget(cpgDock_, symmetryDock_);
    simulationDock_->raise();
    // the 3D view keeps most of the height, the side columns their forms' width
    resizeDocks({simulationDock_}, {220}, Qt::Vertical);
    resizeDocks({treeDock, propertiesDock_}, {250, 280}, Qt::Horizontal);
}

void MainWindow::connectCpgEditor() {
    // a refused CPG edit: the editor shows the design as it is (report() refreshes it)
    connect(cpg_, &CpgEditor::linkParamRequested, editor_, &DesignEditor::setLinkParam);
    connect(cpg_, &CpgEditor::neuronParamRequested, editor_, &DesignEditor::setNeuronParam);
    connect(cpg_, &CpgEditor::neuronServoRequested, editor_, &DesignEditor::setNeuronServo);
    connect(cpg_, &CpgEditor::addNeuronRequested, this, [this](const QString& module, int joint) {
        QString id;
        if (editor_->addNeuron(module, joint, &id).ok())
            cpg_->selectNeuron(id);
    });
    connect(cpg_, &CpgEditor::removeNeuronRequested, editor_, &DesignEditor::removeNeuron);
    connect(cpg_, &CpgEditor::addLinkRequested, this,
            [this](const QString& child, const QString& from) {
                if (editor_->addLink(child, from).ok())
                    cpg_->selectLink(child, from);
            });
    connect(cpg_, &CpgEditor::removeLinkRequested, editor_, &DesignEditor::removeLink);
    connect(cpg_, &CpgEditor::modelRequested, editor_, &DesignEditor::setCpgModel);
    connect(cpg_, &CpgEditor::gaitRequested, editor_, &DesignEditor::setCpgGait);
    connect(cpg_, &CpgEditor::generateRequested, editor_, &DesignEditor::generateCpg);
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
    // the example robots, wherever the programs are installed
    QMenu* examples = file->addMenu(tr("Open E&xample"));
    const QDir examplesDir(examplesDirectory());
    for (const QString& f : examplesDir.entryList({QStringLiteral("*.xml")}, QDir::Files)) {
        const QString path = examplesDir.filePath(f);
        examples
            ->addAction(QFileInfo(f).completeBaseName(), this, [this, path] { openExample(path); })
            ->setToolTip(path);
    }
    examples->setEnabled(!examples->isEmpty());
    QAction* saveAction = file->addAction(tr("&Save"), this, [this] { save(); });
    saveAction->setShortcut(QKeySequence::Save);
    QAction* saveAsAction = file->addAction(tr("Save &As\u2026"), this, [this] { saveAs(); });
    // (QKeySequence::SaveAs is empty on some desktops)
    saveAsAction->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S));
    // export for other simulators (the report's worldMaker, URDF, MuJoCo)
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

    // edit menu: undo and redo name what they will do, from any focus (eventFilter)
    QMenu* edit = menuBar()->addMenu(tr("&Edit"));
    undoAction_ = document_->undoStack()->createUndoAction(this, tr("&Undo"));
    undoAction_->setShortcut(QKeySequence::Undo);
    redoAction_ = document_->undoStack()->createRedoAction(this, tr("&Redo"));
    redoAction_->setShortcuts(
        {QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z), QKeySequence(Qt::CTRL | Qt::Key_Y)});
    edit->addAction(undoAction_);
    edit->addAction(redoAction_);
    // (the status bar says what went back or came again)
    connect(undoAction_, &QAction::triggered, this, [this] {
        const QUndoStack* stack = document_->undoStack();
        report(tr("Undone: %1 (Redo brings it back).").arg(stack->text(stack->index())), false);
    });
    connect(redoAction_, &QAction::triggered, this, [this] {
        const QUndoStack* stack = document_->undoStack();
        report(tr("Redone: %1.").arg(stack->text(stack->index() - 1)), false);
    });
    edit->addSeparator();
    copyAction_ = edit->addAction(tr("&Copy Subtree"), this, &MainWindow::copySelected);
    copyAction_->setShortcut(QKeySequence::Copy);
    copyAction_->setStatusTip(tr("Copy the selected module and everything below it"));
    pasteAction_ = edit->addAction(tr("&Paste Subtree"), this, &MainWindow::pasteOnSelectedFace);
    pasteAction_->setShortcut(QKeySequence::Paste);
    pasteAction_->setStatusTip(tr("Attach a copy of the copied subtree at the selected free face"));
    mirrorAction_ = edit->addAction(tr("&Mirror Subtree"), this, &MainWindow::mirrorSelected);
    mirrorAction_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_M));
    mirrorAction_->setStatusTip(
        tr("Attach a copy of the selected subtree where the robot's symmetry maps it"));
    deleteAction_ =
        edit->addAction(tr("&Delete Module"), this, [this] { deleteModule(selectedModule_); });
    deleteAction_->setShortcut(QKeySequence::Delete);
    deleteAction_->setStatusTip(tr("Delete the selected module and everything below it"));
    QAction* ground =
        edit->addAction(tr("Place on &Ground"), this, [this] { editor_->placeOnGround(); });
    ground->setObjectName(QStringLiteral("placeOnGroundAction"));
    ground->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_G));
    ground->setStatusTip(tr("Move the robot up or down until its lowest part touches the ground"));
    edit->addSeparator();
    QAction* settings = edit->addAction(tr("Simulation &Settings\u2026"), this,
                                        &MainWindow::editSimulationSettings);
    settings->setObjectName(QStringLiteral("simulationSettingsAction"));

    // view menu
    QMenu* viewMenu = menuBar()->addMenu(tr("&View"));
    QAction* frame = viewMenu->addAction(tr("&Frame All"), view_, &AssemblyView::frameAll);
    frame->setShortcut(Qt::Key_F);
    QAction* follow = viewMenu->addAction(tr("F&ollow the Robot"));
    follow->setCheckable(true);
    follow->setChecked(view_->follows());
    follow->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_L));
    connect(follow, &QAction::toggled, view_, &AssemblyView::setFollow);
    connect(view_->followBox(), &QCheckBox::toggled, follow, &QAction::setChecked);
    viewMenu->addSeparator();
    for (QDockWidget* dock : findChildren<QDockWidget*>())
        viewMenu->addAction(dock->toggleViewAction());
    viewMenu->addSeparator();
    viewMenu->addAction(tr("&Reset Layout"), this, &MainWindow::resetLayout);

    // help menu
    QMenu* help = menuBar()->addMenu(tr("&Help"));
    QAction* keys = help->addAction(tr("&Keyboard Shortcuts"), this, [this] {
        QMessageBox box(QMessageBox::NoIcon, tr("Keyboard Shortcuts"), shortcutsText(),
                        QMessageBox::Close, this);
        box.setTextFormat(Qt::RichText);
        box.exec();
    });
    keys->setShortcut(QKeySequence::HelpContents);
    help->addAction(tr("&About Roombots Studio"), this,
                    [this] { QMessageBox::about(this, tr("About Roombots Studio"), aboutText()); });
    updateActions();
}

QList<QPair<QString, QString>> MainWindow::keyboardShortcuts() const {
    // every menu action with a shortcut, in menu order, then the 3D view's mouse
    QList<QPair<QString, QString>> list;
    for (QAction* menu : menuBar()->actions()) {
        if (!menu->menu())
            continue;
        for (QAction* a : menu->menu()->actions()) {
            if (a->shortcuts().isEmpty())
                continue;
            QStringList keys;
            for (const QKeySequence& k : a->shortcuts())
                keys << k.toString(QKeySequence::NativeText);
            QString name = a->text();
            name.remove(QLatin1Char('&'));
            // (undo and redo name their next step: their plain names)
            if (a == undoAction_)
                name = tr("Undo");
            else if (a == redoAction_)
                name = tr("Redo");
            else if (a == pasteAction_)
                name = tr("Paste Subtree");
            list.append({name, keys.join(tr(" or "))});
        }
    }
    list.append({tr("Orbit the 3D view"), tr("left drag")});
    list.append({tr("Pan the 3D view"), tr("right or middle drag")});
    list.append({tr("Zoom the 3D view"), tr("mouse wheel")});
    list.append({tr("Frame the robot"), tr("double click")});
    list.append({tr("Select a module or a free face"), tr("click")});
    return list;
}

QString MainWindow::shortcutsText() const {
    QString rows;
    for (const auto& [what, keys] : keyboardShortcuts())
        rows += QStringLiteral("<tr><td>%1</td><td><b>%2</b></td></tr>")
                    .arg(what.toHtmlEscaped(), keys.toHtmlEscaped());
    return QStringLiteral("<table cellspacing=\"6\">%1</table>").arg(rows);
}

QString MainWindow::aboutText() const {
    return tr("<h3>Roombots Studio %1</h3>"
              "<p>Assemble Roombots modular robots, give them a Central Pattern Generator, "
              "simulate them (ODE) and learn their gaits by optimization, on this computer, an "
              "optimizer server or an MPI cluster.</p>"
              "<p>After: Roombots &mdash; Central Pattern Generators, symmetries and online "
              "learning (semester project report, Biologically Inspired Robotics Group, EPFL).</p>"
              "<p>Qt %2, Open Dynamics Engine, Eigen, bliss.</p>")
        .arg(QCoreApplication::applicationVersion(), QString::fromLatin1(qVersion()));
}

void MainWindow::updateActions() {
    const model::RobotDesign& d = document_->design();
    const model::Module* m = d.module(selectedModule_);
    const bool child = m && m->connection;
    copyAction_->setEnabled(child);
    mirrorAction_->setEnabled(child);
    // (the root too: Del then says why it stays)
    deleteAction_->setEnabled(m != nullptr);
    pasteAction_->setEnabled(editor_->canPaste());
    pasteAction_->setText(editor_->canPaste() ? tr("&Paste %1").arg(editor_->copiedModule())
                                              : tr("&Paste Subtree"));
}

// whether a text field (a line edit, a spin box or its line edit) holds text the user typed
// and has not entered yet
bool MainWindow::hasUnenteredText(QWidget* field) {
    QWidget* spin = qobject_cast<QAbstractSpinBox*>(field) ? field : field->parentWidget();
    // a spin box: its text against the text of its value
    if (auto* box = qobject_cast<QDoubleSpinBox*>(spin))
        return box->text() != box->prefix() + box->textFromValue(box->value()) + box->suffix();
    if (auto* box = qobject_cast<QSpinBox*>(spin))
        return box->cleanText() != QString::number(box->value(), box->displayIntegerBase());
    if (qobject_cast<QAbstractSpinBox*>(spin))
        return false;
    auto* edit = qobject_cast<QLineEdit*>(field);
    return edit && edit->isModified();
}

bool MainWindow::eventFilter(QObject* watched, QEvent* event) {
    // Undo and Redo are the design's, even while a text field of this window has the focus
    // (a line edit or spin box would otherwise take the keys for its own text); only text
    // typed and not yet entered is undone in the field itself
    if (event->type() == QEvent::ShortcutOverride) {
        auto* key = static_cast<QKeyEvent*>(event);
        auto* widget = qobject_cast<QWidget*>(watched);
        const Qt::KeyboardModifiers mods =
            key->modifiers() & (Qt::ControlModifier | Qt::ShiftModifier | Qt::AltModifier);
        const bool undoKey =
            key->matches(QKeySequence::Undo) || key->matches(QKeySequence::Redo) ||
            (mods == (Qt::ControlModifier | Qt::ShiftModifier) && key->key() == Qt::Key_Z) ||
            (mods == Qt::ControlModifier && key->key() == Qt::Key_Y);
        if (undoKey && widget && widget->window() == this &&
            (qobject_cast<QLineEdit*>(widget) || qobject_cast<QAbstractSpinBox*>(widget)) &&
            !hasUnenteredText(widget)) {
            event->ignore();
            return true;
        }
    }
    return QMainWindow::eventFilter(watched, event);
}

void MainWindow::play(SimulationPanel::Speed speed) {
    simulationDock_->show();
    simulationDock_->raise();
    simulation_->setSpeed(speed);
    simulation_->play();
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

void MainWindow::chooseEngine(model::Engine engine) {
    model::SimulationSettings s = document_->config().simulation;
    if (s.engine == engine)
        return;
    s.engine = engine;
    const QStringList problems = document_->editSimulation(s);
    if (!problems.isEmpty()) {
        // the panels show the design's engine again
        simulation_->setConfig(document_->config());
        optimization_->setConfig(document_->config());
        QMessageBox::warning(this, tr("Engine"), problems.join(QLatin1Char('\n')));
        return;
    }
    statusBar()->showMessage(tr("Simulations now run in %1 (Undo reverts it).")
                                 .arg(engine == model::Engine::Mujoco ? tr("MuJoCo") : tr("ODE")),
                             5000);
}

void MainWindow::designChanged() {
    const model::RobotDesign& d = document_->design();
    treeModel_->setDesign(d);
    tree_->expandAll();
    view_->setDesign(d);
    // the roles colour the modules (report Algorithm 1 on the elected root: cheap)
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
    propertiesDock_->raise();
    selectedFace_.reset();
    view_->setSelection(selectedModule_, std::nullopt);
    properties_->showModule(document_->design(), selectedModule_);
    attach_->setTarget(document_->design(), QString(), model::Face::AmX);
    view_->setPreview(document_->design(), QString());
    updateActions();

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
    attachDock_->raise();
    // (Enter or Space attaches)
    attach_->attachButton()->setFocus();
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
    const QString id = attach_->newId();
    if (editor_
            ->attach(attach_->parentModule(), attach_->parentFace(), id, attach_->childFace(),
                     attach_->rotation(), attach_->newName())
            .ok())
        selectModule(id);
}

void MainWindow::deleteModule(const QString& id) {
    if (id.isEmpty()) {
        report(tr("Select a module to delete."), true);
        return;
    }
    // a whole subtree goes only when the user says so (the root is refused, with the reason)
    const model::Module* m = document_->design().module(id);
    const QStringList below = editor_->modulesBelow(id);
    if (m && m->connection && !below.isEmpty() && !batchMode_ &&
        !askConfirmation(
            tr("Delete %1").arg(id),
            tr("Delete %1 and %2 below it (%3)? Undo brings them back.")
                .arg(id,
                     below.size() == 1 ? tr("the module") : tr("the %1 modules").arg(below.size()),
                     below.join(QStringLiteral(", ")))))
        return;
    editor_->removeSubtree(id);
}

void MainWindow::copySelected() {
    editor_->copy(selectedModule_);
    updateActions();
}

void MainWindow::pasteOnSelectedFace() {
    if (!selectedFace_) {
        report(editor_->canPaste()
                   ? tr("Select a free face (yellow) in the 3D view to paste %1 on.")
                         .arg(editor_->copiedModule())
                   : tr("Nothing to paste: copy a module first."),
               true);
        return;
    }
    QStringList ids;
    if (editor_->paste(selectedModule_, *selectedFace_, &ids).ok() && !ids.isEmpty())
        selectModule(ids.first());
}

void MainWindow::mirrorSelected() {
    if (selectedModule_.isEmpty()) {
        report(tr("Select the module whose subtree to mirror (e.g. a leg)."), true);
        return;
    }
    QStringList ids;
    if (editor_->mirror(selectedModule_, &ids).ok() && !ids.isEmpty())
        selectModule(ids.first());
}

void MainWindow::applyParameters(const Eigen::VectorXd& parameters) {
    editor_->applyParameters(parameters);
}

void MainWindow::learnToWalk() {
    // the robot made ready (designed CPG, on the ground, from rest), learned in the
    // Optimization dock; the design changes only when it is done
    symmetry::CpgDesign design;
    model::RobotConfig prepared;
    try {
        prepared = sim::learningConfig(document_->config(), sim::LearnSettings{}, &design);
    } catch (const Error& e) {
        reportRefusal(tr("Cannot learn to walk"), e.message());
        return;
    }
    if (!optimization_->startLearning(prepared, kLearnBudget)) {
        reportRefusal(tr("Cannot learn to walk"), optimization_->lastError());
        return;
    }
    learning_ = true;
    optimizationDock_->show();
    optimizationDock_->raise();
    statusBar()->showMessage(
        tr("Learning to walk: a CPG of %1 neurons (%2), %3 open parameters, %4 evaluations "
           "from rest; the design changes when it is done (one undo step).")
            .arg(prepared.design.network().neurons.size())
            .arg(design.gait)
            .arg(design.openParameterCount)
            .arg(kLearnBudget));
}

void MainWindow::applyLearned(const model::RobotConfig& learned) {
    if (!editor_->applyLearned(learned).ok())
        return;
    // and it walks
    simulationDock_->show();
    simulationDock_->raise();
    simulation_->setSpeed(SimulationPanel::Speed::RealTime);
    simulation_->play();
}

void MainWindow::watchParameters(const Eigen::VectorXd& parameters) {
    // the design with these parameters, playing in the simulation view
    try {
        const model::RobotConfig& config = document_->config();
        if (model::parameterSpace(config).size() != parameters.size()) {
            reportRefusal(tr("Cannot watch the best gait"), tr("the open parameters changed"));
            return;
        }
        watchRobot(model::withParameters(config, parameters));
    } catch (const Error& e) {
        reportRefusal(tr("Cannot watch the best gait"), e.message());
    }
}

void MainWindow::watchRobot(const model::RobotConfig& config) {
    simulation_->setConfig(config);
    simulationDock_->show();
    simulationDock_->raise();
    // a gait is watched at its own pace
    simulation_->setSpeed(SimulationPanel::Speed::RealTime);
    simulation_->play();
}

void MainWindow::reportRefusal(const QString& what, const QString& reason) {
    if (!reason.isEmpty())
        report(QStringLiteral("%1: %2.").arg(what, reason), true);
}

void MainWindow::report(const QString& message, bool refused) {
    // the whole message as tool tip, for a status bar narrower than it
    lastMessage_ = message;
    statusBar()->showMessage(message);
    statusBar()->setToolTip(message);
    if (refused) {
        // the panels show the design as it is, not the refused value
        properties_->showModule(document_->design(), selectedModule_);
        cpg_->setDesign(document_->design());
    }
    updateActions();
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

model::RobotConfig MainWindow::newRobot() {
    model::RobotConfig config;
    config.name = QStringLiteral("robot");
    // (resting on the ground, not half in it)
    config.design = sim::placedOnGround(config.design, 0.0);
    return config;
}

bool MainWindow::newDocument() {
    if (!maybeSave())
        return false;
    document_->reset(newRobot(), QString());
    selectModule(QString());
    view_->frameAll();
    return true;
}

bool MainWindow::load(const QString& path, bool untitled) {
    if (!maybeSave())
        return false;
    QString error;
    if (!document_->open(path, &error, untitled)) {
        // the current design stays as it was
        lastError_ = error;
        statusBar()->showMessage(tr("Could not open %1").arg(path));
        if (batchMode_)
            qWarning("%s", qPrintable(error));
        else
            showError(tr("Could not open %1").arg(QFileInfo(path).fileName()), error);
        return false;
    }
    selectModule(QString());
    view_->frameAll();
    return true;
}

bool MainWindow::openFile(const QString& path) {
    if (!load(path, false))
        return false;
    addRecentFile(path);
    statusBar()->showMessage(tr("Opened %1").arg(path));
    return true;
}

bool MainWindow::openExample(const QString& path) {
    if (!load(path, true))
        return false;
    statusBar()->showMessage(
        tr("Opened the example %1 as an untitled copy: Save asks where to keep it.")
            .arg(QFileInfo(path).completeBaseName()));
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
    const QFileInfo target(path), design(document_->filePath());
    if (!document_->filePath().isEmpty() &&
        (target.absoluteFilePath() == design.absoluteFilePath() ||
         (target.exists() && target.canonicalFilePath() == design.canonicalFilePath()))) {
        lastError_ = tr("%1 is the design's own file: export to another name.").arg(path);
        showError(tr("Could not export %1").arg(target.fileName()), lastError_);
        return false;
    }
    try {
        const QByteArray bytes = sim::exportRobot(document_->config(), format);
        if (writeFileSafely(path, bytes, &error)) {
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
    QString path = askSaveFileName();
    // (a name typed without a suffix gets .xml: the Open dialog lists *.xml)
    if (!path.isEmpty() && QFileInfo(path).suffix().isEmpty())
        path += QStringLiteral(".xml");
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
    // by name, with the folder where two files share one (menus show no tool tips)
    QMap<QString, int> names;
    for (const QString& f : files)
        ++names[QFileInfo(f).fileName()];
    for (const QString& f : files) {
        const QFileInfo info(f);
        const QString text = names.value(info.fileName()) > 1
                                 ? tr("%1 (in %2)").arg(info.fileName(), info.path())
                                 : info.fileName();
        recentMenu_->addAction(text, this, [this, f] { openFile(f); })->setToolTip(f);
    }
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
    return QFileDialog::getOpenFileName(this, tr("Open configuration"),
                                        QFileInfo(document_->filePath()).path(),
                                        tr("Roombots configurations (*.xml);;All files (*)"));
}

QString MainWindow::askSaveFileName() {
    return QFileDialog::getSaveFileName(this, tr("Save configuration"), document_->filePath(),
                                        tr("Roombots configurations (*.xml)"));
}

QString MainWindow::suggestedExportPath(const QString& designPath, const QString& format) {
    if (designPath.isEmpty())
        return QString();
    const auto f = sim::exportFormatFromName(format);
    const QString suffix = f ? sim::exportFileSuffix(*f) : format;
    const QFileInfo design(designPath);
    QString path =
        design.path() + QLatin1Char('/') + design.completeBaseName() + QLatin1Char('.') + suffix;
    if (QFileInfo(path).absoluteFilePath() == design.absoluteFilePath())
        path = design.path() + QLatin1Char('/') + design.completeBaseName() + QLatin1Char('.') +
               format + QLatin1Char('.') + suffix;
    return path;
}

QString MainWindow::askExportFileName(const QString& format) {
    const auto f = sim::exportFormatFromName(format);
    const QString suffix = f ? sim::exportFileSuffix(*f) : format;
    return QFileDialog::getSaveFileName(this, tr("Export"),
                                        suggestedExportPath(document_->filePath(), format),
                                        tr("%1 files (*.%2)").arg(format.toUpper(), suffix));
}

bool MainWindow::askConfirmation(const QString& title, const QString& text) {
    return QMessageBox::question(this, title, text, QMessageBox::Yes | QMessageBox::Cancel,
                                 QMessageBox::Cancel) == QMessageBox::Yes;
}

void MainWindow::resetLayout() {
    restoreState(defaultLayout_, kLayoutVersion);
    report(tr("The docks are back in their default places."), false);
}

void MainWindow::saveLayout() {
    QSettings settings;
    settings.setValue(QLatin1String(kGeometryKey), saveGeometry());
    settings.setValue(QLatin1String(kLayoutKey), saveState(kLayoutVersion));
}

void MainWindow::restoreLayout() {
    // the arrangement of the last session (a layout of another version is ignored)
    const QSettings settings;
    restoreGeometry(settings.value(QLatin1String(kGeometryKey)).toByteArray());
    restoreState(settings.value(QLatin1String(kLayoutKey)).toByteArray(), kLayoutVersion);
}

void MainWindow::showError(const QString& title, const QString& text) {
    QMessageBox::warning(this, title, text);
}

void MainWindow::closeEvent(QCloseEvent* event) {
    if (!maybeSave()) {
        event->ignore();
        return;
    }
    saveLayout();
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
