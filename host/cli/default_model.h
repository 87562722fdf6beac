// Where `ep` finds the shipped robot model when no --model is given: beside an installed `ep`
// (PREFIX/share/embodied-perceptron/models), else in the source tree it was built from.
#pragma once

#include <filesystem>

namespace ep::cli {

// Throws InputError if neither place has the model.
std::filesystem::path default_model_path();

}  // namespace ep::cli
