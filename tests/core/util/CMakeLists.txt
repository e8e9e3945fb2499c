# tests of core/util
roombots_add_test(test_files SOURCES test_files.cpp LIBS roombots_util LABELS core)
