#pragma once
// Where the files the programs ship with are: the example configurations and the file
// format's DTD with its XML catalog. Installed, they are in PREFIX/share/roombots-studio
// beside PREFIX/bin; run from the build tree, in the source tree's configs/ and resources/.

#include <QString>

namespace roombots {

/// The folder of the example configurations (empty when neither place has them).
QString examplesDirectory();

/// The folder holding roombot_config.dtd and catalog.xml (empty when neither place has them).
QString formatDirectory();

}  // namespace roombots
