// Training progress on the console: one redrawn line with a bar on a terminal, plain lines
// (one per generation) when the output goes to a file or pipe.
#pragma once

#include <cstdio>
#include <string>

namespace ep::cli {

struct ProgressLine {
  int iteration;
  int iterations;
  double best_distance_m;
  double mean_distance_m;
  double best_ever_reward;
  bool best_ever_validated;  // that reward is on validation postures, not training episodes
  double sigma;
  double episodes_per_s;  // training episodes per second, this generation
  double eta_s;
};

class Progress {
 public:
  explicit Progress(std::FILE* stream);
  void update(const ProgressLine& line);
  // Prints `text` as a line of its own (an event such as a restart), below a redrawn bar.
  void note(const std::string& text);
  // Ends a redrawn line so later output starts on a fresh one.
  void finish();
  // Whether the stream is a terminal (lines are redrawn in place).
  bool terminal() const { return terminal_; }

 private:
  std::FILE* stream_;
  bool terminal_;
  bool drawn_ = false;
};

std::string format_duration(double seconds);

}  // namespace ep::cli
