# Metrics against analytical and published data, gates, the validate/sweep runners, plots.
add_library(mpsfem_validation STATIC
  src/analytical.cpp
  src/curve_file.cpp
  src/gates.cpp
  src/metrics.cpp
  src/plan.cpp
  src/run_folder.cpp
  src/runner.cpp
  src/static_reference.cpp)
target_include_directories(mpsfem_validation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mpsfem_validation PUBLIC mpsfem_core mpsfem_scene)

if(MPSFEM_BUILD_TESTS)
  mpsfem_add_unit_test(validation_tests
    SOURCES tests/metrics_test.cpp tests/gates_test.cpp tests/inputs_test.cpp
    LIBS mpsfem_validation)

  # The runner end to end on a coarse, short cantilever (tests/tiny_cantilever, ~2 s a validate).
  set(tiny ${CMAKE_CURRENT_SOURCE_DIR}/tests/tiny_cantilever)
  add_test(NAME validate.from
           COMMAND ${CMAKE_COMMAND} -DMPSFEM=$<TARGET_FILE:mpsfem> -DCASE=${tiny}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/from_test -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/from_test.cmake)
  set_tests_properties(validate.from PROPERTIES LABELS unit TIMEOUT 60)
  add_test(NAME validate.jobs
           COMMAND ${CMAKE_COMMAND} -DMPSFEM=$<TARGET_FILE:mpsfem> -DCASE=${tiny}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/jobs_test -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/jobs_test.cmake)
  set_tests_properties(validate.jobs PROPERTIES LABELS unit TIMEOUT 60)
  add_test(NAME validate.jobs_interrupt
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/jobs_interrupt_test.sh $<TARGET_FILE:mpsfem> ${tiny}
                   ${CMAKE_CURRENT_BINARY_DIR}/jobs_interrupt_test)
  set_tests_properties(validate.jobs_interrupt PROPERTIES LABELS unit TIMEOUT 120)

  # Bad references stop validate before any run and before anything is written (exit 2, within
  # seconds: building the tiny case's four runs takes ~0.1 s, running them ~1.5 s).
  set(refs ${CMAKE_CURRENT_BINARY_DIR}/test_refs)
  file(WRITE ${refs}/text_only/tiny/curve.csv "time,value\nnot,numbers\n")
  file(WRITE ${refs}/backwards/tiny/curve.csv "0,0\n0.2,1\n0.1,2\n")
  file(MAKE_DIRECTORY ${refs}/empty)
  function(mpsfem_reference_error_test name regex)
    set(out ${CMAKE_CURRENT_BINARY_DIR}/input_errors/${name})
    add_test(NAME input_error.${name}
             COMMAND ${CMAKE_COMMAND} "-DCMD=${ARGN};--out;${out}" -DEXIT=2 "-DREGEX=${regex}" -DNOT_EXISTS=${out}
                     -P ${PROJECT_SOURCE_DIR}/cmake/expect_failure.cmake
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(input_error.${name} PROPERTIES LABELS unit TIMEOUT 10)
  endfunction()
  set(validate_tiny $<TARGET_FILE:mpsfem> validate ${tiny})
  mpsfem_reference_error_test(reference_text_only "text_only/tiny/curve.csv: reference file holds no data rows"
                              ${validate_tiny} --reference-dir ${refs}/text_only)
  mpsfem_reference_error_test(reference_backwards "backwards/tiny/curve.csv:3: times must increase"
                              ${validate_tiny} --reference-dir ${refs}/backwards)
  mpsfem_reference_error_test(reference_missing "empty/tiny/curve.csv: key 'validation.references.curve.file': reference file missing"
                              ${validate_tiny} --reference-dir ${refs}/empty)
  mpsfem_reference_error_test(reference_dir_unset "key 'validation.references.curve.file': no reference directory"
                              ${CMAKE_COMMAND} -E env --unset=MPSFEM_REFERENCE_DIR ${validate_tiny})
  mpsfem_reference_error_test(sweep_reference_missing "empty/tiny/curve.csv: key 'validation.references.curve.file': reference file missing"
                              $<TARGET_FILE:mpsfem> sweep ${tiny} --vary structure.plate.element_order=1,2 --reference-dir ${refs}/empty)
  mpsfem_reference_error_test(convergence_old_slack "key 'validation.convergence.slack': replaced by relative_slack"
                              ${validate_tiny} --reference-dir ${refs}/empty --set validation.convergence.slack=0.01)
endif()
