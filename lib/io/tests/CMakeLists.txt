mpsfem_add_unit_test(mpsfem_io_tests
  SOURCES test_results_file.cpp test_kill.cpp test_xdmf.cpp test_csv_probe_writer.cpp test_checkpoint.cpp
  LIBS mpsfem_io mpsfem::hdf5)
# The XDMF check runs this interpreter (it has h5py; `python3` on PATH may not).
target_compile_definitions(mpsfem_io_tests PRIVATE
  MPSFEM_IO_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  MPSFEM_PYTHON="${MPSFEM_PYTHON}")
