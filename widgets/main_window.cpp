#include "widgets/main_window.h"

namespace roombots::widgets {

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
    setWindowTitle(tr("Roombots Studio"));
    resize(1280, 800);
}

}  // namespace roombots::widgets
