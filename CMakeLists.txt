cmake_minimum_required(VERSION 3.20)
project(rynn LANGUAGES C CXX)

# Release by default: users run training jobs, not debug builds.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(RYNN_NATIVE "Compile with -march=native" ON)
option(RYNN_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(RYNN_TESTS "Build the test suite" ON)
option(RYNN_BENCH "Build benchmarks" ON)

set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
# -Wno-maybe-uninitialized: GCC 12 reports false positives inside its AVX-512 intrinsics when Eigen inlines them.
add_compile_options(-Wall -Wextra -Wno-unused-parameter -Wno-sign-compare -Wno-maybe-uninitialized)
if(RYNN_NATIVE)
  add_compile_options(-march=native)
endif()
if(RYNN_SANITIZE)
  # -O1: the sanitizer build exists to find memory and UB errors, and compiles about a quarter faster than -O3
  # (CI builds it after the release build, within its 30-minute budget).
  set(CMAKE_CXX_FLAGS_RELEASE "-O1 -DNDEBUG")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(OpenMP REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(nlohmann_json REQUIRED)

include(cmake/rynn.cmake)

# Folders in the dependency order of DESIGN.md; lower rows never use higher rows.
# RYNN_ONLY="core;data" configures just those folders (and their tests): lets one part be built
# while another is half-written. Empty means all.
set(RYNN_ONLY "" CACHE STRING "Only build these folders (semicolon list); empty = all")
set(RYNN_FOLDERS core nn tokenizers data sim train eval apps)
if(RYNN_ONLY)
  set(RYNN_FOLDERS ${RYNN_ONLY})
endif()
foreach(dir ${RYNN_FOLDERS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

if(RYNN_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RYNN_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
