file(GLOB GRADCHECK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gradcheck*.cpp)
rynn_add_test(core_gradcheck SOURCES ${GRADCHECK_SOURCES} LIBS rynn_core LABELS unit)
file(GLOB CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER CORE_TEST_SOURCES EXCLUDE REGEX "gradcheck")
rynn_add_test(core_tests SOURCES ${CORE_TEST_SOURCES} LIBS rynn_core LABELS unit)
# The gradient checks again with every new buffer filled with NaN (core/storage.cpp, RYNN_POISON_MEMORY): an op that
# reads an element it never wrote turns its check into a NaN failure instead of passing on leftover values.
add_test(NAME core_gradcheck_poisoned COMMAND core_gradcheck WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
set_tests_properties(core_gradcheck_poisoned PROPERTIES LABELS "unit" TIMEOUT 600
                     ENVIRONMENT "RYNN_POISON_MEMORY=1;RYNN_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
