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
  # The reference tension test reaches 4 % strain; stress from this code's run (regression, 1e-6),
  # since issue 12 with fluxes relative to the junctions and the films' pressure (was 0.5266 Pa, 92 steps),
  # and the closure bound on the corrected rates (96 steps); since issue 12 item j per the box's
  # height (was per the pulled side's current length, 0.974 H at 4 %: 0.597003729674762 Pa).
  # Without feeding it no longer locks before 4 % (it locked at 3.4864 % with the source's frame):
  # the vertex regions, moving with their grains, exchange liquid with the channels (docs/theory.md).
  hottear_example(rve_tension_200
    "n_grains=200;load_case=tension;final_strain=0.04=1e-12;ended_early=OFF;end_status=completed;n_steps=96;final_stress_xx_Pa=0.581530221952582=1e-6"
    history.csv closures.csv)
  # Per the box's height since issue 12 item j (was 1.09830450933516 per the side's length).
  hottear_example(rve_tension_no_feeding
    "load_case=tension;ended_early=OFF;end_status=completed;final_strain=0.04=1e-12;final_stress_xx_Pa=1.06498568848128=1e-6"
    history.csv closures.csv)
  # The periodic RVE under pure shear, drained, to 1 % (issue 14): regression values of this
  # code's run (1e-6); the tangent's symmetry and sigma' = T D are unit tests (micro_rve_tests).
  hottear_example(rve_macro
    "load_case=macro;macro_status=ok;final_strain=0.01=1e-12;n_macro_steps=10;liquid_supply_m2_s=0;effective_stress_xx_Pa=0.00566603907027431=1e-6;effective_stress_xy_Pa=0.000758580087240876=1e-6;tangent_Pa_s/2/2=1.06203057753652=1e-6;K_xx_m2=4.84018140619134e-14=1e-6;n_steps=10"
    history.csv rve-state.bin)
  # The cavitation scene: the first pore, located, at 1.9288 % strain (1.656 %
  # in the source's frame; 1.943 % unlocated, an overshoot), p_c of the widest
  # film reaching P_0 there; 15 pores follow gradually to 4 % (no runaway).
  hottear_example(rve_cavitation
    "load_case=tension;ended_early=OFF;end_status=completed;strain_first_pore=0.0192877=1e-3;pc_max_Pa=-120000=1e-3"
    history.csv closures.csv pores.csv cavitation_pressure.svg)
endif()

# The sweep examples, shortened (two seeds, small strains, fewer values):
# sweep_summary.json must hold the quantities, in physical ranges.
if(HOTTEAR_WITH_DEALII AND HOTTEAR_BUILD_TESTS)
  function(hottear_sweep_example name args expect)
    add_test(NAME example.${name}
      COMMAND ${CMAKE_COMMAND} -DHOTTEAR=$<TARGET_FILE:hottear>
              "-DARGS=rve;${CMAKE_CURRENT_SOURCE_DIR}/${name}.prm;${args}" "-DEXPECT=${expect}" "-DFILES=${ARGN}"
              "-DCASES=case_000;case_001" -DOUTDIR=${CMAKE_CURRENT_BINARY_DIR}/${name}
              -P ${PROJECT_SOURCE_DIR}/tests/coupling/check_sweep.cmake)
    set_tests_properties(example.${name} PROPERTIES LABELS coupling)
  endfunction()
  # gs 0.92, 0.94, 0.96 x 2 seeds to 0.3 %: the stress grows with gs. Since issue 12 (fluxes
  # relative to the junctions) no feeding stays within the initial ratio's threshold to 0.3 %:
  # no onset (null).
  hottear_sweep_example(rve_tension_sweep
    "--set;Load/Final strain=0.003;--set;Sweep/Seeds=1, 2;--set;Sweep/Report strains=0.001, 0.003"
    "n_cases=6;n_groups=3;groups/0/parameters/solid_fraction=0.92;groups/2/parameters/solid_fraction=0.96;groups/0/n_seeds=2;groups/0/quantities/stress_xx_Pa_at_0.003/n=2;groups/0/quantities/stress_xx_Pa_at_0.003/mean=0.01..10;groups/2/quantities/stress_xx_Pa_at_0.003/mean=0.01..100;groups/0/quantities/stress_xx_no_feeding_Pa_at_0.003/mean=0.01..10;groups/0/quantities/gs_1pct_isolated/n=0..2;departure_measure=initial ratio;groups/0/quantities/onset_strain/mean=null"
    sweep_stress_xx_Pa_at_0.003.svg case_005/history_no_feeding.csv)
  hottear_sweep_example(rve_tension_975
    "--set;Load/Final strain=0.002;--set;Sweep/Seeds=1, 2;--set;Sweep/Report strains=0.002"
    "n_cases=2;n_groups=1;groups/0/parameters/solid_fraction=0.975;groups/0/parameters/feeding=ideal;groups/0/quantities/stress_xx_Pa_at_0.002/n=2;groups/0/quantities/stress_xx_Pa_at_0.002/mean=0.01..1000"
    case_001/history.csv)
  hottear_sweep_example(rve_permeability_sweep
    "--set;Sweep/Solid fractions=0.9, 0.96;--set;Sweep/Seeds=1, 2"
    "n_cases=4;n_groups=2;groups/0/quantities/K_xx_m2/n=2;groups/0/quantities/K_xx_m2/mean=1e-15..1e-12;groups/0/quantities/K_yy_m2/mean=1e-15..1e-12;groups/1/quantities/K_xx_m2/mean=1e-18..1e-13"
    sweep_K_xx_m2.svg case_003/permeability.csv)
  hottear_sweep_example(rve_size_study
    "--set;Sweep/Numbers of grains=100, 200;--set;Sweep/Seeds=1, 2"
    "n_cases=4;n_groups=2;groups/0/parameters/n_grains=100;groups/1/parameters/n_grains=200;groups/1/quantities/K_xx_m2/n=2;groups/1/quantities/K_xx_m2/mean=1e-14..1e-13;groups/1/quantities/K_xx_m2/ci95_half_width=0..1e-13"
    sweep_K_xx_m2.svg)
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
