#pragma once
// ModuleTreeModel: the robot's module tree as a QAbstractItemModel, for the studio's tree
// view. Columns: module id, name, connection (parent face <> own face, rotation).

#include "core/model/robot_design.h"

#include <QAbstractItemModel>

namespace roombots::widgets {

class ModuleTreeModel : public QAbstractItemModel {
    Q_OBJECT
public:
    enum Column { IdColumn, NameColumn, ConnectionColumn, ColumnCount };

    explicit ModuleTreeModel(QObject* parent = nullptr);

    /// Shows design (resets the model).
    void setDesign(const model::RobotDesign& design);
    const model::RobotDesign& design() const { return design_; }

    /// The index of the module with this id (column 0), or an invalid index.
    QModelIndex indexOfModule(const QString& id) const;
    /// The module id shown at index.
    QString moduleId(const QModelIndex& index) const;

    QModelIndex index(int row, int column,
                      const QModelIndex& parent = QModelIndex()) const override;
    QModelIndex parent(const QModelIndex& child) const override;
    int rowCount(const QModelIndex& parent = QModelIndex()) const override;
    int columnCount(const QModelIndex& parent = QModelIndex()) const override;
    QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
    QVariant headerData(int section, Qt::Orientation orientation,
                        int role = Qt::DisplayRole) const override;

private:
    model::RobotDesign design_;
    std::vector<std::vector<int>> children_;  // by module index; the root's parent is -1
    std::vector<int> parent_;
    std::vector<int> row_;
};

}  // namespace roombots::widgets
