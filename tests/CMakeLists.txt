include(GoogleTest)

# granudrag_test(NAME SOURCES... LIBS lib...): one GoogleTest binary, its
# tests discovered into ctest. The working directory is the source tree so a
# test can read configs/ and figures/reference/.
function(granudrag_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    GRANUDRAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GRANUDRAG_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # OMP_WAIT_POLICY=passive: ctest runs tests side by side on few cores, and
  # a team whose threads spin at the barriers collapses when another test
  # holds a core (docs/performance.md). Results do not depend on it.
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "${T_LABELS}" ENVIRONMENT "OMP_WAIT_POLICY=passive")
endfunction()

foreach(sub model io pipeline dem analysis render figures paper slurm)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()

# The layering rules of docs/architecture.md, checked on the sources.
add_test(NAME layering.includes
  COMMAND ${CMAKE_COMMAND} -D ROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layering.cmake)
set_tests_properties(layering.includes PROPERTIES LABELS unit)

# docs/parameters.md is generated from the schema and must match it.
add_test(NAME cli.parameters_doc_is_current
  COMMAND ${CMAKE_COMMAND} -D BIN=$<TARGET_FILE:granudrag> -D DOC=${PROJECT_SOURCE_DIR}/docs/parameters.md
          -P ${CMAKE_CURRENT_SOURCE_DIR}/params_doc.cmake)
set_tests_properties(cli.parameters_doc_is_current PROPERTIES LABELS unit)
