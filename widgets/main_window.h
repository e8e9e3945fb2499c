#pragma once
// The Roombots Studio main window: the 3D assembly view in the centre, the module tree, the
// property panel, the attach panel and the symmetry dock around it; File and Edit menus with
// undo/redo, recent files and an unsaved-changes prompt. Questions to the user go through
// virtual functions so that tests can answer them.

#include "core/model/module.h"
#include "widgets/simulation_panel.h"

#include <QMainWindow>
#include <QStringList>
#include <functional>
#include <optional>

class QAction;
class QDockWidget;
class QLabel;
class QMenu;
class QTreeView;

namespace roombots::widgets {

class AssemblyView;
class AttachPanel;
class DesignDocument;
class DesignEditor;
class ModuleTreeModel;
class CpgEditor;
class OptimizationPanel;
class PropertyPanel;
class SimulationPanel;
class SymmetryPanel;

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    /// What the user chose when asked about unsaved changes.
    enum class UnsavedChoice { Save, Discard, Cancel };

    explicit MainWindow(QWidget* parent = nullptr);
    ~MainWindow() override;

    /// The edited document (configuration, file, undo stack).
    DesignDocument* document() const { return document_; }
    AssemblyView* assemblyView() const { return view_; }
    QTreeView* moduleTree() const { return tree_; }
    ModuleTreeModel* moduleTreeModel() const { return treeModel_; }
    PropertyPanel* propertyPanel() const { return properties_; }
    AttachPanel* attachPanel() const { return attach_; }
    /// The symmetry view and its dock.
    SymmetryPanel* symmetryPanel() const { return symmetry_; }
    QDockWidget* symmetryDock() const { return symmetryDock_; }
    /// The live simulation view and its dock.
    SimulationPanel* simulationPanel() const { return simulation_; }
    QDockWidget* simulationDock() const { return simulationDock_; }
    /// The CPG editor and its dock.
    CpgEditor* cpgEditor() const { return cpg_; }
    QDockWidget* cpgDock() const { return cpgDock_; }
    /// The optimization view and its dock.
    OptimizationPanel* optimizationPanel() const { return optimization_; }
    QDockWidget* optimizationDock() const { return optimizationDock_; }

    /// The selected module (empty: none) and face (when a free face was picked).
    const QString& selectedModule() const { return selectedModule_; }
    std::optional<model::Face> selectedFace() const { return selectedFace_; }
    /// Selects a module (empty: none) everywhere: 3D view, tree, property panel.
    void selectModule(const QString& id);
    /// Selects a free face of a module and targets the attach panel at it.
    void selectFace(const QString& id, model::Face face);

    /// Opens path after asking about unsaved changes; on a read error shows the
    /// "file:line:column: message" text and keeps the current design. Returns success.
    bool openFile(const QString& path);
    /// Opens an example robot as an untitled copy (Save asks where: the examples stay as
    /// shipped) after asking about unsaved changes. Returns success.
    bool openExample(const QString& path);
    /// Saves to path (becomes the document's file); shows the error on failure.
    bool saveFile(const QString& path);
    /// Exports the design for another simulator (format "wbt", "urdf" or "mjcf", see
    /// sim/export/exporters.h) to path, atomically; shows the error on failure. Refuses the
    /// design's own file.
    bool exportFile(const QString& format, const QString& path);
    /// Where the export dialog proposes to write format for the design at designPath: beside
    /// it, its name with the format's suffix, never the design's own name (MJCF is XML too:
    /// NAME.mjcf.xml). Empty without a path.
    static QString suggestedExportPath(const QString& designPath, const QString& format);
    /// Starts a new design with one module after asking about unsaved changes.
    bool newDocument();
    /// Shows the simulation dock and plays the design's simulation at speed (the studio's
    /// --play).
    void play(SimulationPanel::Speed speed);
    /// Edit > Simulation Settings: the <simulation> settings in a dialog; OK changes them as
    /// one undo step.
    void editSimulationSettings();
    void chooseEngine(roombots::model::Engine engine);
    /// Asks about unsaved changes when there are some; false when the user cancels.
    bool maybeSave();

    /// The recently opened or saved files, most recent first (kept in QSettings).
    QStringList recentFiles() const;
    /// The last error shown to the user.
    const QString& lastError() const { return lastError_; }

    /// In batch mode (e.g. --screenshot) nothing asks: errors go to the log and unsaved
    /// changes are discarded.
    void setBatchMode(bool on) { batchMode_ = on; }

    /// Renders the window with the 3D drawing into a PNG at path, then calls done(ok).
    void saveScreenshot(const QString& path, const std::function<void(bool)>& done);

