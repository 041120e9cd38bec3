# DEM engine tests: contact law, collisions, bottom friction, periodicity,
# watchdog (fast), and the paper scene (packing, equilibration, determinism,
# state round trip).
granudrag_test(granudrag_dem_tests
  SOURCES test_contact_law.cpp test_collisions.cpp test_bottom_friction.cpp test_boundaries.cpp
          test_watchdog.cpp test_state.cpp test_stability.cpp
  LIBS granudrag_dem
  LABELS dem)
granudrag_test(granudrag_dem_scene_tests
  SOURCES test_paper_scene.cpp
  LIBS granudrag_dem
  LABELS dem)

# The x86-64-v3 (AVX2) build of the engine gives the portable build's golden
# hashes (a second build folder; skipped on a CPU without AVX2).
add_test(NAME dem.arch_x86_64_v3_bit_identical
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-arch-build.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(dem.arch_x86_64_v3_bit_identical PROPERTIES
  LABELS dem SKIP_RETURN_CODE 77 TIMEOUT 900)
