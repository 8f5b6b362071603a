file(GLOB NN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(REMOVE_ITEM NN_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.cpp)
rynn_add_test(nn_tests SOURCES ${NN_TEST_SOURCES} LIBS rynn_nn LABELS unit TIMEOUT 300)
# The CLI test runs the rynn executable: an integration test, so the sanitizer build of the unit tests does not
# have to build apps/.
if(TARGET rynn)
  rynn_add_test(nn_cli_test SOURCES cli_test.cpp LIBS rynn_nn LABELS integration TIMEOUT 300)
  add_dependencies(nn_cli_test rynn)
endif()
