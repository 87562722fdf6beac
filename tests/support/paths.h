// Where tests find the project's files: the source tree (models, designs) and built programs.
// The build passes both in as compile definitions.
#pragma once

#include <filesystem>

namespace ep::test {

inline std::filesystem::path source_dir() { return EP_SOURCE_DIR; }
inline std::filesystem::path model_path() { return source_dir() / "models" / "wheel_leg.xml"; }
inline std::filesystem::path default_variations_path() {
  return source_dir() / "models" / "variations" / "default.toml";
}
inline std::filesystem::path trained_design_path() {
  return source_dir() / "models" / "designs" / "trained_single_neuron.json";
}
inline std::filesystem::path hand_made_design_path() {
  return source_dir() / "models" / "designs" / "hand_made_single_neuron.json";
}

}  // namespace ep::test
