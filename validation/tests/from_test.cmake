# cmake -DMPSFEM=<mpsfem> -DCASE=<case dir> -DWORK=<scratch dir> -P from_test.cmake
# `validate --from`: one real validate of the tiny case, then re-evaluations of its folder, which
# must run nothing (no run folder in their output, the first run's probes untouched, none of the
# "== run <name>" lines every run prints when it starts), follow changed gates, and refuse a folder
# whose parameters differ. (Not by wall time: a timed test fails on a loaded machine.)
file(REMOVE_RECURSE "${WORK}")
file(WRITE "${WORK}/refs/tiny/curve.csv" "t,y\n0,0\n0.3,0.001\n0.6,0\n")

# validate(<expected exit> <output variable> args...): runs `mpsfem validate CASE`, checks the exit code.
function(validate expected var)
  execute_process(COMMAND "${MPSFEM}" validate "${CASE}" --no-plots --reference-dir "${WORK}/refs" ${ARGN}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL expected)
    message(FATAL_ERROR "validate ${ARGN}: expected exit ${expected}, got ${rc}\n${out}\n${err}")
  endif()
  set(${var} "${out}${err}" PARENT_SCOPE)
endfunction()
function(expect text regex)
  if(NOT "${text}" MATCHES "${regex}")
    message(FATAL_ERROR "output does not match '${regex}':\n${text}")
  endif()
endfunction()
function(expect_nothing_ran text)
  if("${text}" MATCHES "== run ")
    message(FATAL_ERROR "--from started a run:\n${text}")
  endif()
endfunction()

set(first "${WORK}/first")
validate(0 out --out "${first}")
expect("${out}" "== run base")  # what expect_nothing_ran looks for: a real validate prints it
foreach(f base/probes.csv base/parameters.toml base/run.toml "convergence/8 mm/run.toml" soft/run.toml)
  if(NOT EXISTS "${first}/${f}")
    message(FATAL_ERROR "validate wrote no ${first}/${f}")
  endif()
endforeach()
file(SHA256 "${first}/base/probes.csv" probes_before)

# A tighter metric gate, then a tighter convergence gate: each flips its pass, nothing runs.
validate(1 out --from "${first}" --out "${WORK}/tight" --set validation.metrics.period_rel_error.limit=1e-6)
expect_nothing_ran("${out}")
expect("${out}" "re-evaluated from")
expect("${out}" "\\| period_rel_error \\| base \\| [^|]+ \\| [^|]+ \\(late\\) \\| <= 1e-06 \\| FAIL \\|")
expect("${out}" "\\| base \\| 300 \\| 205 \\|")  # the run's summary, from its run.toml
file(READ "${WORK}/tight/metrics.json" json)
expect("${json}" "\"from\" : \"${first}\"")
validate(1 out --from "${first}" --out "${WORK}/slack" --set validation.convergence.relative_slack=1.0)
expect("${out}" "\\| convergence.period_rel_error \\| convergence \\| [^|]+ \\|  \\| <= 1 \\| FAIL \\|")
foreach(d tight slack)
  if(EXISTS "${WORK}/${d}/base")
    message(FATAL_ERROR "--from ran something: ${WORK}/${d}/base exists")
  endif()
endforeach()
file(SHA256 "${first}/base/probes.csv" probes_after)
if(NOT probes_before STREQUAL probes_after)
  message(FATAL_ERROR "--from rewrote ${first}/base/probes.csv")
endif()
# The default output is the folder itself; the same gates pass again.
validate(0 out --from "${first}")
expect_nothing_ran("${out}")

# A run folder missing: its metrics are not passed, naming it. A single run's folder: the base run.
file(COPY "${first}/" DESTINATION "${WORK}/partial")
file(REMOVE_RECURSE "${WORK}/partial/soft")
validate(1 out --from "${WORK}/partial")
expect("${out}" "soft_period_rel_error \\| soft \\| n/a \\|[^\n]*FAIL \\(run folder not found: [^\n]*partial/soft\\)")
validate(1 out --from "${first}/base" --out "${WORK}/single")
expect("${out}" "\\| period_rel_error \\| base \\| [^|]+ \\| [^|]+ \\| <= 0.05 \\| PASS \\|")
expect("${out}" "NOT RUN \\([^\n]*holds a single run, taken as the base run; not passed\\)")

# Parameters that differ from the case as resolved now: exit 2 naming the folder and the key, nothing written.
file(COPY "${first}/" DESTINATION "${WORK}/altered")
file(READ "${WORK}/altered/convergence/8 mm/parameters.toml" params)
string(REGEX REPLACE "structure.plate.youngs_modulus = [^\n]*" "structure.plate.youngs_modulus = 2.1e6" params "${params}")
file(WRITE "${WORK}/altered/convergence/8 mm/parameters.toml" "${params}")
validate(2 out --from "${WORK}/altered" --out "${WORK}/refused")
expect("${out}" "altered/convergence/8 mm/parameters.toml: key 'structure.plate.youngs_modulus': run folder [^\n]* 2100000 there, 2000000 now")
if(EXISTS "${WORK}/refused")
  message(FATAL_ERROR "--from wrote ${WORK}/refused although it refused the folder")
endif()
# A folder of an older revision that did not have one of today's keys (its line missing there):
# refused without --any-revision; taken with it, the key said; a changed value is refused with it too.
file(COPY "${first}/" DESTINATION "${WORK}/older")
foreach(run base soft "convergence/8 mm" "convergence/4 mm")
  if(EXISTS "${WORK}/older/${run}/parameters.toml")
    file(READ "${WORK}/older/${run}/parameters.toml" params)
    string(REGEX REPLACE "structure.plate.youngs_modulus = [^\n]*\n" "" params "${params}")
    file(WRITE "${WORK}/older/${run}/parameters.toml" "${params}")
    file(READ "${WORK}/older/${run}/run.toml" summary)
    string(REGEX REPLACE "revision = '[^']*'" "revision = '0000000-older'" summary "${summary}")
    file(WRITE "${WORK}/older/${run}/run.toml" "${summary}")
  endif()
endforeach()
validate(2 out --from "${WORK}/older" --out "${WORK}/older_refused")
expect("${out}" "key 'structure.plate.youngs_modulus': [^\n]* \\(absent\\) there, 2000000 now")
validate(0 out --from "${WORK}/older" --out "${WORK}/older_taken" --any-revision)
expect("${out}" "written by revision 0000000-older, which did not have 1 of this revision's parameters; taken as resolved now: structure.plate.youngs_modulus")
validate(2 out --from "${WORK}/altered" --out "${WORK}/refused" --any-revision)
message(STATUS "ok: --from re-evaluates without running")
