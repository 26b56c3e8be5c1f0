# Driver tests: bad scenes fail with a message naming the entry and the file
# and leave no result behind; good scenes produce the expected network.
set(SCENES ${CMAKE_CURRENT_SOURCE_DIR}/scenes)
set(RUNS ${CMAKE_CURRENT_BINARY_DIR}/runs)

function(hottear_expect_failure name expect)
  add_test(NAME coupling.bad_input.${name}
    COMMAND ${CMAKE_COMMAND} -DHOTTEAR=$<TARGET_FILE:hottear> "-DARGS=${ARGN}"
            "-DEXPECT=${expect}" -DOUTDIR=${RUNS}/${name} -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake)
  set_tests_properties(coupling.bad_input.${name} PROPERTIES LABELS coupling)
endfunction()

function(hottear_expect_summary name files expect)
  add_test(NAME coupling.run.${name}
    COMMAND ${CMAKE_COMMAND} -DHOTTEAR=$<TARGET_FILE:hottear> "-DARGS=${ARGN}"
            "-DEXPECT=${expect}" "-DFILES=${files}" -DOUTDIR=${RUNS}/${name}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_summary.cmake)
  set_tests_properties(coupling.run.${name} PROPERTIES LABELS coupling)
endfunction()

hottear_expect_failure(unknown_entry
  "Line 2 of file .*unknown_entry.prm: No entry with name Number of grain was declared"
  rve ${SCENES}/unknown_entry.prm --output ${RUNS}/unknown_entry)
hottear_expect_failure(unknown_section
  "Line 1 of file .*unknown_section.prm: There is no such subsection to be entered: Microstructur"
  rve ${SCENES}/unknown_section.prm --output ${RUNS}/unknown_section)
hottear_expect_failure(solid_fraction_out_of_range
  "solid_fraction_range.prm: The entry value 1.5 for the entry named Solid fraction does not match"
  rve ${SCENES}/solid_fraction_range.prm --output ${RUNS}/solid_fraction_out_of_range)
hottear_expect_failure(solid_fraction_one
  "Solidification/Solid fraction = 1: it must lie in \\(0, 1\\)"
  rve ${SCENES}/small.prm --set "Solidification/Solid fraction=1" --output ${RUNS}/solid_fraction_one)
hottear_expect_failure(wrong_type
  "wrong_type.prm: The entry value many for the entry named Number of grains does not match"
  rve ${SCENES}/wrong_type.prm --output ${RUNS}/wrong_type)
hottear_expect_failure(zero_grain_size
  "Scene '.*zero_grain_size.prm': Microstructure/Mean grain diameter = 0: it must be a positive length"
  rve ${SCENES}/zero_grain_size.prm --output ${RUNS}/zero_grain_size)
hottear_expect_failure(bad_set
  "--set \"Microstructure/Seed=x\": The string x does not match the given pattern"
  rve ${SCENES}/small.prm --set "Microstructure/Seed=x" --output ${RUNS}/bad_set)
hottear_expect_failure(set_unknown_entry
  "--set \"Microstructure/Grains=5\": .*Grains"
  rve ${SCENES}/small.prm --set "Microstructure/Grains=5" --output ${RUNS}/set_unknown_entry)
hottear_expect_failure(missing_scene
  "Scene file '.*no_such_scene.prm' cannot be opened for reading"
  rve ${SCENES}/no_such_scene.prm --output ${RUNS}/missing_scene)
hottear_expect_failure(missing_nuclei_file
  "Nuclei file '.*missing_nuclei.csv' cannot be opened for reading"
  rve ${SCENES}/missing_nuclei_file.prm --output ${RUNS}/missing_nuclei_file)
hottear_expect_failure(nuclei_file_without_box
  "Microstructure/Nuclei file = nuclei_outside.csv needs Microstructure/Box width and Microstructure/Box height \\(> 0, m\\)"
  rve ${SCENES}/nuclei_without_box.prm --output ${RUNS}/nuclei_file_without_box)
hottear_expect_failure(nucleus_outside_box
  "Nuclei file '.*nuclei_outside.csv': nucleus 2 at \\(0.0002, 0.0005\\) m lies outside the box \\[0, 0.0004\\] x \\[0, 0.0004\\] m"
  rve ${SCENES}/nuclei_outside.prm --output ${RUNS}/nucleus_outside_box)
hottear_expect_failure(nuclei_nan
  "Nuclei file '.*nuclei_nan.csv', line 3, column 1: 'nan' is not a finite number"
  rve ${SCENES}/nuclei_nan.prm --output ${RUNS}/nuclei_nan)
hottear_expect_failure(nuclei_columns
  "Nuclei file '.*nuclei_columns.csv', line 3: expected 2 columns \\(x,y in metres\\), found 1"
  rve ${SCENES}/nuclei_columns.prm --output ${RUNS}/nuclei_columns)
hottear_expect_failure(nuclei_duplicate
  "nuclei 0 and 2 coincide at \\(0.0001, 0.0001\\) m"
  rve ${SCENES}/nuclei_duplicate.prm --output ${RUNS}/nuclei_duplicate)
hottear_expect_failure(periodic_too_few
  "Boundary = periodic: the Delaunay triangulation of these 2 nuclei is not valid in one sheet"
  rve ${SCENES}/periodic_too_few.prm --output ${RUNS}/periodic_too_few)
hottear_expect_failure(periodic_not_square
  "Boundary = periodic needs a square box .*Box width = 0.0004 m, Box height = 0.0003 m"
  rve ${SCENES}/periodic_rectangle.prm --output ${RUNS}/periodic_not_square)
hottear_expect_failure(validate_finds_periodic_too_few
  "Boundary = periodic: the Delaunay triangulation of these 2 nuclei is not valid in one sheet"
  rve ${SCENES}/periodic_too_few.prm --validate --output ${RUNS}/validate_finds_periodic_too_few)
hottear_expect_failure(unwritable_output
  "Output directory = /proc/hottear-test: cannot create the directory"
  rve ${SCENES}/small.prm --output /proc/hottear-test)
hottear_expect_failure(unknown_option
  "unknown option '--frobnicate'"
  rve ${SCENES}/small.prm --frobnicate)
hottear_expect_failure(unknown_command
  "unknown command 'tessellate'"
  tessellate ${SCENES}/small.prm)

# Load/Case = macro (issue 14): bad input names the entry; a run and its continuation.
hottear_expect_failure(macro_tensor_components
  "Scene '.*macro_small.prm': Load/Strain rate tensor = 1e-3, 2e-3: it needs three components D_xx, D_yy, D_xy \\(1/s, separated by commas\\); it has 2."
  rve ${SCENES}/macro_small.prm --set "Load/Strain rate tensor=1e-3, 2e-3" --output ${RUNS}/macro_tensor_components)
hottear_expect_failure(macro_tensor_word
  "Load/Strain rate tensor = 1e-3, x, 0: 'x' is not a number \\(give D_xx, D_yy, D_xy in 1/s, separated by commas\\)."
  rve ${SCENES}/macro_small.prm --set "Load/Strain rate tensor=1e-3, x, 0" --output ${RUNS}/macro_tensor_word)
hottear_expect_failure(macro_box
  "Scene '.*macro_small.prm': Load/Case = macro needs Microstructure/Boundary = periodic: the strain rate tensor acts through the periodic sides, and a box RVE cannot be made periodic"
  rve ${SCENES}/macro_small.prm --set "Microstructure/Boundary=box" --output ${RUNS}/macro_box)
hottear_expect_failure(macro_cavitation
  "Scene '.*macro_small.prm': Load/Cavitation = true is not supported with Load/Case = macro: pore nucleation under a macroscopic load is not implemented"
  rve ${SCENES}/macro_small.prm --set "Load/Cavitation=true" --output ${RUNS}/macro_cavitation)
