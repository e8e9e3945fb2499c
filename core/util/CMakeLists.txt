target_sources(roombots_core PRIVATE
  error.h error.cpp
)
