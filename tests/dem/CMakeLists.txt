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
