# Every example is run by a test that checks its summary.json (the RVE
# scenes need the hottear driver, hence deal.II).
if(HOTTEAR_WITH_DEALII AND HOTTEAR_BUILD_TESTS)
  set(CHECK ${PROJECT_SOURCE_DIR}/tests/coupling/check_summary.cmake)
  set(FILES "grains.csv;vertices.csv;channels.csv;boundary_faces.csv;rve.svg;rve.vtu;summary.json;parameters_used.prm")
  function(hottear_example name expect)
    add_test(NAME example.${name}
      COMMAND ${CMAKE_COMMAND} -DHOTTEAR=$<TARGET_FILE:hottear>
              "-DARGS=rve;${CMAKE_CURRENT_SOURCE_DIR}/${name}.prm" "-DEXPECT=${expect}" "-DFILES=${FILES};${ARGN}"
              -DOUTDIR=${CMAKE_CURRENT_BINARY_DIR}/${name} -P ${CHECK})
    set_tests_properties(example.${name} PROPERTIES LABELS coupling)
  endfunction()
  hottear_example(rve_box_200
    "n_grains=200;boundary=box;euler_characteristic=2;n_vertices_of_4plus_grains=0;solid_fraction=0.92=1e-12")
  hottear_example(rve_periodic_200
    "n_grains=200;boundary=periodic;euler_characteristic=0;n_boundary_faces=0;n_vertices=400;n_channels=600;solid_fraction=0.92=1e-12")
  # 13 rows of nuclei: 7 even rows of 11 and 6 odd rows of 10 = 137.
  hottear_example(rve_hexagonal
    "n_grains=137;boundary=box;euler_characteristic=2;solid_fraction=0.95=1e-12;K_xx_m2=1.387960653605635e-14=1e-8;K_yy_m2=1.387960653605635e-14=1e-8;K_xx_from_boundary_flux_m2=1.387960653605635e-14=1e-8"
    permeability.csv)
  # The reference tension test reaches 4 % strain; stress from this code's first run (regression, 1e-6).
  # Without feeding it locks at 3.4864 % (converged value 3.4860 %, docs/benchmarks.md).
  hottear_example(rve_tension_200
    "n_grains=200;load_case=tension;final_strain=0.04=1e-12;ended_early=OFF;n_steps=92;final_stress_xx_Pa=0.526618975028302=1e-6"
    history.csv closures.csv)
  hottear_example(rve_tension_no_feeding
    "load_case=tension;ended_early=ON;final_strain=0.0348644=1e-4"
    history.csv closures.csv)
  # The cavitation scene: the first pore at 1.656 % strain (this code's first
  # run, regression 1e-3); the RVE then tears open until grains slide past
  # each other (the channel list no longer holds), which ends the load path.
  hottear_example(rve_cavitation
    "load_case=tension;ended_early=ON;strain_first_pore=0.01655997=1e-3;pc_max_Pa=-111326=1e-2"
    history.csv closures.csv pores.csv cavitation_pressure.svg)
endif()

# The casting with the micro solidification path, shortened to 120 s.
if(HOTTEAR_WITH_DEALII AND HOTTEAR_BUILD_TESTS)
  add_test(NAME example.cast_micro_path
    COMMAND ${CMAKE_COMMAND} -DHOTTEAR=$<TARGET_FILE:hottear>
            "-DARGS=cast;${CMAKE_CURRENT_SOURCE_DIR}/cast_micro_path.prm;--set;Time/End time=120"
            "-DEXPECT=\\*\\*\\* Micro path: cooling an RVE of 50 grains at 1 K/s.*table: [0-9]+ rows, liquidus 930.1 K, solidus 821 K.*\\*\\*\\* Output step 2: t = 120 s.*\\*\\*\\* Micro path computed at 1 K/s"
            "-DFILES=path.csv;probes.csv;energy.csv;statistics.csv;parameters_used.prm"
            "-DHEADER=temperature_K,solid_fraction"
            -DOUTDIR=${CMAKE_CURRENT_BINARY_DIR}/cast_micro_path -P ${PROJECT_SOURCE_DIR}/tests/coupling/check_cast.cmake)
  set_tests_properties(example.cast_micro_path PROPERTIES LABELS coupling)
endif()
