# Output files: atomic writes, the VTK series, history.csv and the JSON builder.
# VTK is linked here only to read the written files back.
nmmkit_test(test_output
  test_atomic_file.cpp test_vtk_series.cpp test_vtp.cpp test_history_csv.cpp test_json.cpp
  LIBS nmmkit_io VTK::IOXML VTK::CommonDataModel)
