# DEM engine: particle state, contact laws, neighbour lists, integrator,
# walls, intruders, bottom friction, packing and equilibration.
add_library(granudrag_dem STATIC
  params.cpp
  state.cpp
  neighbor.cpp
  simulation.cpp
  simulation_lists.cpp
  simulation_shares.cpp
  simulation_pairs.cpp
  simulation_kicks.cpp
  simulation_intruders.cpp
  pack.cpp
  equilibrate.cpp
  collision.cpp)
target_include_directories(granudrag_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(granudrag_dem PUBLIC OpenMP::OpenMP_CXX)
if(GRANUDRAG_ARCH)
  target_compile_options(granudrag_dem PRIVATE -march=${GRANUDRAG_ARCH} -ftree-vectorize -fvect-cost-model=dynamic)
endif()