# A failed RVE is no result (it exited 0 with a summary of zeros).
hottear_expect_failure(macro_rve_failed
  "Load/Case = macro: the RVE failed in macro step 2 \\(t = [0-9.e+-]+ s, \\|D\\| t = 0.001\\): step limit: the step limit was reached"
  rve ${SCENES}/macro_small.prm --set "Time stepping/Maximum steps=1" --output ${RUNS}/macro_rve_failed)
hottear_expect_failure(macro_corrupt_state
  "Load/Initial state = .*corrupt_state.bin: not a HTRVEST1 file \\(wrong magic bytes\\)"
  rve ${SCENES}/macro_small.prm --set "Load/Initial state=corrupt_state.bin" --output ${RUNS}/macro_corrupt_state)
hottear_expect_summary(macro_small "history.csv;rve-state.bin;summary.json"
  "load_case=macro;macro_status=ok;final_strain=0.002=1e-12;n_macro_steps=2"
  rve ${SCENES}/macro_small.prm)

set(NETWORK_FILES "grains.csv;vertices.csv;channels.csv;boundary_faces.csv;rve.svg;rve.vtu;summary.json;parameters_used.prm")
hottear_expect_summary(small_box "${NETWORK_FILES}"
  "n_grains=50;euler_characteristic=2;boundary=box;solid_fraction=0.92=1e-12"
  rve ${SCENES}/small.prm --set "Solidification/Model=uniform")
hottear_expect_summary(small_periodic "${NETWORK_FILES}"
  "n_grains=50;euler_characteristic=0;n_boundary_faces=0;n_vertices=100;n_channels=150;solid_fraction=0.9=1e-12"
  rve ${SCENES}/small.prm --set "Microstructure/Boundary=periodic" --set "Solidification/Solid fraction=0.9"
  --set "Solidification/Model=uniform")
# Cooled RVEs: the solid fraction is located to 1e-6, the path is written.
hottear_expect_summary(small_solidify "summary.json;solidification.csv;parameters_used.prm;clusters_solid_fraction.svg;permeability_solid_fraction.svg"
  "load_case=solidify;solidification_model=back-diffusion;solid_fraction=0.92=2e-6;target_reached=ON"
  rve ${SCENES}/small.prm --set "Load/Case=solidify" --set "Solidification/Record permeability=true")
hottear_expect_summary(small_scheil_permeability "summary.json;solidification.csv;permeability.csv"
  "load_case=permeability;solidification_model=scheil;solid_fraction=0.9=2e-6"
  rve ${SCENES}/small.prm --set "Load/Case=permeability" --set "Solidification/Model=scheil"
  --set "Solidification/Solid fraction=0.9")
hottear_expect_summary(small_cooled_tension "summary.json;solidification.csv;history.csv"
  "load_case=tension;final_strain=0.005=1e-12;ended_early=OFF"
  rve ${SCENES}/small.prm --set "Load/Case=tension" --set "Load/Final strain=0.005")
hottear_expect_summary(small_solidify_during_load "summary.json;solidification.csv;history.csv"
  "load_case=tension;final_strain=0.01=1e-12;ended_early=OFF"
  rve ${SCENES}/small.prm --set "Load/Case=tension" --set "Load/Final strain=0.01"
  --set "Solidification/Solidify during load=true")
hottear_expect_failure(solidify_during_load_uniform
  "Solidification/Solidify during load = true needs a cooling model"
  rve ${SCENES}/small.prm --set "Load/Case=tension" --set "Solidification/Model=uniform"
  --set "Solidification/Solidify during load=true" --output ${RUNS}/solidify_during_load_uniform)
hottear_expect_failure(solidify_uniform
  "Load/Case = solidify needs a cooling model"
  rve ${SCENES}/small.prm --set "Load/Case=solidify" --set "Solidification/Model=uniform" --output ${RUNS}/solidify_uniform)
# Corner rounding: the rounded solid fraction is the target; the pipe radius from the corners.
hottear_expect_summary(small_corner_rounding "summary.json;solidification.csv;permeability.csv"
  "load_case=permeability;solidification_model=scheil;solid_fraction=0.9=2e-6;corner_radius_m=1.224e-8=0.02"
  rve ${SCENES}/small.prm --set "Load/Case=permeability" --set "Solidification/Model=scheil"
  --set "Solidification/Solid fraction=0.9" --set "Solidification/Corner rounding=true"
  --set "Material/Pipe radius=auto")
hottear_expect_failure(pipe_radius_auto_without_rounding
  "Material/Pipe radius = auto takes the pipe radius from the rounded corners: it needs Solidification/Corner rounding = true"
  rve ${SCENES}/small.prm --set "Material/Pipe radius=auto" --output ${RUNS}/pipe_radius_auto_without_rounding)
hottear_expect_failure(bad_pipe_radius
  "Material/Pipe radius = -1e-6: give a radius in m \\(>= 0"
  rve ${SCENES}/small.prm --set "Material/Pipe radius=-1e-6" --output ${RUNS}/bad_pipe_radius)
hottear_expect_failure(corner_rounding_uniform
  "Solidification/Corner rounding = true takes r_c from the undercooling below the liquidus, which needs a cooling model"
  rve ${SCENES}/small.prm --set "Solidification/Corner rounding=true" --set "Solidification/Model=uniform"
  --output ${RUNS}/corner_rounding_uniform)
hottear_expect_failure(heating_rate
  "Solidification/Cooling rate = 2: the RVE must cool \\(a negative rate, K/s\\)"
  rve ${SCENES}/small.prm --set "Solidification/Cooling rate=2" --output ${RUNS}/heating_rate)
hottear_expect_failure(bad_partition_coefficient
  "Solidification/Partition coefficient = 0: it must lie in \\(0, 1\\)"
  rve ${SCENES}/small.prm --set "Solidification/Partition coefficient=0" --output ${RUNS}/bad_partition_coefficient)
add_test(NAME coupling.run.validate_only
  COMMAND ${CMAKE_COMMAND} -DHOTTEAR=$<TARGET_FILE:hottear> -DSUCCESS=ON
          "-DARGS=rve;${SCENES}/small.prm;--validate;--output;${RUNS}/validate_only"
          "-DEXPECT=scene '.*small.prm' is valid \\(50 nuclei, [0-9]+ channels\\)" -DOUTDIR=${RUNS}/validate_only
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake)
set_tests_properties(coupling.run.validate_only PROPERTIES LABELS coupling)
add_test(NAME coupling.run.print_parameters COMMAND hottear rve --print-parameters)
set_tests_properties(coupling.run.print_parameters PROPERTIES LABELS coupling
  PASS_REGULAR_EXPRESSION "Microstructure/Mean grain diameter = 100e-6\n *Mean grain diameter D_av in m")

# Mechanics through the driver: a small tension run and its bad inputs.
hottear_expect_summary(small_tension "summary.json;history.csv;closures.csv;stress_strain.svg;cavitation_pressure.svg;parameters_used.prm"
  "load_case=tension;final_strain=0.01=1e-12;ended_early=OFF;end_status=completed;n_rejected_steps=0;n_saved_steps=0"
  rve ${SCENES}/small.prm --set "Load/Case=tension" --set "Load/Final strain=0.01")
# Step pictures: the first, every 5th and the last step of 14 (0, 5, 10, 14),
# each an SVG, a PNG (when rsvg-convert is there) and two VTU files in steps.pvd.
add_test(NAME coupling.run.small_tension_steps
  COMMAND ${CMAKE_COMMAND} -DHOTTEAR=$<TARGET_FILE:hottear>
          "-DARGS=rve;${SCENES}/small.prm;--set;Load/Case=tension;--set;Load/Final strain=0.01;--set;Output/Save every=5"
          "-DEXPECT=n_steps=12;n_saved_steps=4"
          "-DFILES=steps.pvd;steps/step_000000.svg;steps/step_000005.svg;steps/step_000010.svg;steps/step_000012.svg;steps/grains_000012.vtu;steps/channels_000012.vtu"
          -DPVD=steps.pvd -DPARTS=2 -DOUTDIR=${RUNS}/small_tension_steps -P ${CMAKE_CURRENT_SOURCE_DIR}/check_summary.cmake)
