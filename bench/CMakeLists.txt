# Benchmarks that compare rynn with reference libraries. Not part of rynn; never run as timed tests.
# openblas_gemm: the same measurement as `rynn bench gemm`, through OpenBLAS's cblas_sgemm.
find_library(OPENBLAS_LIB NAMES openblas)
find_path(OPENBLAS_INCLUDE NAMES cblas.h PATHS /usr/include/x86_64-linux-gnu/openblas-pthread /usr/include/openblas)
if(OPENBLAS_LIB AND OPENBLAS_INCLUDE)
  add_executable(openblas_gemm openblas_gemm.cpp)
  target_include_directories(openblas_gemm PRIVATE ${OPENBLAS_INCLUDE})
  target_link_libraries(openblas_gemm PRIVATE ${OPENBLAS_LIB} nlohmann_json::nlohmann_json)
endif()
# gemm_cpu_time: rynn's GEMM beside OpenBLAS, one thread, timed by thread CPU time (usable on a busy machine).
if(OPENBLAS_LIB AND OPENBLAS_INCLUDE AND TARGET rynn_core)
  add_executable(gemm_cpu_time gemm_cpu_time.cpp)
  target_include_directories(gemm_cpu_time PRIVATE ${OPENBLAS_INCLUDE} ${PROJECT_SOURCE_DIR})
  target_link_libraries(gemm_cpu_time PRIVATE ${OPENBLAS_LIB} rynn_core)
endif()
# exp_row: rynn's row exp beside Eigen's, thread CPU time, and the hash every machine must print.
if(TARGET rynn_core)
  add_executable(exp_row exp_row.cpp)
  target_include_directories(exp_row PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(exp_row PRIVATE rynn_core)
endif()
