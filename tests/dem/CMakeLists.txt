# DEM engine tests: contact law, collisions, bottom friction, periodicity,
# watchdog (fast), and the paper scene (packing, equilibration, determinism,
# state round trip).
granudrag_test(granudrag_dem_tests
  SOURCES test_contact_law.cpp test_contact_law_hertz.cpp test_collisions.cpp test_bottom_friction.cpp test_boundaries.cpp
          test_watchdog.cpp test_state.cpp test_stability.cpp test_lanes.cpp
          test_neighbor.cpp test_barrier.cpp test_gather.cpp test_disk_order.cpp
  LIBS granudrag_dem
  LABELS dem)
granudrag_test(granudrag_dem_scene_tests
  SOURCES test_paper_scene.cpp
  LIBS granudrag_dem
  LABELS dem)

# The other instruction-set build of the engine (x86-64-v3 for a portable
# main build, portable for an x86-64-v3 one) gives the same golden hashes
# (a second build folder; skipped where the CPU has no AVX2).
add_test(NAME dem.other_arch_build_bit_identical
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-arch-build.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
          "${GRANUDRAG_ARCH}")
set_tests_properties(dem.other_arch_build_bit_identical PROPERTIES
  LABELS dem SKIP_RETURN_CODE 77 TIMEOUT 900)
