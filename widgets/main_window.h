#pragma once
// The Roombots Studio main window.

#include <QMainWindow>

namespace roombots::widgets {

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    explicit MainWindow(QWidget* parent = nullptr);
};

}  // namespace roombots::widgets