set_tests_properties(coupling.run.small_tension_steps PROPERTIES LABELS coupling)
# Ideal and no feeding on one RVE: both histories, the second run's steps (VTU only).
add_test(NAME coupling.run.small_tension_both_feedings
  COMMAND ${CMAKE_COMMAND} -DHOTTEAR=$<TARGET_FILE:hottear>
          "-DARGS=rve;${SCENES}/small.prm;--set;Load/Case=tension;--set;Load/Final strain=0.005;--set;Load/Feeding=both;--set;Output/Save every=100;--set;Output/Step pictures=vtu"
          "-DEXPECT=final_strain=0.005=1e-12;final_strain_no_feeding=0.005=1e-12;ended_early_no_feeding=OFF;n_saved_steps_no_feeding=2"
          "-DFILES=history.csv;history_no_feeding.csv;closures_no_feeding.csv;stress_strain.svg;cavitation_pressure.svg;steps_no_feeding.pvd"
          -DPVD=steps_no_feeding.pvd -DNSAVED=n_saved_steps_no_feeding -DPARTS=2
          -DOUTDIR=${RUNS}/small_tension_both_feedings -P ${CMAKE_CURRENT_SOURCE_DIR}/check_summary.cmake)
set_tests_properties(coupling.run.small_tension_both_feedings PROPERTIES LABELS coupling)
hottear_expect_failure(save_every_without_tension
  "Output/Save every = 5 saves the steps of a tension test, but Load/Case = none"
  rve ${SCENES}/small.prm --set "Output/Save every=5" --output ${RUNS}/save_every_without_tension)
hottear_expect_failure(save_every_without_pictures
  "Output/Save every = 5 asks for step pictures, but Output/Pictures = false"
  rve ${SCENES}/small.prm --set "Load/Case=tension" --set "Output/Save every=5" --set "Output/Pictures=false"
  --output ${RUNS}/save_every_without_pictures)
hottear_expect_failure(save_every_nothing_to_write
  "Output/Save every = 5 needs at least one of svg, png, vtu in Output/Step pictures"
  rve ${SCENES}/small.prm --set "Load/Case=tension" --set "Output/Save every=5" --set "Output/Step pictures="
  --output ${RUNS}/save_every_nothing_to_write)
hottear_expect_failure(bad_step_pictures
  "--set \"Output/Step pictures=svg, gif\": The string svg, gif does not match the given pattern"
  rve ${SCENES}/small.prm --set "Output/Step pictures=svg, gif" --output ${RUNS}/bad_step_pictures)
hottear_expect_summary(small_tension_adaptive "summary.json;history.csv"
  "load_case=tension;final_strain=0.01=1e-12;ended_early=OFF"
  rve ${SCENES}/small.prm --set "Load/Case=tension" --set "Load/Final strain=0.01"
  --set "Time stepping/Step control=adaptive")
hottear_expect_summary(small_permeability_periodic "summary.json;permeability.csv"
  "load_case=permeability;n_sealed_pockets=0"
  rve ${SCENES}/small.prm --set "Load/Case=permeability" --set "Microstructure/Boundary=periodic")
hottear_expect_failure(tension_periodic
  "Load/Case = tension needs Microstructure/Boundary = box"
  rve ${SCENES}/small.prm --set "Load/Case=tension" --set "Microstructure/Boundary=periodic" --output ${RUNS}/tension_periodic)
hottear_expect_failure(adaptive_needs_heun
  "Time stepping/Step control = adaptive estimates its error with Heun's scheme: set Time stepping/Scheme = heun"
  rve ${SCENES}/small.prm --set "Load/Case=tension" --set "Time stepping/Scheme=euler" --set "Time stepping/Step control=adaptive" --output ${RUNS}/adaptive_needs_heun)
hottear_expect_failure(zero_strain_rate
  "Scene '.*small.prm': Load/Strain rate = 0: it must be positive \\(1/s\\)"
  rve ${SCENES}/small.prm --set "Load/Case=tension" --set "Load/Strain rate=0" --output ${RUNS}/zero_strain_rate)
hottear_expect_failure(bad_feeding
  "--set \"Load/Feeding=sometimes\": The string sometimes does not match the given pattern"
  rve ${SCENES}/small.prm --set "Load/Feeding=sometimes" --output ${RUNS}/bad_feeding)
hottear_expect_failure(zero_viscosity
  "Material/Viscosity = 0: it must be positive \\(Pa s\\)"
  rve ${SCENES}/small.prm --set "Material/Viscosity=0" --output ${RUNS}/zero_viscosity)

# docs/scenes.md is generated from the declared parameters and must match them.
add_test(NAME docs.scenes_up_to_date
  COMMAND bash -c "diff -u ${PROJECT_SOURCE_DIR}/docs/scenes.md <(${PROJECT_SOURCE_DIR}/docs/generate_scenes.sh $<TARGET_FILE:hottear>) && echo 'docs/scenes.md is up to date'")
set_tests_properties(docs.scenes_up_to_date PROPERTIES LABELS coupling)

