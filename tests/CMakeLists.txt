# the tests CI also runs under the sanitizers (labels core and sim)
add_custom_target(roombots_sanitized_tests)

# roombots_add_test(NAME SOURCES ... LIBS ... LABELS ...)
# one Qt Test executable per class/subsystem; tests mirror the sources.
function(roombots_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} Qt5::Test)
  target_compile_definitions(${name} PRIVATE
    ROOMBOTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ROOMBOTS_CONFIGS_DIR="${ROOMBOTS_CONFIGS_DIR}"
    ROOMBOTS_RESOURCES_DIR="${ROOMBOTS_RESOURCES_DIR}"
    ROOMBOTS_CLI="$<TARGET_FILE:roombots>")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}"
    ENVIRONMENT "QT_QPA_PLATFORM=offscreen;XML_CATALOG_FILES=${ROOMBOTS_RESOURCES_DIR}/catalog.xml")
  if(T_LABELS MATCHES "core|sim")
    add_dependencies(roombots_sanitized_tests ${name})
  endif()
endfunction()

add_subdirectory(core)
add_subdirectory(sim)
if(ROOMBOTS_BUILD_GUI)
  add_subdirectory(widgets)
endif()
add_subdirectory(app)
if(ROOMBOTS_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
