granudrag_test(granudrag_pipeline_tests
  SOURCES test_manifest.cpp test_store.cpp test_damage.cpp test_runner.cpp test_cli.cpp test_dem_stages.cpp test_search.cpp test_stress_fit.cpp test_drag.cpp test_stability_cases.cpp test_report.cpp test_detector_threshold.cpp
  LIBS granudrag_pipeline LABELS pipeline)
# The CLI tests run the real executable.
add_dependencies(granudrag_pipeline_tests granudrag)
