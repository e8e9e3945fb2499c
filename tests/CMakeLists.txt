# the tests CI also runs under the sanitizers (labels core and sim)
add_custom_target(roombots_sanitized_tests)

# what the tests share: the CLI runner, the examples, loop guards (tests/support)
add_library(roombots_test_support STATIC support/support.h support/support.cpp)
roombots_layer(roombots_test_support tests/support)
target_link_libraries(roombots_test_support PUBLIC roombots_model Qt5::Core)
target_compile_definitions(roombots_test_support PRIVATE
  ROOMBOTS_CONFIGS_DIR="${ROOMBOTS_CONFIGS_DIR}"
  ROOMBOTS_CLI="$<TARGET_FILE:roombots>")

# roombots_add_test(NAME SOURCES ... LIBS ... LABELS ... [TIMEOUT S])
# one Qt Test executable per class/subsystem; tests mirror the sources. A test that takes
# more than a few seconds carries the label slow (ctest -LE slow leaves them out); every test
# ends after TIMEOUT seconds (default 300) rather than hang a CI run.
function(roombots_add_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_compile_options(${name} PRIVATE ${ROOMBOTS_WARNINGS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} roombots_test_support Qt5::Test)
  target_compile_definitions(${name} PRIVATE
    ROOMBOTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ROOMBOTS_CONFIGS_DIR="${ROOMBOTS_CONFIGS_DIR}"
    ROOMBOTS_RESOURCES_DIR="${ROOMBOTS_RESOURCES_DIR}"
    ROOMBOTS_CLI="$<TARGET_FILE:roombots>")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT}
    ENVIRONMENT "QT_QPA_PLATFORM=offscreen;XML_CATALOG_FILES=${ROOMBOTS_RESOURCES_DIR}/catalog.xml;ROOMBOTS_TOKEN_FILE=${CMAKE_BINARY_DIR}/tests/user-token")
  if(T_LABELS MATCHES "core|sim")
    add_dependencies(roombots_sanitized_tests ${name})
  endif()
endfunction()

# the sources as .clang-format says
add_test(NAME test_format COMMAND bash ${PROJECT_SOURCE_DIR}/tests/check_format.sh
  ${PROJECT_SOURCE_DIR})
set_tests_properties(test_format PROPERTIES LABELS format TIMEOUT 120)

add_subdirectory(core)
add_subdirectory(sim)
if(ROOMBOTS_BUILD_GUI)
  add_subdirectory(widgets)
endif()
add_subdirectory(app)
if(ROOMBOTS_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
