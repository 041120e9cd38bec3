granudrag_test(granudrag_figures_tests
  SOURCES test_figures.cpp test_stress_figures.cpp test_extension_figures.cpp ../render/lsan_suppressions.cpp
  LIBS granudrag_figures
  LABELS figures)
