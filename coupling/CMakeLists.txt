# coupling/: the component between the scales and the `hottear` driver.
# Uses deal.II (ParameterHandler scenes; the macro model) and micro/.
add_library(hottear_coupling
  scene/scene_io.cc
  scene/output_directory.cc
  rve/rve_scene.cc
)
# deal_ii_setup_target uses the plain target_link_libraries signature, so do we.
target_link_libraries(hottear_coupling hottear_micro)
deal_ii_setup_target(hottear_coupling)

set(HOTTEAR_DRIVER_SOURCES driver/main.cc driver/rve_command.cc)
# INTEGRATION-ONLY: cast_command.cc is being written in parallel; remove this guard once it lands.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/driver/cast_command.cc)
  list(APPEND HOTTEAR_DRIVER_SOURCES driver/cast_command.cc)
endif()
add_executable(hottear ${HOTTEAR_DRIVER_SOURCES})
target_link_libraries(hottear hottear_coupling)
if(TARGET hottear_macro)
  target_link_libraries(hottear hottear_macro)
endif()
deal_ii_setup_target(hottear)
