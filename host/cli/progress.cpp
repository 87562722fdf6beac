#include "host/cli/progress.h"

#include <algorithm>
#include <cmath>
#include <unistd.h>

namespace ep::cli {

Progress::Progress(std::FILE* stream) : stream_(stream), terminal_(isatty(fileno(stream)) == 1) {}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long total = long(std::lround(seconds));
  char buffer[32];
  if (total >= 3600) {
    std::snprintf(buffer, sizeof buffer, "%ldh%02ldm", total / 3600, (total / 60) % 60);
  } else if (total >= 60) {
    std::snprintf(buffer, sizeof buffer, "%ldm%02lds", total / 60, total % 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "%lds", total);
  }
  return buffer;
}

void Progress::update(const ProgressLine& line) {
  if (terminal_) {
    constexpr int kWidth = 24;
    const int filled = line.iterations > 0 ? kWidth * line.iteration / line.iterations : 0;
    std::string bar(std::size_t(std::clamp(filled, 0, kWidth)), '#');
    bar.resize(kWidth, '.');
    std::fprintf(
        stream_, "\r[%s] %d/%d  best %.2f m  mean %.2f m  sigma %.3f  %.1f episodes/s  ETA %s   ",
        bar.c_str(), line.iteration, line.iterations, line.best_distance_m, line.mean_distance_m,
        line.sigma, line.episodes_per_s, format_duration(line.eta_s).c_str());
    drawn_ = true;
  } else {
    std::fprintf(stream_,
                 "iteration %d/%d best_distance_m %.3f mean_distance_m %.3f %s %.3f "
                 "sigma %.4f episodes_per_s %.1f eta %s\n",
                 line.iteration, line.iterations, line.best_distance_m, line.mean_distance_m,
                 line.best_ever_validated ? "best_ever_validation_reward"
                                          : "best_ever_training_reward",
                 line.best_ever_reward, line.sigma, line.episodes_per_s,
                 format_duration(line.eta_s).c_str());
  }
  std::fflush(stream_);
}

void Progress::note(const std::string& text) {
  finish();
  std::fprintf(stream_, "%s\n", text.c_str());
  std::fflush(stream_);
}

void Progress::finish() {
  if (drawn_) std::fputc('\n', stream_);
  drawn_ = false;
  std::fflush(stream_);
}

}  // namespace ep::cli
