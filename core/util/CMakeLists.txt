# roombots_util: errors, safe file reads and writes, where the shipped files are
add_library(roombots_util STATIC
  error.h error.cpp
  files.h files.cpp
  data_files.h data_files.cpp
)
roombots_layer(roombots_util core/util)
target_link_libraries(roombots_util PUBLIC Qt5::Core)
# the source tree: where an uninstalled build finds its examples and the DTD
target_compile_definitions(roombots_util PRIVATE ROOMBOTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
