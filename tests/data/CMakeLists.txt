# Data readers/writers. Parser tests are `unit` (also run under ASan/UBSan by scripts/test.sh --sanitize).
rynn_add_test(data_parquet_test SOURCES test_parquet.cpp LIBS rynn_data LABELS unit TIMEOUT 120)
rynn_add_test(data_libero_test SOURCES test_libero.cpp LIBS rynn_data LABELS unit TIMEOUT 120)
rynn_add_test(data_lerobot_test SOURCES test_lerobot.cpp LIBS rynn_data LABELS unit TIMEOUT 120)
rynn_add_test(data_preprocess_test SOURCES test_preprocess.cpp LIBS rynn_data LABELS unit TIMEOUT 60)
# libFuzzer-style entry (fuzz_parquet_entry.cpp) driven for a few seconds over mutated fixtures.
rynn_add_test(data_parquet_fuzz SOURCES fuzz_parquet.cpp fuzz_parquet_entry.cpp LIBS rynn_data LABELS unit fuzz TIMEOUT 120)
# The rynn CLI on good and bad datasets (needs the rynn executable: RYNN_BIN).
if(TARGET rynn)
  rynn_add_test(data_cli_test SOURCES test_data_cli.cpp LIBS rynn_data LABELS integration TIMEOUT 120)
  add_dependencies(data_cli_test rynn)
  # rynn_add_test's RYNN_BIN assumes tests one folder below the build root; point it at the real executable.
  set_tests_properties(data_cli_test PROPERTIES ENVIRONMENT "RYNN_SOURCE_DIR=${PROJECT_SOURCE_DIR};RYNN_BIN=$<TARGET_FILE:rynn>")
endif()
# rynn writes, h5py / DuckDB read back (skipped when /usr/bin/python3+h5py or node+@duckdb/node-api are absent).
rynn_add_test(data_roundtrip_tools_test SOURCES test_roundtrip_tools.cpp LIBS rynn_data LABELS reference TIMEOUT 120)
