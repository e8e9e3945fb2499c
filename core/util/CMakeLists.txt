target_sources(roombots_core PRIVATE
  error.h error.cpp
  atomic_file.h atomic_file.cpp
)
