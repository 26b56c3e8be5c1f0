# Macro (deal.II casting model) tests: one ctest per GoogleTest case, label
# "macro"; the MPI case runs on 2 ranks ("macro;mpi"); long cases "slow".
# A custom main initialises MPI (deal.II's p4est meshes need it).

add_library(hottear_macro_test_main OBJECT macro_test_main.cc)
target_link_libraries(hottear_macro_test_main PRIVATE hottear_macro GTest::gtest)

function(hottear_add_macro_gtest name)
  add_executable(${name} ${ARGN} $<TARGET_OBJECTS:hottear_macro_test_main>)
  target_link_libraries(${name} PRIVATE hottear_macro GTest::gtest)
  target_compile_options(${name} PRIVATE -Wno-deprecated-declarations)
  gtest_discover_tests(${name}
    PROPERTIES LABELS "macro"
    DISCOVERY_TIMEOUT 60
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()

hottear_add_macro_gtest(macro_neumann_test neumann_test.cc)
hottear_add_macro_gtest(macro_mms_test mms_test.cc)
hottear_add_macro_gtest(macro_tabulated_path_test tabulated_path_test.cc)

# 1 rank = 2 ranks (one ctest, run under mpirun).
add_executable(macro_mpi_test mpi_test.cc $<TARGET_OBJECTS:hottear_macro_test_main>)
target_link_libraries(macro_mpi_test PRIVATE hottear_macro GTest::gtest)
target_compile_options(macro_mpi_test PRIVATE -Wno-deprecated-declarations)
find_program(HOTTEAR_MPIEXEC NAMES mpirun mpiexec)
foreach(case TwoRanksMatchOneRank RejectRestoreRedoEqualsNotRejectingBitwise)
  add_test(NAME macro.Parallel.${case}
    COMMAND ${HOTTEAR_MPIEXEC} --allow-run-as-root --oversubscribe -np 2
      $<TARGET_FILE:macro_mpi_test> --gtest_filter=Parallel.${case})
  set_tests_properties(macro.Parallel.${case} PROPERTIES LABELS "macro;mpi" TIMEOUT 300)
endforeach()
hottear_add_macro_gtest(macro_robustness_test robustness_test.cc)
hottear_add_macro_gtest(macro_step_test step_test.cc)
hottear_add_macro_gtest(macro_defects_test defects_test.cc)

# Checkpoint and resume in a new process: two processes in a fixed order.
add_executable(macro_checkpoint_test checkpoint_test.cc $<TARGET_OBJECTS:hottear_macro_test_main>)
target_link_libraries(macro_checkpoint_test PRIVATE hottear_macro GTest::gtest)
target_compile_options(macro_checkpoint_test PRIVATE -Wno-deprecated-declarations)
foreach(case WriteHalfwayAndUninterrupted ResumeInANewProcessEqualsUninterrupted
    WrongComponentsOrTruncatedFilesAreRefused)
  add_test(NAME macro.Checkpoint.${case}
    COMMAND macro_checkpoint_test --gtest_filter=Checkpoint.${case}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(macro.Checkpoint.${case} PROPERTIES LABELS "macro")
endforeach()
set_tests_properties(macro.Checkpoint.WriteHalfwayAndUninterrupted PROPERTIES
  FIXTURES_SETUP macro_checkpoint)
set_tests_properties(macro.Checkpoint.ResumeInANewProcessEqualsUninterrupted PROPERTIES
  FIXTURES_REQUIRED macro_checkpoint)

# Mechanics, feeding and the classical criteria (issue 13).
hottear_add_macro_gtest(macro_mechanics_test mechanics_test.cc mechanics_input_test.cc)
hottear_add_macro_gtest(macro_feeding_test feeding_test.cc)
hottear_add_macro_gtest(macro_casting_mechanics_test casting_mechanics_test.cc)
add_executable(macro_mechanics_mpi_test mechanics_mpi_test.cc $<TARGET_OBJECTS:hottear_macro_test_main>)
target_link_libraries(macro_mechanics_mpi_test PRIVATE hottear_macro GTest::gtest)
target_compile_options(macro_mechanics_mpi_test PRIVATE -Wno-deprecated-declarations)
add_test(NAME macro.Parallel.MechanicsTwoRanksMatchOneRank
  COMMAND ${HOTTEAR_MPIEXEC} --allow-run-as-root --oversubscribe -np 2 $<TARGET_FILE:macro_mechanics_mpi_test>)
set_tests_properties(macro.Parallel.MechanicsTwoRanksMatchOneRank PROPERTIES LABELS "macro;mpi" TIMEOUT 300)

# `hottear cast` end to end (the driver is built by coupling/).
if(TARGET hottear)
  add_executable(macro_cast_command_test cast_command_test.cc)
  target_include_directories(macro_cast_command_test PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(macro_cast_command_test PRIVATE GTest::gtest_main)
  target_compile_definitions(macro_cast_command_test PRIVATE
    HOTTEAR_EXECUTABLE="$<TARGET_FILE:hottear>"
    HOTTEAR_MACRO_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/scenes")
  add_dependencies(macro_cast_command_test hottear)
  gtest_discover_tests(macro_cast_command_test
    PROPERTIES LABELS "macro"
    DISCOVERY_TIMEOUT 60
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()

# The classical criteria against the macro step (issue 13, review); the
# convergence study (five runs, about a minute) is "slow".
add_executable(macro_criteria_step_test criteria_step_test.cc $<TARGET_OBJECTS:hottear_macro_test_main>)
target_link_libraries(macro_criteria_step_test PRIVATE hottear_macro GTest::gtest)
target_compile_options(macro_criteria_step_test PRIVATE -Wno-deprecated-declarations)
add_test(NAME CriteriaSteps.BrittleRangeStrainAndCscAgreeBetweenFiveAndOneSecondSteps
  COMMAND macro_criteria_step_test
    --gtest_filter=CriteriaSteps.BrittleRangeStrainAndCscAgreeBetweenFiveAndOneSecondSteps)
set_tests_properties(CriteriaSteps.BrittleRangeStrainAndCscAgreeBetweenFiveAndOneSecondSteps
  PROPERTIES LABELS "macro")
add_test(NAME CriteriaSteps.BrittleRangeStrainConvergesWithTheMacroStep
  COMMAND macro_criteria_step_test
    --gtest_filter=CriteriaSteps.BrittleRangeStrainConvergesWithTheMacroStep)
set_tests_properties(CriteriaSteps.BrittleRangeStrainConvergesWithTheMacroStep
  PROPERTIES LABELS "macro;slow" TIMEOUT 600)
