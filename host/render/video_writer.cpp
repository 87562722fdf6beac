#include "host/render/video_writer.h"

#include <csignal>
#include <cstdlib>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include "host/common/file_paths.h"
#include "host/common/input_error.h"

namespace ep::render {
namespace {

// Single-quoted for /bin/sh.
std::string shell_quote(const std::string& text) {
  std::string quoted = "'";
  for (char character : text) {
    if (character == '\'') {
      quoted += "'\\''";
    } else {
      quoted += character;
    }
  }
  return quoted + "'";
}

bool ffmpeg_available() { return std::system("command -v ffmpeg > /dev/null 2>&1") == 0; }

}  // namespace

VideoFormat video_format_for(const std::filesystem::path& path) {
  const std::string extension = path.extension().string();
  if (extension == ".mp4") return VideoFormat::mp4;
  if (extension == ".gif") return VideoFormat::gif;
  if (extension == ".png") return VideoFormat::png;
  throw InputError("'" + path.string() + "': the output must end in .mp4, .gif or .png");
}

void check_video_output(const std::filesystem::path& path) {
  video_format_for(path);
  require_output_file("the clip", path);
  if (!ffmpeg_available()) {
    throw InputError(
        "ep render needs ffmpeg (Debian package ffmpeg; "
        "toolchains/install-dependencies.sh installs it)");
  }
}

VideoWriter::VideoWriter(const std::filesystem::path& path, int width, int height,
                         double frames_per_s)
    : path_(path), frame_bytes_(std::size_t(width) * std::size_t(height) * 3) {
  const VideoFormat format = video_format_for(path);
  check_video_output(path);
  temporary_ = path;
  temporary_ += ".partial." + std::to_string(getpid());
  std::string encoder;
  switch (format) {
    case VideoFormat::mp4:
      encoder =
          "-c:v libx264 -preset veryfast -crf 23 -pix_fmt yuv420p -movflags +faststart -f mp4";
      break;
    case VideoFormat::gif:
      // One palette for the whole clip: no per-frame color flicker.
      encoder = "-vf 'split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse' -f gif";
      break;
    case VideoFormat::png:
      encoder = "-frames:v 1 -c:v png -f image2";
      break;
  }
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", frames_per_s);
  const std::string command =
      "ffmpeg -nostdin -hide_banner -loglevel error -y -f rawvideo "
      "-pix_fmt rgb24 -s " +
      std::to_string(width) + "x" + std::to_string(height) + " -r " + rate + " -i - " + encoder +
      " " + shell_quote(temporary_.string());
  // A broken pipe (ffmpeg exited early) must be an error here, not a signal that ends ep.
  std::signal(SIGPIPE, SIG_IGN);
  pipe_ = popen(command.c_str(), "w");
  if (!pipe_) throw InputError("cannot start ffmpeg");
}

VideoWriter::~VideoWriter() {
  if (pipe_) {
    pclose(pipe_);
    std::error_code error;
    std::filesystem::remove(temporary_, error);
  }
}

void VideoWriter::write(const std::vector<std::uint8_t>& rgb) {
  if (rgb.size() != frame_bytes_) {
    throw InputError("frame of " + std::to_string(rgb.size()) + " bytes, expected " +
                     std::to_string(frame_bytes_));
  }
  if (std::fwrite(rgb.data(), 1, rgb.size(), pipe_) != rgb.size()) {
    throw InputError("ffmpeg stopped taking frames for '" + path_.string() + "'");
  }
}

void VideoWriter::finish() {
  const int status = pclose(pipe_);
  pipe_ = nullptr;
  std::error_code error;
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::filesystem::remove(temporary_, error);
    throw InputError("ffmpeg failed to encode '" + path_.string() + "' (exit status " +
                     std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
  }
  std::filesystem::rename(temporary_, path_, error);
  if (error) {
    std::filesystem::remove(temporary_, error);
    throw InputError("cannot move the video into '" + path_.string() + "'");
  }
}

}  // namespace ep::render
