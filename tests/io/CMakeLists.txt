granudrag_test(granudrag_io_tests SOURCES test_config.cpp test_artifact_file.cpp
  test_fuzz_regressions.cpp
  LIBS granudrag_io granudrag_model LABELS unit)
