#pragma once
// mp4 video through OpenCV's FFmpeg backend. Frames are (T,H,W,3) RGB, top row first.
#include <cstdint>
#include <string>
#include <vector>

namespace rynn::data {

// Decodes frames [first, first + count) (count < 0: to the end). Throws rynn::Error naming the file when it
// is missing, cannot be decoded, has another size than HxW (when H, W > 0) or holds fewer frames.
// *H / *W receive the size when passed as 0.
std::vector<uint8_t> read_video(const std::string& path, int64_t first, int64_t count, int* H, int* W);

// Writes an mp4: H.264 ("avc1") when OpenCV's FFmpeg has an encoder for it, else MPEG-4 part 2 ("mp4v").
// Returns the codec name written ("h264" or "mpeg4").
std::string write_video(const std::string& path, const std::vector<uint8_t>& frames, int64_t T, int H, int W, double fps);

}  // namespace rynn::data
