target_sources(roombots_core PRIVATE
  error.h error.cpp
  atomic_file.h atomic_file.cpp
  data_files.h data_files.cpp
)
