# Results output: results.h5 (SWMR, survives a kill), results.xdmf (ParaView), probes.csv.
add_library(mpsfem_io STATIC
  atomic_file.cpp
  checkpoint_file.cpp
  csv_probe_writer.cpp
  extendible_dataset.cpp
  hdf5_error.cpp
  hdf5_objects.cpp
  killed_file_recovery.cpp
  results_file.cpp
  xdmf_topology.cpp
  xdmf_writer.cpp)
target_link_libraries(mpsfem_io PUBLIC mpsfem_core mpsfem::hdf5 Eigen3::Eigen)

if(MPSFEM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
