# World-model metrics (PSNR, SSIM, lpips_proxy, fvd_proxy, Frechet distance) and their file readers.
# Uses only core, Eigen and OpenCV for now (rollouts will add the layers above).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
file(GLOB RYNN_EVAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
rynn_library(rynn_eval SOURCES ${RYNN_EVAL_SOURCES}
             DEPS rynn_core Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)
target_include_directories(rynn_eval SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# Closed-loop evaluation and reports (rollout_eval, chunk_policy, rollout_video, report) run policies in the
# sim: they need rynn_sim, and are left out of the library when sim/ is not configured.
find_package(nlohmann_json REQUIRED)
target_link_libraries(rynn_eval PUBLIC nlohmann_json::nlohmann_json)
if(TARGET rynn_sim)
  target_link_libraries(rynn_eval PUBLIC rynn_sim)
else()
  set_source_files_properties(chunk_policy.cpp rollout_eval.cpp rollout_video.cpp report.cpp
                              PROPERTIES HEADER_FILE_ONLY TRUE)
endif()
