# cmake -DMPSFEM=<mpsfem> -DCASE=<case dir> -DWORK=<scratch dir> -P jobs_test.cmake
# `validate --jobs 2`: the tiny case's four runs, two at a time in their own processes, give the
# same metrics and gates as one after another (every PASS/FAIL row of metrics.md identical: the
# runs are the same runs; only the wall-time table may differ), and --only-run refuses a run the
# validate does not have.
file(REMOVE_RECURSE "${WORK}")
file(WRITE "${WORK}/refs/tiny/curve.csv" "t,y\n0,0\n0.3,0.001\n0.6,0\n")
foreach(mode seq par)
  set(extra "")
  if(mode STREQUAL "par")
    set(extra --jobs 2)
  endif()
  execute_process(COMMAND "${MPSFEM}" validate "${CASE}" --no-plots --reference-dir "${WORK}/refs"
                          --out "${WORK}/${mode}" ${extra}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "validate ${extra}: exit ${rc}\n${out}\n${err}")
  endif()
  file(STRINGS "${WORK}/${mode}/metrics.md" rows_${mode} REGEX "\\| (PASS|FAIL) \\|$")
  set(log_${mode} "${out}${err}")
endforeach()
list(LENGTH rows_seq n)
if(n LESS 3)
  message(FATAL_ERROR "metrics.md has ${n} gate rows: expected the tiny case's metrics\n${rows_seq}")
endif()
if(NOT "${rows_seq}" STREQUAL "${rows_par}")
  message(FATAL_ERROR "--jobs 2 changed the metrics:\none after another: ${rows_seq}\n--jobs 2: ${rows_par}")
endif()
if(NOT "${log_par}" MATCHES "4 run\\(s\\), 2 at a time")
  message(FATAL_ERROR "--jobs 2 did not run the four runs two at a time:\n${log_par}")
endif()
execute_process(COMMAND "${MPSFEM}" validate "${CASE}" --no-plots --reference-dir "${WORK}/refs"
                        --out "${WORK}/one" --only-run nosuch
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT "${err}" MATCHES "no run named 'nosuch'")
  message(FATAL_ERROR "--only-run nosuch: expected exit 2 naming the run, got ${rc}\n${err}")
endif()
message(STATUS "--jobs 2: ${n} gate rows identical to the sequential validate")
