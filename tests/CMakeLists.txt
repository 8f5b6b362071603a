# One sub-folder per library under test, plus cross-cutting checks.
foreach(dir ${RYNN_FOLDERS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# The dependency table of DESIGN.md, checked on every include.
add_test(NAME layering COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_layers.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(layering PROPERTIES LABELS "unit")
