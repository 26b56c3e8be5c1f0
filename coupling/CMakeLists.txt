# coupling/: the component between the scales and the `hottear` driver.
# Uses deal.II (ParameterHandler scenes; the macro model) and micro/.
add_library(hottear_coupling
  solidification/micro_path.cc
  scene/scene_io.cc
  scene/output_directory.cc
  rve/rve_scene.cc
  rve/tension_steps.cc
  rve/rve_plots.cc
  rve/sweep.cc
  rve/sweep_statistics.cc
  rve/macro_run.cc
  casting/coupling_parameters.cc
  casting/dummy_rve.cc
  casting/rve_factory.cc
  casting/granular_point.cc
  casting/rve_pool.cc
  casting/point_fields.cc
  casting/coupled_laws.cc
  casting/coupled_casting.cc
  casting/coupling_output.cc
  casting/coupling_setup.cc
)
# deal_ii_setup_target uses the plain target_link_libraries signature, so do we.
target_link_libraries(hottear_coupling hottear_micro hottear_macro)
deal_ii_setup_target(hottear_coupling)

add_executable(hottear driver/main.cc driver/rve_command.cc driver/cast_command.cc)
target_link_libraries(hottear hottear_coupling hottear_macro)
deal_ii_setup_target(hottear)
