hottear_add_gtest(micro_tests micro
  nuclei_test.cc
  tessellation_box_test.cc
  tessellation_periodic_test.cc
  degenerate_test.cc
  solid_state_test.cc
  solidification_test.cc
  output_test.cc
  step_pictures_test.cc
  sparse_solver_test.cc
  channel_element_test.cc
  mechanics_test.cc
  tension_stepping_test.cc
  frame_test.cc
  coalescence_test.cc
  rve_solidification_test.cc
  corner_rounding_test.cc
  engine_reference_test.cc
  step_engine_test.cc
  tension_verdict_test.cc
  tension_measures_test.cc)
target_link_libraries(micro_tests PRIVATE hottear_micro)
target_compile_definitions(micro_tests PRIVATE
  HOTTEAR_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

# Convergence studies of the tension stepping (tens of seconds): "micro;slow".
add_executable(micro_slow_tests tension_convergence_test.cc)
target_link_libraries(micro_slow_tests PRIVATE hottear_micro GTest::gtest_main)
gtest_discover_tests(micro_slow_tests
  PROPERTIES LABELS "micro;slow"
  DISCOVERY_TIMEOUT 60
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# The RVE under a macroscopic load and the RVE component (issue 14).
hottear_add_gtest(micro_rve_tests micro
  macro_load_test.cc
  granular_rve_test.cc)
target_link_libraries(micro_rve_tests PRIVATE hottear_micro)
