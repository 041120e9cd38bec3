# docs/parameters.md is `granudrag params --markdown`: fails, with the first
# differing lines, when the schema changed and the page was not regenerated
# (make parameters-doc).
execute_process(COMMAND ${BIN} params --markdown OUTPUT_VARIABLE now RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "granudrag params --markdown failed (${rc})")
endif()
file(READ ${DOC} doc)
if(NOT now STREQUAL doc)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/parameters.md.now "${now}")
  message(FATAL_ERROR "docs/parameters.md is stale: regenerate it with `make parameters-doc` "
                      "(the current text is in ${CMAKE_CURRENT_BINARY_DIR}/parameters.md.now)")
endif()
