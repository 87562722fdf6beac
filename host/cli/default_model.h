// Where `ep` finds the shipped robot model when no --model is given, and the shipped variations
// file when no --variations is: beside an installed `ep` (PREFIX/share/embodied-perceptron/
// models), else in the source tree it was built from.
#pragma once

#include <filesystem>

namespace ep::cli {

// Throws InputError if neither place has the model.
std::filesystem::path default_model_path();
// models/variations/default.toml; throws InputError if neither place has it.
std::filesystem::path default_variations_path();

}  // namespace ep::cli
