# Runs hottear ARGS, then compares entries of OUTDIR/summary.json with
# expected values: EXPECT is a list "key=value[=relative tolerance]"; values
# without a tolerance must match exactly. FILES lists files that must exist.
file(REMOVE_RECURSE "${OUTDIR}")
execute_process(COMMAND ${HOTTEAR} ${ARGS} --output ${OUTDIR}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "hottear failed (exit ${rc}):\n${out}\n${err}")
endif()
foreach(f ${FILES})
  if(NOT EXISTS "${OUTDIR}/${f}")
    message(FATAL_ERROR "missing output ${OUTDIR}/${f}")
  endif()
endforeach()
file(READ "${OUTDIR}/summary.json" summary)
foreach(item ${EXPECT})
  string(REPLACE "=" ";" parts "${item}")
  list(GET parts 0 key)
  list(GET parts 1 expected)
  string(JSON actual GET "${summary}" ${key})
  list(LENGTH parts n)
  if(n GREATER 2)
    list(GET parts 2 tolerance)
    # CMake has no floating-point arithmetic; awk (always on Debian) compares.
    execute_process(COMMAND awk "BEGIN{a=${actual};e=${expected};t=${tolerance};d=(a-e)/(e==0?1:e);if(d<0)d=-d;exit !(d<=t)}"
      RESULT_VARIABLE bad)
    if(NOT bad EQUAL 0)
      message(FATAL_ERROR "${key} = ${actual}, expected ${expected} within ${tolerance} (relative)")
    endif()
  elseif(NOT "${actual}" STREQUAL "${expected}")
    message(FATAL_ERROR "${key} = ${actual}, expected ${expected}")
  endif()
endforeach()
message(STATUS "ok: ${EXPECT}")
