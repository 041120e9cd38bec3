# The slurm tier: the SLURM executor against a real one-node cluster on
# localhost. The fixture tests start and stop it with
# scripts/slurm-test-cluster.sh (stop runs even when a test fails); when the
# cluster cannot start, the script writes why and the tests skip with it.
# The tests share the cluster, so they take turns (RESOURCE_LOCK).
set(GRANUDRAG_SLURM_CLUSTER_DIR ${CMAKE_CURRENT_BINARY_DIR}/cluster)

add_executable(granudrag_slurm_tests test_slurm.cpp)
target_link_libraries(granudrag_slurm_tests PRIVATE granudrag_pipeline GTest::gtest_main)
target_compile_definitions(granudrag_slurm_tests PRIVATE
  GRANUDRAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GRANUDRAG_BINARY_DIR="${PROJECT_BINARY_DIR}"
  GRANUDRAG_SLURM_CLUSTER_DIR="${GRANUDRAG_SLURM_CLUSTER_DIR}")
add_dependencies(granudrag_slurm_tests granudrag)

add_test(NAME slurm_cluster_start
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/slurm-test-cluster.sh start ${GRANUDRAG_SLURM_CLUSTER_DIR})
# Slurm.CiProfileIsBitIdenticalToTheLocalRun compares with the paper tier's
# local ci-profile cache: the cluster start requires that fixture, so every
# slurm test runs after it.
set_tests_properties(slurm_cluster_start PROPERTIES
  FIXTURES_SETUP slurm_cluster FIXTURES_REQUIRED ci_profile RESOURCE_LOCK slurm_cluster
  LABELS slurm TIMEOUT 300)
add_test(NAME slurm_cluster_stop
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/slurm-test-cluster.sh stop ${GRANUDRAG_SLURM_CLUSTER_DIR})
set_tests_properties(slurm_cluster_stop PROPERTIES
  FIXTURES_CLEANUP slurm_cluster RESOURCE_LOCK slurm_cluster LABELS slurm TIMEOUT 60)

gtest_discover_tests(granudrag_slurm_tests
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS slurm FIXTURES_REQUIRED slurm_cluster RESOURCE_LOCK slurm_cluster TIMEOUT 600)
