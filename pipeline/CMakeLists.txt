# The pipeline: stages, the artifact store, the task graph and its runner.
file(GLOB GRANUDRAG_STAGE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stages/*.cpp)
add_library(granudrag_pipeline STATIC
  manifest.cpp store.cpp stage.cpp stages.cpp graph.cpp runner.cpp executor_slurm.cpp progress.cpp
  dem_bridge.cpp report.cpp report_text.cpp report_orderings.cpp report_cost.cpp
  report_write.cpp
  ${GRANUDRAG_STAGE_SOURCES})
target_include_directories(granudrag_pipeline PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(granudrag_pipeline PUBLIC granudrag_io granudrag_model granudrag_dem
  granudrag_analysis nlohmann_json::nlohmann_json Threads::Threads)
