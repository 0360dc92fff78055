# cmake -DMPSFEM=<mpsfem> -DCASE=<case dir> -DWORK=<scratch dir> -P jobs_test.cmake
# `validate --jobs 2` (and `sweep --jobs 2`, below): the tiny case's runs, two at a time in their own processes, give the same
# metrics and gates as one after another (every PASS/FAIL row of metrics.md identical: the runs are
# the same runs; only the wall-time table may differ), and --only-run refuses a run the validate
# does not have. Of its four runs, three are run: its convergence study's 10 mm level is the base
# run (the same resolved parameters), which both modes run once and take twice.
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
if(NOT "${log_par}" MATCHES "3 run\\(s\\), 2 at a time")
  message(FATAL_ERROR "--jobs 2 did not run the three runs two at a time:\n${log_par}")
endif()
foreach(mode seq par)
  if(NOT "${log_${mode}}" MATCHES "== run convergence/10 mm: the resolved parameters of run 'base': its results")
    message(FATAL_ERROR "${mode}: convergence/10 mm (the base run's parameters) was not taken from base:\n${log_${mode}}")
  endif()
  if(EXISTS "${WORK}/${mode}/convergence/10 mm")
    message(FATAL_ERROR "${mode}: convergence/10 mm was run into its own folder")
  endif()
endforeach()
execute_process(COMMAND "${MPSFEM}" validate "${CASE}" --no-plots --reference-dir "${WORK}/refs"
                        --out "${WORK}/one" --only-run nosuch
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT "${err}" MATCHES "no run named 'nosuch'")
  message(FATAL_ERROR "--only-run nosuch: expected exit 2 naming the run, got ${rc}\n${err}")
endif()

# `sweep --jobs 2`: the same variants, two at a time in their own processes, give the same
# sweep.csv rows as one after another, but for the wall time and peak memory (the 6th and 5th
# columns from the end), and --only-run refuses a variant the sweep does not have.
foreach(mode seq par)
  set(extra "")
  if(mode STREQUAL "par")
    set(extra --jobs 2)
  endif()
  execute_process(COMMAND "${MPSFEM}" sweep "${CASE}" --no-plots --reference-dir "${WORK}/refs" --out "${WORK}/sweep_${mode}"
                          --vary "structure.plate.element_size=20 mm,10 mm" --vary "structure.plate.element_order=1,2" ${extra}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "sweep ${extra}: exit ${rc}\n${out}\n${err}")
  endif()
  file(STRINGS "${WORK}/sweep_${mode}/sweep.csv" lines)
  set(rows_${mode} "")
  foreach(line IN LISTS lines)
    string(REPLACE "," ";" fields "${line}")
    list(REMOVE_AT fields -6 -5)  # wall_time_s, peak_memory_mib: 4 columns (failed, 3 metric values) follow them
    string(REPLACE ";" "," kept "${fields}")
    list(APPEND rows_${mode} "${kept}")
  endforeach()
  set(log_${mode} "${out}${err}")
endforeach()
list(LENGTH rows_seq n_sweep)
if(NOT n_sweep EQUAL 5)
  message(FATAL_ERROR "sweep.csv has ${n_sweep} lines: expected a header and 4 variants\n${rows_seq}")
endif()
if(NOT "${rows_seq}" STREQUAL "${rows_par}")
  message(FATAL_ERROR "sweep --jobs 2 changed the table:\none after another: ${rows_seq}\n--jobs 2: ${rows_par}")
endif()
if(NOT "${log_par}" MATCHES "4 run\\(s\\), 2 at a time")
  message(FATAL_ERROR "sweep --jobs 2 did not run the four variants two at a time:\n${log_par}")
endif()
execute_process(COMMAND "${MPSFEM}" sweep "${CASE}" --no-plots --reference-dir "${WORK}/refs" --out "${WORK}/sweep_one"
                        --vary "structure.plate.element_size=20 mm,10 mm" --only-run variant_7
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT "${err}" MATCHES "no variant 'variant_7'")
  message(FATAL_ERROR "sweep --only-run variant_7: expected exit 2 naming the variant, got ${rc}\n${err}")
endif()
message(STATUS "--jobs 2: ${n} gate rows identical to the sequential validate, ${n_sweep} sweep.csv lines to the sequential sweep")
