// Training checkpoints: everything a stopped `ep train` run needs to continue bit-identically,
// as one JSON file written atomically (temp file + rename), so a run killed at any moment
// leaves either the previous checkpoint or the new one, never a torn file.
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "host/config/run_config.h"
#include "host/train/trainer.h"

namespace ep::train {

struct CheckpointFile {
  RunConfig config;
  std::filesystem::path model_path;
  std::string model_sha256;
  // The variations file's contents the run trains on (null: the model itself), kept whole so
  // that a resumed run needs no file.
  nlohmann::json variations;
  // The design file the run started from (train.initial_design), whole; null: none.
  nlohmann::json start_design;
  TrainerCheckpoint trainer;
  long log_bytes = 0;  // length of log.jsonl that belongs to this state
  double wall_s = 0;   // wall time spent on the run so far
};

nlohmann::json checkpoint_json(const CheckpointFile& checkpoint);
// Throws InputError naming the file for anything malformed or of another version.
CheckpointFile checkpoint_from_json(const nlohmann::json& json, const std::filesystem::path& path);

void write_checkpoint(const std::filesystem::path& path, const CheckpointFile& checkpoint);
CheckpointFile read_checkpoint(const std::filesystem::path& path);

}  // namespace ep::train
