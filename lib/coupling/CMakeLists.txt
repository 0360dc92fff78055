# Fluid-structure interface (paper §3): interface particles bound to the finite elements, their
# motion and the pressure-to-nodal-force transfer (SFBI, KFBI), 2D and 3D.
add_library(mpsfem_coupling STATIC
  interpolation.cpp
  element_binding.cpp
  interface_particles.cpp
  interface_motion.cpp
  interface_load.cpp
  sfbi_load.cpp
  kfbi_load.cpp
  load_window.cpp
  fluid_normals.cpp
  force_audit.cpp
  thin_structure_filter.cpp
  fluid_structure_interface.cpp
  interface_accelerator.cpp)
target_include_directories(mpsfem_coupling PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(mpsfem_coupling PUBLIC mpsfem_fem mpsfem_mps mpsfem_core Eigen3::Eigen)

if(MPSFEM_BUILD_TESTS)
  mpsfem_add_unit_test(coupling_unit_tests
    SOURCES tests/test_coupling_particles.cpp tests/test_coupling_loads.cpp
            tests/test_coupling_motion.cpp tests/test_coupling_3d.cpp
            tests/test_coupling_interface.cpp tests/test_coupling_thin.cpp
            tests/test_interface_accelerator.cpp tests/test_coupling_restore.cpp
            tests/test_alternation_monitor.cpp
    LIBS mpsfem_coupling)
endif()
