# Helpers shared by every folder.
#
# rynn_library(NAME SOURCES... DEPS...) : one static library per folder; DEPS are the only libraries it may use.
# rynn_add_test(NAME SOURCES... LIBS... LABELS...) : a GoogleTest executable registered with ctest.
#   LABELS: "unit" (also built and run under --sanitize), "integration", "reference", "fuzz", "slow".
include(CMakeParseArguments)

function(rynn_library name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${A_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${A_DEPS})
endfunction()

add_custom_target(unit_tests)

function(rynn_add_test name)
  cmake_parse_arguments(A "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  find_package(GTest REQUIRED)
  add_executable(${name} ${A_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${A_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE RYNN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 600)
  endif()
  set(env "RYNN_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  if(TARGET rynn)
    list(APPEND env "RYNN_BIN=$<TARGET_FILE:rynn>")
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${A_LABELS}" TIMEOUT ${A_TIMEOUT} ENVIRONMENT "${env}")
  if("unit" IN_LIST A_LABELS)
    add_dependencies(unit_tests ${name})
  endif()
endfunction()
