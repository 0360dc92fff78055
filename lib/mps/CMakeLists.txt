# MPS fluid solver (Moving Particle Semi-implicit), 2D and 3D (explicit instantiation).
add_library(mpsfem_mps STATIC
  lattice_constants.cpp
  particles.cpp
  generation.cpp
  neighbor_search.cpp
  free_surface.cpp
  wall_motion.cpp
  pressure_poisson.cpp
  linear_solver.cpp
  amg_solver.cpp
  health_check.cpp
  probes.cpp
  fluid.cpp)
target_include_directories(mpsfem_mps PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(mpsfem_mps PUBLIC mpsfem_core Eigen3::Eigen OpenMP::OpenMP_CXX
                                 PRIVATE SuiteSparse::CHOLMOD mpsfem::hypre)

if(MPSFEM_BUILD_TESTS)
  mpsfem_add_unit_test(mps_unit_tests
    SOURCES tests/test_mps_lattice.cpp tests/test_mps_operators.cpp
            tests/test_mps_free_surface.cpp tests/test_mps_neighbor_search.cpp
            tests/test_mps_wall_motion.cpp tests/test_mps_still_water.cpp
            tests/test_mps_health_check.cpp tests/test_mps_solvers.cpp tests/test_mps_collision.cpp
            tests/test_mps_amg.cpp tests/test_mps_covered_walls.cpp
            tests/test_mps_probes.cpp
    LIBS mpsfem_mps)
endif()

add_executable(mps_bench bench/mps_bench.cpp)
target_link_libraries(mps_bench PRIVATE mpsfem_mps)
