# Builds a Simulation from a case file: reads every table strictly and creates only the
# components the scene names.
# The code revision, taken at every build (cmake/MpsfemRevision.cmake), not only at configure time.
add_custom_target(mpsfem_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/revision.hpp
          -P ${PROJECT_SOURCE_DIR}/cmake/MpsfemRevision.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/revision.hpp
  COMMENT "code revision")

add_library(mpsfem_scene STATIC
  build.cpp
  initial_velocity.cpp
  scene_simulation.cpp
  structure_component.cpp
  fluid_component.cpp
  coupling_component.cpp
  structure_outline.cpp
  structure_surface.cpp
  fluid_inside_structure_check.cpp
  underpass_check.cpp
  scene_checks.cpp)
target_link_libraries(mpsfem_scene PUBLIC mpsfem_core mpsfem_fem mpsfem_mps mpsfem_io mpsfem_coupling)
add_dependencies(mpsfem_scene mpsfem_revision)
target_include_directories(mpsfem_scene PRIVATE ${CMAKE_CURRENT_BINARY_DIR})

if(MPSFEM_BUILD_TESTS)
  mpsfem_add_unit_test(scene_unit_tests SOURCES tests/test_scene_checks.cpp tests/test_scene_subiteration.cpp tests/test_scene_walls.cpp tests/test_scene_time.cpp tests/test_scene_energy.cpp LIBS mpsfem_scene)
endif()
