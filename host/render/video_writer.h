// Encodes RGB frames with Debian's ffmpeg (a child process fed through a pipe): MP4 (H.264),
// GIF (with a palette computed over the whole clip) or a PNG of the first frame, chosen by the
// output's extension. ffmpeg writes a temporary file beside the output, renamed over it only
// when encoding succeeded, so a failed or interrupted render leaves no half-written file.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <vector>

namespace ep::render {

enum class VideoFormat { mp4, gif, png };

// From the extension (.mp4, .gif, .png); throws InputError for anything else.
VideoFormat video_format_for(const std::filesystem::path& path);

// Checks before any work is done that `path` can be written: a known extension, an existing
// folder, and ffmpeg installed. Throws InputError naming what is wrong.
void check_video_output(const std::filesystem::path& path);

class VideoWriter {
 public:
  // Starts ffmpeg; throws InputError if ffmpeg is missing or the folder does not exist.
  VideoWriter(const std::filesystem::path& path, int width, int height, double frames_per_s);
  // Without finish(): stops ffmpeg and removes the temporary file.
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // One frame: width * height * 3 bytes, rows top to bottom.
  void write(const std::vector<std::uint8_t>& rgb);
  // Waits for ffmpeg, then renames the result into place; throws InputError on failure.
  void finish();

 private:
  std::filesystem::path path_;
  std::filesystem::path temporary_;
  std::size_t frame_bytes_;
  std::FILE* pipe_ = nullptr;
};

}  // namespace ep::render
