# Work-precision benchmark of the thermal model (docs/macro.md).
add_executable(bench_thermal bench_thermal.cc)
target_link_libraries(bench_thermal hottear_macro)
target_compile_options(bench_thermal PRIVATE -Wno-deprecated-declarations)
