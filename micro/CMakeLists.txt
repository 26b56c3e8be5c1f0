# micro/: the granular RVE solver. Depends on Eigen, CGAL (and later MUMPS,
# SuiteSparse) only -- never on deal.II.
add_library(hottear_micro
  base/box.cc
  microstructure/nuclei.cc
  tessellation/tessellation.cc
  tessellation/box_tessellation.cc
  tessellation/periodic_tessellation.cc
  topology/topology.cc
  solid/solid_state.cc
  output/atomic_file.cc
  output/rve_pictures.cc
  output/network_tables.cc
  channel/channel_element.cc
)
target_include_directories(hottear_micro PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hottear_micro PUBLIC Eigen3::Eigen CGAL::CGAL)
target_compile_features(hottear_micro PUBLIC cxx_std_17)

if(HOTTEAR_BUILD_BENCHMARKS)
  add_executable(bench_tessellation bench/bench_tessellation.cc)
  target_link_libraries(bench_tessellation PRIVATE hottear_micro)
endif()
