# One ctest per GoogleTest case, labelled by component (ctest -L micro, ...).
function(hottear_add_gtest name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main)
  gtest_discover_tests(${name}
    PROPERTIES LABELS "${label}"
    DISCOVERY_TIMEOUT 60
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()

add_subdirectory(micro)
if(HOTTEAR_WITH_DEALII)
  add_subdirectory(macro)
  add_subdirectory(coupling)
endif()
