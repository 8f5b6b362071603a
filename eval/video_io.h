#pragma once
// Reading videos for the metrics: an .mp4 (or .avi/.mkv/.mov/.webm, decoded by OpenCV's FFmpeg backend) or a
// folder of PNG frames taken in file-name order. Frames come back as RGB in [0, 1].
#include <map>
#include <string>

#include "eval/image.h"

namespace rynn::eval {

// All frames of one video; an unreadable file, an empty folder or frames of different sizes are a
// rynn::Error naming the file.
Clip read_video(const std::string& path);

// The videos in `dir` keyed by name without extension ("ep0.mp4" and a frame folder "ep0/" are both "ep0"):
// video files and sub-folders; other files are ignored. A missing directory, one without videos, or two
// entries with the same name are a rynn::Error.
std::map<std::string, std::string> list_videos(const std::string& dir);

// Writes an RGB clip as MPEG-4 part 2 ('mp4v') in an .mp4 container (lossy). Sizes must agree.
void write_mp4(const std::string& path, const Clip& clip, double fps = 10.0);

// Writes the frames as <dir>/frame_00000.png, ... (dir is created).
void write_frame_folder(const std::string& dir, const Clip& clip);

}  // namespace rynn::eval