# Solidification path = micro: the micro path against scheil and lever, energy
# balance with it, bad input (gtest; the macro tests' main initialises MPI).
add_executable(coupling_micro_path_test micro_path_test.cc $<TARGET_OBJECTS:hottear_macro_test_main>)
target_link_libraries(coupling_micro_path_test PRIVATE hottear_coupling hottear_macro GTest::gtest)
target_compile_options(coupling_micro_path_test PRIVATE -Wno-deprecated-declarations)
gtest_discover_tests(coupling_micro_path_test
  PROPERTIES LABELS "coupling"
  DISCOVERY_TIMEOUT 60
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# ... and through `hottear cast`: a message naming the entries, no result files.
hottear_expect_failure(cast_micro_path_step
  "Material/Solidification path = micro: Micro path/Temperature step = 2 K: it must be positive and at most Material/Eutectic interval = 0.5 K"
  cast ${PROJECT_SOURCE_DIR}/examples/cast_micro_path.prm --set "Micro path/Temperature step=2"
  --output ${RUNS}/cast_micro_path_step)
hottear_expect_failure(cast_micro_path_melting_below_liquidus
  "Material/Melting temperature = 900: the micro path needs the melting temperature of the pure solvent above Material/Liquidus temperature = 930.1"
  cast ${PROJECT_SOURCE_DIR}/examples/cast_micro_path.prm --set "Material/Melting temperature=900"
  --output ${RUNS}/cast_micro_path_melting_below_liquidus)
# Mechanics, feeding and criteria entries through `hottear cast` (issue 13).
set(CAST_BAR ${PROJECT_SOURCE_DIR}/examples/cast_constrained_bar.prm)
hottear_expect_failure(cast_mechanics_without_macro_step
  "Scene '.*cast_constrained_bar.prm': Mechanics/Enabled = true needs Time/Macro step > 0"
  cast ${CAST_BAR} --set "Time/Macro step=0" --output ${RUNS}/cast_mechanics_without_macro_step)
hottear_expect_failure(cast_output_interval_not_a_multiple
  "Scene '.*cast_constrained_bar.prm': Time/Output interval = 7 s is not a multiple of Time/Macro step = 5 s"
  cast ${CAST_BAR} --set "Time/Output interval=7" --output ${RUNS}/cast_output_interval_not_a_multiple)
hottear_expect_failure(cast_poisson_ratio
  "Scene '.*cast_constrained_bar.prm': Mechanics/Solid/Poisson ratio = 0.5: it must lie in \\(-1, 0.5\\)"
  cast ${CAST_BAR} --set "Mechanics/Solid/Poisson ratio=0.5" --output ${RUNS}/cast_poisson_ratio)
hottear_expect_failure(cast_negative_modulus
  "Scene '.*cast_constrained_bar.prm': Mechanics/Solid/Young modulus hot = -1: it must be positive \\(Pa\\)"
  cast ${CAST_BAR} --set "Mechanics/Solid/Young modulus hot=-1" --output ${RUNS}/cast_negative_modulus)
hottear_expect_failure(cast_zero_norton_prefactor
  "Scene '.*cast_constrained_bar.prm': Mechanics/Solid/Norton prefactor = 0: it must be positive"
  cast ${CAST_BAR} --set "Mechanics/Solid/Norton prefactor=0" --output ${RUNS}/cast_zero_norton_prefactor)
hottear_expect_failure(cast_coherency_fraction
  "Scene '.*cast_constrained_bar.prm': Mechanics/Mush/Coherency solid fraction = 1: a solid fraction strictly between 0 and 1 is needed"
  cast ${CAST_BAR} --set "Mechanics/Mush/Coherency solid fraction=1" --output ${RUNS}/cast_coherency_fraction)
hottear_expect_failure(cast_brittle_range_order
  "Scene '.*cast_constrained_bar.prm': Criteria/Brittle range lower solid fraction = 0.99 and Criteria/Brittle range upper solid fraction = 0.9: they must satisfy 0 < lower < upper <= 1"
  cast ${CAST_BAR} --set "Criteria/Brittle range lower solid fraction=0.99" --set "Criteria/Brittle range upper solid fraction=0.9" --output ${RUNS}/cast_brittle_range_order)
hottear_expect_failure(cast_rigid_body_modes
  "Scene '.*cast_constrained_bar.prm': Mechanics/Constraints: the metal is free to move as a rigid body \\(translation along x; translation along y; rotation about z\\).*no solve was attempted"
  cast ${CAST_BAR} --set "Mechanics/Constraints/Mould contact=free" --output ${RUNS}/cast_rigid_body_modes)
hottear_expect_failure(cast_feeder_boundary_id
  "Scene '.*cast_constrained_bar.prm': Feeding/Feeder boundary id = 7: no face of the metal's boundary has this id"
  cast ${CAST_BAR} --set "Feeding/Feeder boundary id=7" --output ${RUNS}/cast_feeder_boundary_id)
# The constrained casting runs to 120 s and writes the mechanics' probe columns.
add_test(NAME coupling.run.cast_constrained_bar
  COMMAND bash -c "rm -rf ${RUNS}/cast_constrained_bar && $<TARGET_FILE:hottear> cast ${CAST_BAR} --set 'Time/End time=120' --set 'Output/Write fields=false' --output ${RUNS}/cast_constrained_bar && head -1 ${RUNS}/cast_constrained_bar/probes.csv | grep -q 'probe0_strain_rate_xx_per_s,probe0_strain_rate_yy_per_s,probe0_strain_rate_xy_per_s,probe0_liquid_pressure_Pa' && echo 'probe columns present'")
set_tests_properties(coupling.run.cast_constrained_bar PROPERTIES LABELS coupling PASS_REGULAR_EXPRESSION "probe columns present")
# The micro path on 2 ranks: each rank computes the same table.
if(HOTTEAR_MPIEXEC)
  add_test(NAME coupling.run.cast_micro_path_two_ranks
    COMMAND ${CMAKE_COMMAND} -DHOTTEAR=${HOTTEAR_MPIEXEC}
            "-DARGS=--allow-run-as-root;--oversubscribe;-np;2;$<TARGET_FILE:hottear>;cast;${PROJECT_SOURCE_DIR}/examples/cast_micro_path.prm;--set;Time/End time=60;--set;Output/Write fields=false"
            "-DEXPECT=table: 437 rows.*2 rank\\(s\\).*\\*\\*\\* Output step 1: t = 60 s"
            "-DFILES=path.csv;probes.csv;energy.csv" "-DHEADER=temperature_K,solid_fraction"
            -DOUTDIR=${RUNS}/cast_micro_path_two_ranks -P ${CMAKE_CURRENT_SOURCE_DIR}/check_cast.cmake)
  set_tests_properties(coupling.run.cast_micro_path_two_ranks PROPERTIES LABELS "coupling;mpi" TIMEOUT 300)
endif()

# The cavitation scene with saved steps: the screen line counts the pores,
# pores.csv lists them, the last saved step is drawn. (Before the nucleation
# was located and the fluxes taken relative to the junctions: 12 pores within
# 1e-5 strain of the first at 0.0165, a runaway of the step's overshoot, then
# a neighbour change at step 65.)
add_test(NAME coupling.run.cavitation_steps
  COMMAND ${CMAKE_COMMAND} -DHOTTEAR=$<TARGET_FILE:hottear>
          "-DARGS=rve;${PROJECT_SOURCE_DIR}/examples/rve_cavitation.prm;--set;Output/Save every=30;--set;Output/Step pictures=svg"
          "-DEXPECT=15 pores \\(first at strain 0.01928.*saved 6 steps"
          "-DFILES=pores.csv;history.csv;steps/step_000122.svg;summary.json"
          "-DHEADER=channel,grain_a,grain_b,strain,pore_pressure_Pa"
          -DOUTDIR=${RUNS}/cavitation_steps -P ${CMAKE_CURRENT_SOURCE_DIR}/check_cast.cmake)
set_tests_properties(coupling.run.cavitation_steps PROPERTIES LABELS coupling)
# Sweeps (subsection Sweep): the cartesian product of cases on threads,
# sweep_cases.csv and mean / 95 % CI over seeds in sweep_summary.csv/.json.
function(hottear_expect_sweep name files cases expect)
  add_test(NAME coupling.sweep.${name}
    COMMAND ${CMAKE_COMMAND} -DHOTTEAR=$<TARGET_FILE:hottear> "-DARGS=${ARGN}"
            "-DEXPECT=${expect}" "-DFILES=${files}" "-DCASES=${cases}" -DOUTDIR=${RUNS}/sweep_${name}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_sweep.cmake)
  set_tests_properties(coupling.sweep.${name} PROPERTIES LABELS coupling)
endfunction()
# 2 solid fractions x 3 seeds, both feedings: 2 groups of 3 seeds; the
# stresses (Pa) and the onset strain within the 0.5 % pulled.
hottear_expect_sweep(tension_both
  "sweep_stress_xx_Pa_at_0.004.svg;sweep_onset_strain.svg;case_000/history_no_feeding.csv"
  "case_000;case_001;case_002;case_003;case_004;case_005"
  "n_cases=6;n_groups=2;groups/0/parameters/solid_fraction=0.92;groups/1/parameters/solid_fraction=0.94;groups/0/n_seeds=3;groups/0/quantities/stress_xx_Pa_at_0.004/n=3;groups/0/quantities/stress_xx_Pa_at_0.004/mean=0.01..1;groups/0/quantities/stress_xx_Pa_at_0.004/ci95_half_width=0..1;groups/0/quantities/stress_xx_no_feeding_Pa_at_0.004/mean=0.01..1;groups/0/quantities/onset_strain/mean=0..0.005;departure_measure=relative"
  rve ${SCENES}/sweep_small.prm)
# One seed: no confidence interval (null), the mean is the case's value.
hottear_expect_sweep(one_seed "" "case_000;case_001"
  "n_cases=2;groups/0/n_seeds=1;groups/0/quantities/K_xx_m2/n=1;groups/0/quantities/K_xx_m2/mean=1e-15..1e-12;groups/0/quantities/K_xx_m2/ci95_half_width=null;groups/0/quantities/K_xx_m2/ci95=null;groups/1/quantities/K_yy_m2/mean=1e-15..1e-12"
  rve ${SCENES}/small.prm --set "Load/Case=permeability" --set "Solidification/Model=uniform"
  --set "Sweep/Strain rates=" --set "Sweep/Pressures=0, 1000")
# A cooled RVE reports gs_1pct_isolated; the cases are the same on 1 and 2 threads.
hottear_expect_sweep(cooled_permeability "sweep_K_xx_m2.svg;case_003/solidification.csv" "case_000;case_003"
  "n_cases=4;groups/1/parameters/solid_fraction=0.96;groups/1/quantities/K_xx_m2/mean=1e-17..1e-13;groups/0/quantities/gs_1pct_isolated/n=0..2"
  rve ${SCENES}/small.prm --set "Load/Case=permeability" --set "Sweep/Solid fractions=0.9, 0.96"
  --set "Sweep/Seeds=1, 2" --set "Sweep/Threads=2")
add_test(NAME coupling.sweep.threads_agree
  COMMAND bash -c "set -e; for t in 1 2; do $<TARGET_FILE:hottear> rve ${SCENES}/sweep_small.prm --set 'Sweep/Threads='$t --set 'Solver/Backend=klu' --output ${RUNS}/sweep_threads_$t > /dev/null; cut -d, -f1-9,11- ${RUNS}/sweep_threads_$t/sweep_cases.csv > ${RUNS}/sweep_threads_$t.csv; done; diff ${RUNS}/sweep_threads_1.csv ${RUNS}/sweep_threads_2.csv && echo 'same results on 1 and 2 threads'")
set_tests_properties(coupling.sweep.threads_agree PROPERTIES LABELS coupling)
add_test(NAME coupling.sweep.validate
  COMMAND ${CMAKE_COMMAND} -DHOTTEAR=$<TARGET_FILE:hottear> -DSUCCESS=ON
          "-DARGS=rve;${SCENES}/sweep_small.prm;--validate;--output;${RUNS}/sweep_validate"
          "-DEXPECT=scene '.*sweep_small.prm' is valid \\(a sweep of 6 cases\\)" -DOUTDIR=${RUNS}/sweep_validate
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake)
set_tests_properties(coupling.sweep.validate PROPERTIES LABELS coupling)
# Bad sweep entries: a message naming the entry and the scene, no files.
hottear_expect_failure(sweep_solid_fraction_pattern
  "Line 5 of file .*sweep_bad_solid_fraction.prm: The entry value 0.92, 1.5 for the entry named Solid fractions does not match the given pattern"
  rve ${SCENES}/sweep_bad_solid_fraction.prm --output ${RUNS}/sweep_solid_fraction_pattern)
hottear_expect_failure(sweep_solid_fraction_one
  "Scene '.*small.prm': Sweep/Solid fractions = 1: each solid fraction must lie in \\(0, 1\\)"
  rve ${SCENES}/small.prm --set "Sweep/Solid fractions=0.9, 1" --output ${RUNS}/sweep_solid_fraction_one)
hottear_expect_failure(sweep_empty_value
  "Line 5 of file .*sweep_empty_value.prm: The entry value 1, , 3 for the entry named Seeds does not match the given pattern"
  rve ${SCENES}/sweep_empty_value.prm --output ${RUNS}/sweep_empty_value)
hottear_expect_failure(sweep_duplicate
  "Sweep/Solid fractions lists 0.9 twice: each value runs once \\(use Sweep/Seeds for repetitions\\)"
  rve ${SCENES}/small.prm --set "Sweep/Solid fractions=0.9, 0.9" --output ${RUNS}/sweep_duplicate)
hottear_expect_failure(sweep_zero_grains
  "--set \"Sweep/Numbers of grains=0, 10\": The string 0, 10 does not match the given pattern"
  rve ${SCENES}/small.prm --set "Sweep/Numbers of grains=0, 10" --output ${RUNS}/sweep_zero_grains)
hottear_expect_failure(sweep_negative_strain_rate
  "--set \"Sweep/Strain rates=4e-3, -1e-3\": The string 4e-3, -1e-3 does not match the given pattern"
  rve ${SCENES}/small.prm --set "Load/Case=tension" --set "Sweep/Strain rates=4e-3, -1e-3" --output ${RUNS}/sweep_negative_strain_rate)
hottear_expect_failure(sweep_zero_strain_rate
  "Scene '.*small.prm': Sweep/Strain rates = 0: each strain rate must be positive \\(1/s\\)"
  rve ${SCENES}/small.prm --set "Load/Case=tension" --set "Sweep/Strain rates=0" --output ${RUNS}/sweep_zero_strain_rate)
hottear_expect_failure(sweep_bad_feeding
  "--set \"Sweep/Feeding modes=ideal, sometimes\": The string ideal, sometimes does not match the given pattern"
  rve ${SCENES}/small.prm --set "Sweep/Feeding modes=ideal, sometimes" --output ${RUNS}/sweep_bad_feeding)
hottear_expect_failure(sweep_case_check
  "Sweep case_000 \\(Feeding = ideal\\): Scene '.*small.prm': Load/Case = tension needs Microstructure/Boundary = box"
  rve ${SCENES}/small.prm --set "Load/Case=tension" --set "Microstructure/Boundary=periodic"
  --set "Sweep/Feeding modes=ideal, none" --output ${RUNS}/sweep_case_check)
hottear_expect_failure(sweep_report_strain
  "Sweep/Report strains = 0: each strain must be positive"
  rve ${SCENES}/small.prm --set "Sweep/Seeds=1, 2" --set "Sweep/Report strains=0" --output ${RUNS}/sweep_report_strain)
# The sweep statistics (no MPI, no deal.II objects).
add_executable(coupling_sweep_statistics_test sweep_statistics_test.cc)
target_link_libraries(coupling_sweep_statistics_test PRIVATE hottear_coupling GTest::gtest_main)
gtest_discover_tests(coupling_sweep_statistics_test
  PROPERTIES LABELS "coupling"
  DISCOVERY_TIMEOUT 60
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# Issue 12 item 5: solidifying during the load, the stock 0.975 example runs
# to its end (it locks at 1.45 % strain) instead of stopping at step 12 with
# "vertex 286 has no liquid conductance" (the boundary films and liquid
# vertices now follow the solid).
hottear_expect_sweep(solidify_during_load "" "case_000"
  "n_cases=1;groups/0/quantities/stress_xx_Pa_at_0.01/n=1"
  rve ${PROJECT_SOURCE_DIR}/examples/rve_tension_975.prm --set "Solidification/Solidify during load=true" --set "Sweep/Seeds=1")
# With cavitation the cases' strain_first_pore gets its mean and CI over seeds.
hottear_expect_sweep(cavitation_first_pore "" "case_000;case_001"
  "n_cases=2;groups/0/n_seeds=2;groups/0/quantities/strain_first_pore/n=2;groups/0/quantities/strain_first_pore/mean=0.005..0.04;groups/0/quantities/strain_first_pore/ci95_half_width=0..0.1"
  rve ${PROJECT_SOURCE_DIR}/examples/rve_cavitation.prm --set "Sweep/Seeds=1, 2" --set "Output/Save every=0")

# The tension scenes through the stepping engine, bit-identical to stored
# references (history, events, summary without timings; references/README.md).
set(EXAMPLES ${PROJECT_SOURCE_DIR}/examples)
if(NOT DEFINED HOTTEAR_UPDATE_REFERENCES)
  set(HOTTEAR_UPDATE_REFERENCES OFF)
endif()
function(hottear_reference name files)
  add_test(NAME coupling.reference.${name}
    COMMAND ${CMAKE_COMMAND} -DHOTTEAR=$<TARGET_FILE:hottear> "-DARGS=${ARGN}" "-DFILES=${files}"
            -DREFDIR=${CMAKE_CURRENT_SOURCE_DIR}/references/${name} -DOUTDIR=${RUNS}/reference_${name}
            -DUPDATE=${HOTTEAR_UPDATE_REFERENCES} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_reference.cmake)
  set_tests_properties(coupling.reference.${name} PROPERTIES LABELS coupling)
endfunction()
hottear_reference(rve_tension_200 "history.csv;closures.csv;summary.json"
  rve ${EXAMPLES}/rve_tension_200.prm)
hottear_reference(rve_tension_no_feeding "history.csv;closures.csv;summary.json"
  rve ${EXAMPLES}/rve_tension_no_feeding.prm)
hottear_reference(rve_cavitation "history.csv;closures.csv;pores.csv;summary.json"
  rve ${EXAMPLES}/rve_cavitation.prm)
hottear_reference(rve_tension_975 "case_000/history.csv;case_000/closures.csv;case_000/summary.json;sweep_summary.json"
  rve ${EXAMPLES}/rve_tension_975.prm --set "Sweep/Seeds=1")
set(sweep_files sweep_summary.json)
foreach(c 000 001 002)
  list(APPEND sweep_files case_${c}/history.csv case_${c}/history_no_feeding.csv case_${c}/closures.csv
       case_${c}/closures_no_feeding.csv case_${c}/summary.json)
endforeach()
hottear_reference(rve_tension_sweep "${sweep_files}"
  rve ${EXAMPLES}/rve_tension_sweep.prm --set "Sweep/Seeds=1")
# The coupled run (issue 15): the dummy RVE and the RVE pool, on 1 rank and on 2.
add_executable(coupling_rve_pool_test rve_pool_test.cc)
target_link_libraries(coupling_rve_pool_test hottear_coupling GTest::gtest)
deal_ii_setup_target(coupling_rve_pool_test)
gtest_discover_tests(coupling_rve_pool_test
  PROPERTIES LABELS "coupling"
  DISCOVERY_TIMEOUT 60
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
if(HOTTEAR_MPIEXEC)
  add_test(NAME coupling.rve_pool_two_ranks
    COMMAND ${HOTTEAR_MPIEXEC} --allow-run-as-root --oversubscribe -np 2 $<TARGET_FILE:coupling_rve_pool_test>)
  set_tests_properties(coupling.rve_pool_two_ranks PROPERTIES LABELS "coupling;mpi" TIMEOUT 120)
endif()
# The coupled casting through `hottear cast` (issue 15, docs/coupling.md):
# the dummy RVE through selection, one-way, two-way, failures and restart.
set(CASTING ${PROJECT_SOURCE_DIR}/examples/casting/casting.prm)
set(CASTING_TWO_WAY ${PROJECT_SOURCE_DIR}/examples/casting/casting_two_way.prm)
set(COMPARE "python3 ${CMAKE_CURRENT_SOURCE_DIR}/compare_csv.py")
set(SHORT --set "Time/End time=120" --set "Output/Write fields=false")
set(SHORT_SH "--set 'Time/End time=120' --set 'Output/Write fields=false'")
hottear_expect_failure(coupling_unknown_mode
  "Scene '.*casting.prm': Coupling/Mode = both: unknown mode \\(none, one-way or two-way\\)"
  cast ${CASTING} --set "Coupling/Mode=both" --output ${RUNS}/coupling_unknown_mode)
hottear_expect_failure(coupling_point_outside
  "Scene '.*casting.prm': Coupling/Points: point 0 at \\(0.05, 0.035\\) m is not in the metal of the casting \\(outside the domain or in the mould\\)"
  cast ${CASTING} --set "Coupling/Points=0.05,0.035" --output ${RUNS}/coupling_point_outside)
hottear_expect_failure(coupling_window_order
  "Scene '.*casting.prm': Coupling/Window lower solid fraction = 0.98 and Coupling/Window upper solid fraction = 0.85: the window must satisfy 0 <= lower < upper <= 1"
  cast ${CASTING} --set "Coupling/Window lower solid fraction=0.98" --set "Coupling/Window upper solid fraction=0.85" --output ${RUNS}/coupling_window_order)
hottear_expect_failure(coupling_granular_without_scene
  "Coupling/RVE = granular needs Coupling/Granular/RVE scene"
  cast ${CASTING} --set "Coupling/RVE=granular" --output ${RUNS}/coupling_granular_without_scene)
hottear_expect_failure(coupling_granular_missing_scene
  "Coupling/Granular/RVE scene = .*no_such_rve.prm: Scene file '.*no_such_rve.prm' cannot be opened for reading"
  cast ${CASTING} --set "Coupling/RVE=granular" --set "Coupling/Granular/RVE scene=${RUNS}/no_such_rve.prm" --output ${RUNS}/coupling_granular_missing_scene)
hottear_expect_failure(coupling_granular_bad_scene
  "Coupling/Granular/RVE scene = .*unknown_entry.prm: Line 2 of file .*unknown_entry.prm: No entry with name Number of grain was declared"
  cast ${CASTING} --set "Coupling/RVE=granular" --set "Coupling/Granular/RVE scene=${SCENES}/unknown_entry.prm" --output ${RUNS}/coupling_granular_bad_scene)
hottear_expect_failure(coupling_granular_reuse
  "Coupling/Reuse threshold = 0.05 with Coupling/RVE = granular: a point cannot take another point's granular state"
  cast ${CASTING} --set "Coupling/RVE=granular" --set "Coupling/Granular/RVE scene=${PROJECT_SOURCE_DIR}/examples/casting/granular_rve.prm" --set "Coupling/Reuse threshold=0.05" --output ${RUNS}/coupling_granular_reuse)
hottear_expect_failure(coupling_bad_failure_entry
  "Coupling/Dummy/Failure: '3:x' is not POINT:TIME:KIND"
  cast ${CASTING} --set "Coupling/Dummy/Failure=3:x" --output ${RUNS}/coupling_bad_failure_entry)
hottear_expect_failure(coupling_without_mechanics
  "Coupling/Mode = one-way needs Mechanics/Enabled = true"
  cast ${CASTING} --set "Mechanics/Enabled=false" --set "Feeding/Enabled=false" --output ${RUNS}/coupling_without_mechanics)
hottear_expect_failure(coupling_zero_reference_rate
  "Scene '.*casting.prm': Coupling/Dummy/Reference rate = 0 with Coupling/Dummy/Rate exponent = 0.8: the reference rate must be positive when the exponent is not 1"
  cast ${CASTING} --set "Coupling/Dummy/Reference rate=0" --set "Coupling/Dummy/Rate exponent=0.8" --output ${RUNS}/coupling_zero_reference_rate)
hottear_expect_failure(coupling_resume_missing
  "hottear cast --resume .*no_such_run: no checkpoint in .*no_such_run/checkpoint"
  cast ${CASTING} --resume ${RUNS}/no_such_run)
# More than Maximum failed fraction of the points failed: the run stops, no result files.
add_test(NAME coupling.bad_input.coupling_too_many_failed
  COMMAND bash -c "R=${RUNS}/coupling_too_many_failed; rm -rf $R; \
! $<TARGET_FILE:hottear> cast ${CASTING} ${SHORT_SH} --set 'Coupling/Dummy/Failure=3:100:persistent; 5:100:persistent' --set 'Coupling/Maximum failed fraction=0.05' --output $R > /dev/null 2> $R.err; \
cat $R.err; test -z \"$(ls -A $R 2> /dev/null)\" && echo 'no result files'")
set_tests_properties(coupling.bad_input.coupling_too_many_failed PROPERTIES LABELS coupling
  PASS_REGULAR_EXPRESSION "Coupling: 2 of 20 points failed, more than Coupling/Maximum failed fraction = 0.05; the run stops at t = .* point 3: injected failure.*no result files")
set(COUPLING_FILES "points.csv;events.csv;risk.pvd;risk-00012.vtu;probes.csv;summary.json")
# One-way: the symmetric bar's mirror points tear at the same step (points 1
# and 14 at 45 s, 3 and 12 at 65 s); the first tear is the critical point.
hottear_expect_summary(casting_one_way "${COUPLING_FILES}"
  "mode=one-way;n_points=20;n_macro_steps=24;n_rve_steps=480;n_torn_points=9;n_cuts=0;n_failed_points=0;critical_point_id=1;critical_point_time_s=45;critical_point_status=torn"
  cast ${CASTING} ${SHORT})
# Failures: one fallback each (docs/coupling.md, "Failures").
hottear_expect_summary(coupling_failure_retry "events.csv"
  "n_cuts=0;n_failed_points=0;n_events=10;n_rve_steps=483"
  cast ${CASTING} ${SHORT} --set "Coupling/Dummy/Failure=3:100:retry")
hottear_expect_summary(coupling_failure_cut "events.csv"
  "n_cuts=1;n_failed_points=0;n_events=8;n_macro_steps=25"
  cast ${CASTING} ${SHORT} --set "Coupling/Dummy/Failure=3:100:cut")
hottear_expect_summary(coupling_failure_interpolated "events.csv"
  "n_cuts=3;n_failed_points=1;n_events=11"
  cast ${CASTING} ${SHORT} --set "Coupling/Dummy/Failure=3:100:persistent")
add_test(NAME coupling.run.coupling_failure_interpolated_rows
  COMMAND bash -c "test $(grep -c ',3,0.021,.*,interpolated$' ${RUNS}/coupling_failure_interpolated/points.csv) = 3 && grep -q 'still failing after 3 cuts: output interpolated' ${RUNS}/coupling_failure_interpolated/events.csv && echo 'point 3 interpolated from 100 s'")
set_tests_properties(coupling.run.coupling_failure_interpolated_rows PROPERTIES LABELS coupling
  DEPENDS coupling.run.coupling_failure_interpolated PASS_REGULAR_EXPRESSION "point 3 interpolated")
# Interpolation gives the step's response only: point 3 (torn at 65 s) stays
# torn with its own pore fraction after its failure at 100 s.
add_test(NAME coupling.run.coupling_failure_keeps_tear
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_tear_history.py ${RUNS}/coupling_failure_interpolated)
set_tests_properties(coupling.run.coupling_failure_keeps_tear PROPERTIES LABELS coupling
  DEPENDS coupling.run.coupling_failure_interpolated PASS_REGULAR_EXPRESSION "torn points keep their history")
# Automatic selection: the cap keeps the points with the highest brittle-range strain.
hottear_expect_summary(coupling_automatic_selection "points.csv"
  "selection=automatic;n_points=8"
  cast ${CASTING} ${SHORT} --set "Coupling/Selection=automatic" --set "Coupling/Maximum points=8")
# Two-way with a dummy equal to the macro law (window below the coherency
# fraction, where the macro mushy law is the linear viscous one)
# reproduces the uncoupled run; a stiffer dummy does not.
set(REPRODUCE "--set 'Mechanics/Mush/Coherency solid fraction=0.95' --set 'Coupling/Window upper solid fraction=0.9' --set 'Time/End time=100' --set 'Output/Write fields=false'")
add_test(NAME coupling.run.two_way_reproduces_uncoupled
  COMMAND bash -c "set -e; H=$<TARGET_FILE:hottear>; R=${RUNS}/two_way_reproduces; rm -rf $R; \
$H cast ${CASTING_TWO_WAY} ${REPRODUCE} --set Coupling/Mode=none --output $R/none > /dev/null; \
$H cast ${CASTING_TWO_WAY} ${REPRODUCE} --set 'Coupling/Dummy/Viscosity factor=1' --set 'Coupling/Dummy/Rate exponent=1' --output $R/same > /dev/null; \
$H cast ${CASTING_TWO_WAY} ${REPRODUCE} --set 'Coupling/Dummy/Rate exponent=1' --output $R/stiffer > /dev/null; \
grep -q '\"two_way_law_uses\": [1-9]' $R/same/summary.json; grep -q '\"two_way_permeability_uses\": [1-9]' $R/same/summary.json; \
${COMPARE} $R/none/probes.csv $R/same/probes.csv 1e-12; ! ${COMPARE} $R/none/probes.csv $R/stiffer/probes.csv 1e-3 strain_rate; echo 'two-way with the macro law = uncoupled'")
set_tests_properties(coupling.run.two_way_reproduces_uncoupled PROPERTIES LABELS coupling
  PASS_REGULAR_EXPRESSION "two-way with the macro law = uncoupled")
# The two-way example: staggered iterations converge (at most Two-way iterations).
hottear_expect_summary(casting_two_way "points.csv;events.csv;risk.pvd;risk-00010.vtu;summary.json"
  "mode=two-way;n_points=12;n_macro_steps=20;n_failed_points=0;critical_point_status=torn"
  cast ${CASTING_TWO_WAY} --set "Time/End time=100" --set "Output/Write fields=false")
# Restart: a run to 80 s with checkpoints, resumed to 120 s, equals the
# uninterrupted run byte for byte; resuming with another mode is refused.
add_test(NAME coupling.run.coupling_restart_bitwise
  COMMAND bash -c "set -e; H=$<TARGET_FILE:hottear>; R=${RUNS}/coupling_restart; rm -rf $R; \
$H cast ${CASTING} ${SHORT_SH} --output $R/full > /dev/null; \
$H cast ${CASTING} --set 'Time/End time=80' --set 'Output/Write fields=false' --set 'Checkpoint/Interval=40' --output $R/part > /dev/null; \
$H cast ${CASTING} ${SHORT_SH} --resume $R/part > $R/resume.log; grep -q 'Resumed from .* at t = 80 s' $R/resume.log; \
for f in points.csv events.csv probes.csv energy.csv risk.pvd risk-00012.vtu; do cmp $R/full/$f $R/part/$f; done; \
diff <(grep -v wall $R/full/summary.json) <(grep -v wall $R/part/summary.json); \
$H cast ${CASTING} ${SHORT_SH} --set Coupling/Threads=2 --resume $R/part > /dev/null; \
! $H cast ${CASTING} ${SHORT_SH} --set Coupling/Mode=two-way --resume $R/part 2> $R/incompatible.err; \
grep -q 'it was written with Coupling/Mode = one-way, this run has Coupling/Mode = two-way' $R/incompatible.err; \
! $H cast ${CASTING} ${SHORT_SH} --set 'Coupling/Dummy/Tear pore fraction=0.5' --resume $R/part 2> $R/incompatible2.err; \
grep -q 'it was written with Coupling/Dummy/Tear pore fraction = 0.01, this run has Coupling/Dummy/Tear pore fraction = 0.5: resume with the same setting' $R/incompatible2.err; \
! $H cast ${CASTING} ${SHORT_SH} --set 'Mechanics/Mush/Liquid shear viscosity=1e5' --resume $R/part 2> $R/incompatible3.err; \
grep -q 'it was written with Mechanics/Mush/Liquid shear viscosity = 1000, this run has Mechanics/Mush/Liquid shear viscosity = 1e5' $R/incompatible3.err; \
for f in points.csv events.csv probes.csv energy.csv; do cmp $R/full/$f $R/part/$f; done; \
echo 'resumed run = uninterrupted run'")
set_tests_properties(coupling.run.coupling_restart_bitwise PROPERTIES LABELS coupling
  PASS_REGULAR_EXPRESSION "resumed run = uninterrupted run")
# (the refused resumes leave the earlier run's files as they were).
# Two-way restart: the exchange and its use counts continue (summary.json's
# two_way_law_uses / two_way_permeability_uses included).
set(TWO_WAY_SH "--set 'Time/End time=60' --set 'Output/Write fields=false'")
add_test(NAME coupling.run.two_way_restart_bitwise
  COMMAND bash -c "set -e; H=$<TARGET_FILE:hottear>; R=${RUNS}/two_way_restart; rm -rf $R; \
$H cast ${CASTING_TWO_WAY} ${TWO_WAY_SH} --output $R/full > /dev/null; \
$H cast ${CASTING_TWO_WAY} --set 'Time/End time=30' --set 'Output/Write fields=false' --set 'Checkpoint/Interval=30' --output $R/part > /dev/null; \
$H cast ${CASTING_TWO_WAY} ${TWO_WAY_SH} --resume $R/part > $R/resume.log; grep -q 'Resumed from .* at t = 30 s' $R/resume.log; \
for f in points.csv events.csv probes.csv energy.csv; do cmp $R/full/$f $R/part/$f; done; \
grep -q '\"two_way_law_uses\": [1-9]' $R/full/summary.json; \
diff <(grep -v wall $R/full/summary.json) <(grep -v wall $R/part/summary.json); \
echo 'two-way resumed run = uninterrupted run'")
set_tests_properties(coupling.run.two_way_restart_bitwise PROPERTIES LABELS coupling
  PASS_REGULAR_EXPRESSION "two-way resumed run = uninterrupted run")
# Threads: the same points.csv, bit for bit, on 1 and 3 threads.
add_test(NAME coupling.run.coupling_threads_bitwise
  COMMAND bash -c "set -e; H=$<TARGET_FILE:hottear>; R=${RUNS}/coupling_threads; rm -rf $R; \
for t in 1 3; do $H cast ${CASTING} ${SHORT_SH} --set Coupling/Threads=$t --output $R/$t > /dev/null; done; \
cmp $R/1/points.csv $R/3/points.csv; cmp $R/1/events.csv $R/3/events.csv; echo 'same on 1 and 3 threads'")
set_tests_properties(coupling.run.coupling_threads_bitwise PROPERTIES LABELS coupling
  PASS_REGULAR_EXPRESSION "same on 1 and 3 threads")
# Reuse of work: with Reuse threshold = 0.05 (inputs within 5 %, docs/coupling.md)
# the normal stresses, permeabilities, margins and pore fractions agree with
# every point solving within 5 % of each column's largest value (the small
# shear stress does not: docs/coupling.md, "Reuse").
add_test(NAME coupling.run.coupling_reuse_within_threshold
  COMMAND bash -c "set -e -o pipefail; H=$<TARGET_FILE:hottear>; R=${RUNS}/coupling_reuse; rm -rf $R; \
$H cast ${CASTING} ${SHORT_SH} --output $R/off > /dev/null; \
$H cast ${CASTING} ${SHORT_SH} --set 'Coupling/Reuse threshold=0.05' --output $R/on > /dev/null; \
grep -q '\"n_reused_solves\": [1-9]' $R/on/summary.json; \
${COMPARE} $R/off/points.csv $R/on/points.csv 0.05 'stress_xx|stress_yy|K_|margin|pore'; echo 'reuse within the threshold'")
set_tests_properties(coupling.run.coupling_reuse_within_threshold PROPERTIES LABELS coupling
  PASS_REGULAR_EXPRESSION "reuse within the threshold")
if(HOTTEAR_MPIEXEC)
  # 1 rank against 2: the points' results differ no more than the macro
  # model's own inputs at the points (T, D, P) do between the rank counts.
  # 60 s of casting (every point loaded, none torn yet) keeps this fast test
  # short: the 2-rank run is the slow half on the 2 shared CI cores.
  set(MPI_SH "--set 'Time/End time=60' --set 'Output/Write fields=false'")
  add_test(NAME coupling.run.coupling_two_ranks
    COMMAND bash -c "set -e; H=$<TARGET_FILE:hottear>; R=${RUNS}/coupling_two_ranks; rm -rf $R; \
$H cast ${CASTING} ${MPI_SH} --output $R/1 > /dev/null; \
${HOTTEAR_MPIEXEC} --allow-run-as-root --oversubscribe -np 2 $H cast ${CASTING} ${MPI_SH} --output $R/2 > /dev/null; \
m=$(${COMPARE} $R/1/points.csv $R/2/points.csv 1 'temperature|strain_rate|liquid_pressure' | sed 's/.*difference \\([^ ]*\\).*/\\1/'); \
echo \"macro inputs differ by $m\"; \
${COMPARE} $R/1/points.csv $R/2/points.csv $(python3 -c \"print(max(10*$m, 1e-12))\") 'stress|K_|margin|pore'; \
cut -d, -f18 $R/1/points.csv > $R/s1; cut -d, -f18 $R/2/points.csv > $R/s2; cmp $R/s1 $R/s2; echo '1 rank = 2 ranks within the macro difference'")
  set_tests_properties(coupling.run.coupling_two_ranks PROPERTIES LABELS "coupling;mpi" TIMEOUT 300
    PASS_REGULAR_EXPRESSION "1 rank = 2 ranks within the macro difference")
endif()
# The granular RVE of a coupled point (Coupling/RVE = granular).
add_executable(coupling_granular_point_test granular_point_test.cc)
target_link_libraries(coupling_granular_point_test hottear_coupling GTest::gtest_main)
deal_ii_setup_target(coupling_granular_point_test)
gtest_discover_tests(coupling_granular_point_test
  PROPERTIES LABELS "coupling"
  DISCOVERY_TIMEOUT 60
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# The coupled casting with granular RVEs (examples/casting/casting_granular.prm,
# to 80 s): every loaded RVE's sigma' has the sign of its point's dominant
# strain rate and sigma' : D > 0, statuses written; a run to 60 s with
# checkpoints resumed to 80 s equals the uninterrupted run byte for byte
# (GranularPoint::save/load in the pool's checkpoints).
set(CASTING_GRANULAR ${PROJECT_SOURCE_DIR}/examples/casting/casting_granular.prm)
set(GRANULAR_SH "--set 'Coupling/Granular/RVE scene=${PROJECT_SOURCE_DIR}/examples/casting/granular_rve.prm' --set 'Output/Write fields=false'")
add_test(NAME coupling.run.casting_granular
  COMMAND bash -c "set -e; H=$<TARGET_FILE:hottear>; R=${RUNS}/casting_granular; rm -rf $R; \
$H cast ${CASTING_GRANULAR} ${GRANULAR_SH} --set 'Time/End time=80' --output $R/full > /dev/null; \
grep -q '\"n_points\": 16' $R/full/summary.json; grep -q '\"n_rve_steps\": [1-9]' $R/full/summary.json; \
python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_granular_points.py $R/full/points.csv 20; \
$H cast ${CASTING_GRANULAR} ${GRANULAR_SH} --set 'Time/End time=60' --set 'Checkpoint/Interval=30' --output $R/part > /dev/null; \
$H cast ${CASTING_GRANULAR} ${GRANULAR_SH} --set 'Time/End time=80' --resume $R/part > $R/resume.log; grep -q 'Resumed from .* at t = 60 s' $R/resume.log; \
for f in points.csv events.csv probes.csv; do cmp $R/full/$f $R/part/$f; done; \
echo 'granular resumed run = uninterrupted run'")
set_tests_properties(coupling.run.casting_granular PROPERTIES LABELS coupling TIMEOUT 120
  PASS_REGULAR_EXPRESSION "RVE rows with sigma' of the sign of D.*granular resumed run = uninterrupted run")
