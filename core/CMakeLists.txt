file(GLOB RYNN_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/ops/*.cpp)
rynn_library(rynn_core SOURCES ${RYNN_CORE_SOURCES} DEPS Eigen3::Eigen OpenMP::OpenMP_CXX Threads::Threads nlohmann_json::nlohmann_json)
# The row kernels' exp is one function of x on every machine only if the compiler fuses nothing but its std::fmas;
# -fno-trapping-math lets GCC vectorise its floor (the values are the same).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/ops/row_math.cpp PROPERTIES
                            COMPILE_OPTIONS "-ffp-contract=off;-fno-trapping-math")
