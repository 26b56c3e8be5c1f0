# Runs hottear ARGS into OUTDIR, then compares the files FILES (paths relative
# to OUTDIR) with those under REFDIR byte for byte: the tension results
# through the stepping engine are bit-identical to the stored references
# (tests/coupling/references/README.md says where they come from). In
# .json files, the lines of timings (keys containing "_time_s") are left out.
# -DUPDATE=ON writes the outputs over the references instead.
file(REMOVE_RECURSE "${OUTDIR}")
execute_process(COMMAND ${HOTTEAR} ${ARGS} --output ${OUTDIR}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "hottear failed (exit ${rc}):\n${out}\n${err}")
endif()
set(differing "")
foreach(f ${FILES})
  if(NOT EXISTS "${OUTDIR}/${f}")
    message(FATAL_ERROR "missing output ${OUTDIR}/${f}")
  endif()
  set(now "${OUTDIR}/${f}.compared")
  execute_process(COMMAND grep -v "_time_s" "${OUTDIR}/${f}" OUTPUT_FILE "${now}")
  if(UPDATE)
    get_filename_component(dir "${REFDIR}/${f}" DIRECTORY)
    file(MAKE_DIRECTORY "${dir}")
    file(COPY_FILE "${now}" "${REFDIR}/${f}")
    continue()
  endif()
  if(NOT EXISTS "${REFDIR}/${f}")
    message(FATAL_ERROR "missing reference ${REFDIR}/${f}")
  endif()
  execute_process(COMMAND diff "${REFDIR}/${f}" "${now}" RESULT_VARIABLE d OUTPUT_VARIABLE diff_text)
  if(NOT d EQUAL 0)
    string(SUBSTRING "${diff_text}" 0 2000 diff_text)
    string(APPEND differing "${f}:\n${diff_text}\n")
  endif()
endforeach()
if(NOT "${differing}" STREQUAL "")
  message(FATAL_ERROR "outputs differ from the references in ${REFDIR} (< reference, > now):\n${differing}")
endif()
