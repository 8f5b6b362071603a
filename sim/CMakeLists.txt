# rynn_sim: MuJoCo 2.2 scenes, OSMesa renderer, arms and controllers, tasks, scripted experts.
# Debian's mujocoConfig.cmake names a missing qhull include dir, so MuJoCo is found as a plain library.
find_library(RYNN_MUJOCO_LIB mujoco REQUIRED)
find_path(RYNN_MUJOCO_INCLUDE mujoco/mujoco.h REQUIRED)
find_library(RYNN_OSMESA_LIB OSMesa REQUIRED)
find_package(Ceres REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
file(GLOB RYNN_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
rynn_library(rynn_sim SOURCES ${RYNN_SIM_SOURCES} DEPS rynn_core ${RYNN_MUJOCO_LIB} ${RYNN_OSMESA_LIB} Ceres::ceres ${OpenCV_LIBS})
target_include_directories(rynn_sim SYSTEM PUBLIC ${RYNN_MUJOCO_INCLUDE} ${OpenCV_INCLUDE_DIRS})
