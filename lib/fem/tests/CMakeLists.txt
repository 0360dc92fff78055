mpsfem_add_unit_test(fem_tests
  SOURCES
    test_mesh.cpp
    test_kinematics.cpp
    test_patch.cpp
    test_dynamics.cpp
    test_solid3d.cpp
    test_symmetry.cpp
    test_frame.cpp
  LIBS mpsfem_fem)

# The benchmark at the paper's three mesh sizes (not part of ctest: ~seconds per size).
add_executable(fem_cantilever_sweep cantilever_sweep.cpp)
target_link_libraries(fem_cantilever_sweep PRIVATE mpsfem_fem)
