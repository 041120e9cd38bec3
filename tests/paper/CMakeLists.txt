# The paper tier: the ci profile run end to end, as `make paper PROFILE=ci`
# runs it, then the figure regression and the per-stage rerun contracts on
# its cache.
#
# paper.ci_profile computes the ci profile into ${CI_PROFILE_DIR} (a cache
# kept in the build folder: cold on a fresh clone, warm on a rerun of
# `make test`). Every test of granudrag_paper_tests requires it (a ctest
# fixture), reads its out/ folder, and copies its cache before changing
# anything, so the tests may run in parallel.
set(CI_PROFILE_DIR ${PROJECT_BINARY_DIR}/ci-profile)

add_test(NAME paper.ci_profile
  COMMAND $<TARGET_FILE:granudrag> run configs/ci.yaml --jobs 2
          --cache ${CI_PROFILE_DIR}/cache --out ${CI_PROFILE_DIR}/out
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(paper.ci_profile PROPERTIES
  FIXTURES_SETUP ci_profile LABELS paper TIMEOUT 900)

add_executable(granudrag_paper_tests
  test_figure_regression.cpp test_force_chains.cpp test_reruns.cpp
  ../render/lsan_suppressions.cpp)
target_link_libraries(granudrag_paper_tests PRIVATE granudrag_figures granudrag_render GTest::gtest_main)
target_compile_definitions(granudrag_paper_tests PRIVATE
  GRANUDRAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GRANUDRAG_BINARY_DIR="${PROJECT_BINARY_DIR}"
  GRANUDRAG_CI_PROFILE_DIR="${CI_PROFILE_DIR}")
add_dependencies(granudrag_paper_tests granudrag)
gtest_discover_tests(granudrag_paper_tests
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS paper FIXTURES_REQUIRED ci_profile TIMEOUT 600)

# The exports read back by independent readers (ASE, meshio, pandas, h5py,
# all from Debian: scripts/install-deps.sh) against the ci profile's cache.
add_test(NAME interop.exports_read_back_exactly
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/interop/check_exports.py
          $<TARGET_FILE:granudrag> configs/ci.yaml ${CI_PROFILE_DIR}/cache
          ${PROJECT_BINARY_DIR}/interop
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(interop.exports_read_back_exactly PROPERTIES
  LABELS paper FIXTURES_REQUIRED ci_profile TIMEOUT 300)
