# micro/: the granular RVE solver. Depends on Eigen, CGAL (and later MUMPS,
# SuiteSparse) only -- never on deal.II.
add_library(hottear_micro
  base/box.cc
  base/binary_io.cc
  microstructure/nuclei.cc
  tessellation/tessellation.cc
  tessellation/box_tessellation.cc
  tessellation/periodic_tessellation.cc
  topology/topology.cc
  solid/solid_state.cc
  solidification/alloy.cc
  solidification/wedge_grid.cc
  solidification/wedge_solidification.cc
  solidification/rve_solidification.cc
  solidification/corner_rounding.cc
  solidification/solidification_state_io.cc
  output/atomic_file.cc
  output/rve_pictures.cc
  output/network_tables.cc
  output/curve_plot.cc
  output/error_bar_plot.cc
  output/step_pictures.cc
  output/step_vtu.cc
  channel/channel_element.cc
  channel/boundary_film.cc
  solver/sparse_solver.cc
  solver/mumps_factorization.cc
  solver/klu_factorization.cc
  solver/umfpack_factorization.cc
  solver/mpi_session.cc
  mechanics/network_system.cc
  mechanics/network_refinement.cc
  mechanics/network_junctions.cc
  mechanics/network_periodic.cc
  mechanics/macro_load.cc
  mechanics/load_cases.cc
  mechanics/tension_stepping.cc
  mechanics/step_engine.cc
  mechanics/step_engine_events.cc
  mechanics/tension_load.cc
  coalescence/coalescence.cc
  rve/granular_rve.cc
)
# The state files name the hottear version that wrote them.
set_source_files_properties(rve/granular_rve.cc PROPERTIES
  COMPILE_DEFINITIONS HOTTEAR_VERSION="${PROJECT_VERSION}")
target_include_directories(hottear_micro PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hottear_micro PUBLIC Eigen3::Eigen CGAL::CGAL)
target_compile_features(hottear_micro PUBLIC cxx_std_17)

# micro/solver: MUMPS, the MPI build only (never libmumps-seq: deal.II's PETSc loads
# libdmumps and both define the same symbols), run on MPI_COMM_SELF; SuiteSparse KLU, UMFPACK.
find_package(MPI REQUIRED COMPONENTS C)
find_path(HOTTEAR_MUMPS_INCLUDE_DIR dmumps_c.h PATH_SUFFIXES mumps)
find_path(HOTTEAR_SUITESPARSE_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse)
foreach(library dmumps mumps_common pord klu umfpack)
  find_library(HOTTEAR_${library}_LIBRARY ${library})
  if(NOT HOTTEAR_${library}_LIBRARY OR NOT HOTTEAR_MUMPS_INCLUDE_DIR OR NOT HOTTEAR_SUITESPARSE_INCLUDE_DIR)
    message(FATAL_ERROR "micro/solver needs lib${library} and its headers (Debian: libmumps-dev, libsuitesparse-dev)")
  endif()
  target_link_libraries(hottear_micro PRIVATE ${HOTTEAR_${library}_LIBRARY})
endforeach()
target_include_directories(hottear_micro PRIVATE ${HOTTEAR_MUMPS_INCLUDE_DIR} ${HOTTEAR_SUITESPARSE_INCLUDE_DIR})
target_link_libraries(hottear_micro PRIVATE MPI::MPI_C)

if(HOTTEAR_BUILD_BENCHMARKS)
  add_executable(bench_tessellation bench/bench_tessellation.cc)
  target_link_libraries(bench_tessellation PRIVATE hottear_micro)
  add_executable(bench_solver bench/bench_solver.cc)
  target_link_libraries(bench_solver PRIVATE hottear_micro)
  add_executable(bench_mechanics bench/bench_mechanics.cc)
  target_link_libraries(bench_mechanics PRIVATE hottear_micro)
  add_executable(bench_solidification bench/bench_solidification.cc)
  target_link_libraries(bench_solidification PRIVATE hottear_micro)
  add_executable(bench_corner_rounding bench/bench_corner_rounding.cc)
  target_link_libraries(bench_corner_rounding PRIVATE hottear_micro)
  add_executable(bench_macro_load bench/bench_macro_load.cc)
  target_link_libraries(bench_macro_load PRIVATE hottear_micro)
  add_executable(study_solidification bench/study_solidification.cc)
  target_link_libraries(study_solidification PRIVATE hottear_micro)
endif()
