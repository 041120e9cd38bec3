# The layering of docs/architecture.md as a check: which folder may include
# which. Run by ctest (layering.includes); fails naming every include that
# breaks a rule.
#   src/io        io
#   src/model     model, io
#   src/dem       dem
#   src/analysis  analysis
#   src/render    render
#   pipeline      src/ libraries and pipeline (never figures/ or cli/)
#   figures       src/, pipeline, figures (never cli/)
set(rules
  "src/io:io"
  "src/model:model,io"
  "src/dem:dem"
  "src/analysis:analysis"
  "src/render:render"
  "pipeline:io,model,dem,analysis,render,pipeline"
  "figures:io,model,dem,analysis,render,pipeline,figures")
set(bad "")
foreach(rule ${rules})
  string(REPLACE ":" ";" parts "${rule}")
  list(GET parts 0 folder)
  list(GET parts 1 allowed)
  string(REPLACE "," ";" allowed "${allowed}")
  file(GLOB_RECURSE sources "${ROOT}/${folder}/*.h" "${ROOT}/${folder}/*.cpp")
  foreach(f ${sources})
    file(STRINGS "${f}" includes REGEX "^#include \"[a-z_]+/")
    foreach(line ${includes})
      string(REGEX REPLACE "^#include \"([a-z_]+)/.*" "\\1" top "${line}")
      list(FIND allowed "${top}" at)
      if(at EQUAL -1)
        file(RELATIVE_PATH rel "${ROOT}" "${f}")
        string(APPEND bad "  ${rel}: ${line} (${folder} may include: ${allowed})\n")
      endif()
    endforeach()
  endforeach()
endforeach()
if(bad)
  message(FATAL_ERROR "includes that break the layering of docs/architecture.md:\n${bad}")
endif()
message(STATUS "layering holds")
