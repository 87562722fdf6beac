// The manufacturing spec as files: JSON for machines, CSV as a bill of materials, and a
// Markdown sheet for people (with the leg drawing beside it as an SVG file).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "host/export/muscle_spec.h"

namespace ep {

// What the sheet says the spec was made from.
struct SpecSource {
  std::string design_path;
  std::string design_name;
  std::string drawing_file;  // the SVG the sheet shows, relative to the sheet
};

nlohmann::json muscle_spec_json(const ManufacturingSpec& spec, const SpecSource& source);
std::string muscle_spec_csv(const ManufacturingSpec& spec);
std::string muscle_spec_markdown(const ManufacturingSpec& spec, const SpecSource& source);

}  // namespace ep
