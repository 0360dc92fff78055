add_library(mpsfem_core STATIC
  units.cpp
  case_file.cpp
  time_series.cpp
  curve_file.cpp
  progress.cpp
  peak_memory.cpp
  interrupt.cpp
  rotating_frame.cpp)
target_include_directories(mpsfem_core PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(mpsfem_core PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus)

if(MPSFEM_BUILD_TESTS)
  mpsfem_add_unit_test(core_tests
    SOURCES tests/units_test.cpp tests/case_file_test.cpp tests/rotating_frame_test.cpp
    LIBS mpsfem_core)
endif()
