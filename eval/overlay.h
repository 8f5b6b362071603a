#pragma once
// Frame composition for evaluation videos and plots (OpenCV, BGR cv::Mat): camera panels side by side,
// enlarged so that text fits, caption strips with text, and mp4 writing through a temporary file.
#include <opencv2/core.hpp>
#include <cstdint>
#include <string>
#include <vector>

namespace rynn::eval {

// An RGB (H,W,3) uint8 buffer, top row first, as a BGR Mat (copied).
cv::Mat rgb_to_mat(const uint8_t* rgb, int h, int w);

// Panels resized (nearest, so pixels stay visible) to `panel` x `panel` and placed left to right with a
// 4-pixel grey gap. Empty panels become black squares.
cv::Mat hstack_panels(const std::vector<cv::Mat>& panels, int panel);
// Same-width images stacked top to bottom.
cv::Mat vstack(const std::vector<cv::Mat>& rows);

// A strip of text lines (white on dark grey, or `color`) added above the image; long lines are word-wrapped.
// Every frame of one video must get the same number of lines (the caller keeps them the same length).
cv::Mat add_caption(const cv::Mat& img, const std::vector<std::string>& lines,
                    const cv::Scalar& color = cv::Scalar(255, 255, 255));

// Writes BGR frames of one size as an mp4 ('mp4v'): to "<dir>/.tmp-<name>" first, renamed when complete,
// so that a killed run never leaves a truncated file under the final name. rynn::Error when OpenCV cannot
// open a writer.
void write_mp4_atomic(const std::string& path, const std::vector<cv::Mat>& frames, double fps);

// Writes a PNG the same way.
void write_png_atomic(const std::string& path, const cv::Mat& img);

}  // namespace rynn::eval
