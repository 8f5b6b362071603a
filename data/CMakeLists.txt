# rynn_data: LIBERO HDF5 and LeRobot (parquet + mp4) datasets, preprocessing, statistics, splits.
# Parquet is decoded by hand (data/parquet/): the Thrift compact protocol of the footer and page headers is
# read and written by a small bounds-checked codec (thrift_compact.*), so no Thrift runtime is linked.
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(OpenCV REQUIRED COMPONENTS core imgproc videoio)
find_package(PkgConfig REQUIRED)
pkg_check_modules(RYNN_ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_library(RYNN_SNAPPY_LIB snappy REQUIRED)

file(GLOB RYNN_DATA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/parquet/*.cpp)
set(RYNN_DATA_DEPS rynn_core ${OpenCV_LIBS} ${HDF5_C_LIBRARIES} PkgConfig::RYNN_ZSTD ${RYNN_SNAPPY_LIB})
if(TARGET rynn_tokenizers)
  list(APPEND RYNN_DATA_DEPS rynn_tokenizers)
else()
  # The VLA/WM sampler needs the tokenizers; without them (RYNN_ONLY) the file readers still build.
  list(FILTER RYNN_DATA_SOURCES EXCLUDE REGEX "/sampler[^/]*\\.cpp$")
endif()
rynn_library(rynn_data SOURCES ${RYNN_DATA_SOURCES} DEPS ${RYNN_DATA_DEPS})
target_include_directories(rynn_data SYSTEM PUBLIC ${HDF5_C_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(rynn_data PUBLIC ${HDF5_C_DEFINITIONS})
