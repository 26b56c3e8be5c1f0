# Runs hottear and expects: a non-zero exit, EXPECT (a regular expression)
# in its error output, and no result file left in OUTDIR.
#   cmake -DHOTTEAR=... -DARGS="rve;scene.prm;..." -DEXPECT=... -DOUTDIR=... -P expect_failure.cmake
# With -DSUCCESS=ON it expects exit 0 and EXPECT in the standard output
# instead (for --validate, which must not write anything either).
file(REMOVE_RECURSE "${OUTDIR}")
execute_process(COMMAND ${HOTTEAR} ${ARGS}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(SUCCESS)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "${EXPECT}")
    message(FATAL_ERROR "expected exit 0 and '${EXPECT}', got ${rc}:\n${out}\n${err}")
  endif()
else()
  if(rc EQUAL 0)
    message(FATAL_ERROR "expected a non-zero exit, got 0.\nstdout: ${out}\nstderr: ${err}")
  endif()
  if(NOT err MATCHES "${EXPECT}")
    message(FATAL_ERROR "error output does not match '${EXPECT}':\n${err}")
  endif()
endif()
if(EXISTS "${OUTDIR}")
  file(GLOB_RECURSE left "${OUTDIR}/*")
  if(left)
    message(FATAL_ERROR "a failed run left files behind: ${left}")
  endif()
endif()
message(STATUS "ok: exit ${rc}, message: ${err}")
