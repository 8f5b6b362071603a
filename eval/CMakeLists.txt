# World-model metrics (PSNR, SSIM, lpips_proxy, fvd_proxy, Frechet distance) and their file readers.
# Uses only core, Eigen and OpenCV for now (rollouts will add the layers above).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
file(GLOB RYNN_EVAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
rynn_library(rynn_eval SOURCES ${RYNN_EVAL_SOURCES}
             DEPS rynn_core Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)
target_include_directories(rynn_eval SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