    /// The design's edits (each one undoable step, reported in the status bar).
    DesignEditor* editor() const { return editor_; }
    /// Deletes module id and its subtree; asks first when modules below it go too.
    void deleteModule(const QString& id);
    /// Edit > Copy Subtree, Paste Subtree (on the selected free face), Mirror Subtree.
    void copySelected();
    void pasteOnSelectedFace();
    void mirrorSelected();
    /// The last message of the status bar (done or refused edits, file operations).
    const QString& lastMessage() const { return lastMessage_; }
    /// Help > Keyboard Shortcuts: every menu action with a shortcut, then the mouse gestures,
    /// as (what, keys).
    QList<QPair<QString, QString>> keyboardShortcuts() const;
    /// The docks' default arrangement (View > Reset Layout).
    void resetLayout();

protected:
    /// Asks whether to save unsaved changes (a message box; tests override it).
    virtual UnsavedChoice askUnsavedChanges();
    /// Asks for a file to open (a file dialog; tests override it). Empty: cancelled.
    virtual QString askOpenFileName();
    /// Asks for a file to save to (a file dialog; tests override it). Empty: cancelled.
    virtual QString askSaveFileName();
    /// Asks for the file to export to in format (a file dialog; tests override it).
    virtual QString askExportFileName(const QString& format);
    /// Shows an error to the user (a message box; tests override it).
    virtual void showError(const QString& title, const QString& text);
    /// Asks a yes/no question, e.g. before deleting a subtree (tests override it).
    virtual bool askConfirmation(const QString& title, const QString& text);

    void closeEvent(QCloseEvent* event) override;
    bool eventFilter(QObject* watched, QEvent* event) override;

private:
    void createActions();
    void createDocks();
    QDockWidget* addDock(const QString& title, const QString& name, QWidget* content,
                         Qt::DockWidgetArea area, bool scrolled);
    void saveLayout();
    void restoreLayout();
    void connectCpgEditor();
    void designChanged();
    void updateTitle();
    void updatePreview();
    void attachSelected();
    void applyParameters(const Eigen::VectorXd& parameters);
    void watchParameters(const Eigen::VectorXd& parameters);
    /// Plays config (a gait to watch) in the simulation view at real time.
    void watchRobot(const model::RobotConfig& config);
    void learnToWalk();
    void applyLearned(const model::RobotConfig& learned);
    void reportRefusal(const QString& what, const QString& reason);
    void report(const QString& message, bool refused);
    void updateActions();
    static bool hasUnenteredText(QWidget* field);
    QString shortcutsText() const;
    QString aboutText() const;
    void addRecentFile(const QString& path);
    void updateRecentMenu();
    bool save();
    bool saveAs();

    DesignDocument* document_ = nullptr;
    AssemblyView* view_ = nullptr;
    QTreeView* tree_ = nullptr;
    ModuleTreeModel* treeModel_ = nullptr;
    PropertyPanel* properties_ = nullptr;
    AttachPanel* attach_ = nullptr;
    SymmetryPanel* symmetry_ = nullptr;
    QDockWidget* symmetryDock_ = nullptr;
    QDockWidget* propertiesDock_ = nullptr;
    QDockWidget* attachDock_ = nullptr;
    SimulationPanel* simulation_ = nullptr;
    QDockWidget* simulationDock_ = nullptr;
    OptimizationPanel* optimization_ = nullptr;
    QDockWidget* optimizationDock_ = nullptr;
    CpgEditor* cpg_ = nullptr;
    QDockWidget* cpgDock_ = nullptr;
    QMenu* recentMenu_ = nullptr;
    QAction* deleteAction_ = nullptr;
    QAction* undoAction_ = nullptr;
    QAction* redoAction_ = nullptr;
    QAction* copyAction_ = nullptr;
    QAction* pasteAction_ = nullptr;
    QAction* mirrorAction_ = nullptr;
    DesignEditor* editor_ = nullptr;
    QString lastMessage_;
    QByteArray defaultLayout_;
    QString selectedModule_;
    std::optional<model::Face> selectedFace_;
    QString lastError_;
    bool syncingTree_ = false;
    bool batchMode_ = false;
    bool learning_ = false;  // a Learn to walk run is going on

    /// Opens path (after asking about unsaved changes) as the document's file, or as an
    /// untitled copy; on a read error shows it and keeps the design.
    bool load(const QString& path, bool untitled);
    /// The one-module robot of a new document, resting on the ground.
    static model::RobotConfig newRobot();
};

}  // namespace roombots::widgets
