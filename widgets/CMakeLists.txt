# roombots_widgets: views and item models. Never touches ODE objects directly.
add_library(roombots_widgets STATIC)
roombots_layer(roombots_widgets widgets)
target_link_libraries(roombots_widgets PUBLIC roombots_sim roombots_symmetry
  Qt5::Widgets Qt5::3DCore Qt5::3DRender Qt5::3DExtras Qt5::3DInput Qt5::Charts)
target_sources(roombots_widgets PRIVATE
  main_window.h main_window.cpp
  module_tree_model.h module_tree_model.cpp
  design_document.h design_document.cpp
  design_editor.h design_editor.cpp
  orbit_camera.h orbit_camera.cpp
  face_picker.h face_picker.cpp
  part_mesh.h part_mesh.cpp
  assembly_view.h assembly_view.cpp
  property_panel.h property_panel.cpp
  attach_panel.h attach_panel.cpp
  symmetry_panel.h symmetry_panel.cpp
  simulation_worker.h simulation_worker.cpp
  simulation_panel.h simulation_panel.cpp
  objective_view.h objective_view.cpp
  optimization_forms.h optimization_forms.cpp
  optimization_panel.h optimization_panel.cpp
  chart_support.h chart_support.cpp
  cpg_layout.h cpg_layout.cpp
  cpg_editor.h cpg_editor.cpp
  simulation_settings_dialog.h simulation_settings_dialog.cpp
)
