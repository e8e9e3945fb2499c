#include "widgets/module_tree_model.h"

namespace roombots::widgets {

ModuleTreeModel::ModuleTreeModel(QObject* parent) : QAbstractItemModel(parent) {
    setDesign(design_);
}

void ModuleTreeModel::setDesign(const model::RobotDesign& design) {
    beginResetModel();
    design_ = design;
    const int n = design_.moduleCount();
    children_.assign(static_cast<size_t>(n), {});
    parent_.assign(static_cast<size_t>(n), -1);
    row_.assign(static_cast<size_t>(n), 0);
    for (int i = 0; i < n; ++i) {
        const int p = design_.parentIndex(i);
        parent_[static_cast<size_t>(i)] = p;
        if (p >= 0) {
            row_[static_cast<size_t>(i)] =
                static_cast<int>(children_[static_cast<size_t>(p)].size());
            children_[static_cast<size_t>(p)].push_back(i);
        }
    }
    endResetModel();
}

QModelIndex ModuleTreeModel::indexOfModule(const QString& id) const {
    const int i = design_.indexOf(id);
    if (i < 0)
        return QModelIndex();
    return createIndex(row_[static_cast<size_t>(i)], 0, static_cast<quintptr>(i));
}

QString ModuleTreeModel::moduleId(const QModelIndex& index) const {
    if (!index.isValid())
        return QString();
    return design_.modules()[index.internalId()].id;
}

QModelIndex ModuleTreeModel::index(int row, int column, const QModelIndex& parent) const {
    if (column < 0 || column >= ColumnCount || row < 0)
        return QModelIndex();
    if (!parent.isValid())
        return row == 0 && design_.moduleCount() > 0 ? createIndex(0, column, quintptr(0))
                                                     : QModelIndex();
    const auto& kids = children_[parent.internalId()];
    if (row >= static_cast<int>(kids.size()))
        return QModelIndex();
    return createIndex(row, column, static_cast<quintptr>(kids[static_cast<size_t>(row)]));
}

QModelIndex ModuleTreeModel::parent(const QModelIndex& child) const {
    if (!child.isValid())
        return QModelIndex();
    const int p = parent_[child.internalId()];
    if (p < 0)
        return QModelIndex();
    return createIndex(row_[static_cast<size_t>(p)], 0, static_cast<quintptr>(p));
}

int ModuleTreeModel::rowCount(const QModelIndex& parent) const {
    if (!parent.isValid())
        return design_.moduleCount() > 0 ? 1 : 0;
    if (parent.column() != 0)
        return 0;
    return static_cast<int>(children_[parent.internalId()].size());
}

int ModuleTreeModel::columnCount(const QModelIndex&) const {
    return ColumnCount;
}

QVariant ModuleTreeModel::data(const QModelIndex& index, int role) const {
    if (!index.isValid() || (role != Qt::DisplayRole && role != Qt::ToolTipRole))
        return QVariant();
    const model::Module& m = design_.modules()[index.internalId()];
    switch (index.column()) {
        case IdColumn:
            return m.id;
        case NameColumn:
            return m.name;
        case ConnectionColumn:
            if (!m.connection)
                return tr("root");
            return QStringLiteral("%1 <> %2, %3\u00b0")
                .arg(model::faceName(m.connection->parentFace),
                     model::faceName(m.connection->childFace))
                .arg(m.connection->rotation * 90);
        default:
            return QVariant();
    }
}

QVariant ModuleTreeModel::headerData(int section, Qt::Orientation orientation, int role) const {
    if (orientation != Qt::Horizontal || role != Qt::DisplayRole)
        return QVariant();
    switch (section) {
        case IdColumn:
            return tr("Module");
        case NameColumn:
            return tr("Name");
        case ConnectionColumn:
            return tr("Connection");
        default:
            return QVariant();
    }
}

}  // namespace roombots::widgets
