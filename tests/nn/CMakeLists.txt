file(GLOB NN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
rynn_add_test(nn_tests SOURCES ${NN_TEST_SOURCES} LIBS rynn_nn LABELS unit TIMEOUT 300)
# The CLI tests run the rynn executable: build it first when apps/ is configured.
if(TARGET rynn)
  add_dependencies(nn_tests rynn)
endif()
