roombots_add_test(test_module_tree_model SOURCES test_module_tree_model.cpp LIBS roombots_widgets LABELS widgets)
roombots_add_test(test_face_picker SOURCES test_face_picker.cpp LIBS roombots_widgets LABELS widgets)
roombots_add_test(test_simulation_panel SOURCES test_simulation_panel.cpp LIBS roombots_widgets LABELS widgets)
roombots_add_test(test_optimization_panel SOURCES test_optimization_panel.cpp LIBS roombots_widgets LABELS widgets)
roombots_add_test(test_remote_run SOURCES test_remote_run.cpp LIBS roombots_widgets LABELS widgets)
add_dependencies(test_remote_run roombots)
roombots_add_test(test_cpg_editor SOURCES test_cpg_editor.cpp LIBS roombots_widgets LABELS widgets)
roombots_add_test(test_main_window SOURCES test_main_window.cpp LIBS roombots_widgets LABELS widgets)
roombots_add_test(test_simulation_settings SOURCES test_simulation_settings.cpp LIBS roombots_widgets LABELS widgets)
# the one test that needs a display: roombots-studio --screenshot under xvfb-run
roombots_add_test(test_studio_screenshot SOURCES test_studio_screenshot.cpp LIBS Qt5::Gui LABELS widgets)
target_compile_definitions(test_studio_screenshot PRIVATE
  ROOMBOTS_STUDIO="$<TARGET_FILE:roombots-studio>")
add_dependencies(test_studio_screenshot roombots-studio)
