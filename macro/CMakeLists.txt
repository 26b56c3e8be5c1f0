# hottear_macro: the deal.II casting model (thermal part, issue 6; mechanics,
# feeding and the classical criteria, issue 13).
# deal.II translation units are few on purpose (each takes about a minute):
# explicit instantiation for dim = 2 and 3 lives in the .cc of each class.

add_library(hottear_macro
  material/solidification_path.cc
  material/enthalpy_relation.cc
  material/tabulated_path.cc
  thermal/solver_statistics.cc
  thermal/thermal_parameters.cc
  geometry/casting_geometry.cc
  geometry/casting_domain.cc
  thermal/thermal_state.cc
  thermal/solid_fraction_history.cc
  thermal/arkode_stepper.cc
  thermal/thermal_model.cc
  output/thermal_output.cc
  mechanics/elasto_viscoplastic_law.cc
  mechanics/linear_viscous_law.cc
  mechanics/viscosity_tensor_law.cc
  mechanics/mechanics_parameters.cc
  mechanics/mechanics_constraints.cc
  mechanics/mechanics_model.cc
  feeding/feeding_parameters.cc
  feeding/darcy_feeding.cc
  criteria/csc_tracker.cc
  mechanics/staggered_casting.cc
  output/mechanics_output.cc
  output/checkpoint.cc
)
target_include_directories(hottear_macro PUBLIC ${PROJECT_SOURCE_DIR})
# DEAL_II_SETUP_TARGET adds deal.II's headers privately; users of the library need them too.
target_include_directories(hottear_macro SYSTEM PUBLIC ${DEAL_II_INCLUDE_DIRS})
DEAL_II_SETUP_TARGET(hottear_macro)
# deal.II's imported flags carry its own warning set; keep ours quiet about
# the deprecations inside deal.II's headers.
target_compile_options(hottear_macro PRIVATE -Wno-deprecated-declarations)


if(HOTTEAR_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
