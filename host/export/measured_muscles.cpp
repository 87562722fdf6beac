#include "host/export/measured_muscles.h"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <vector>

#include "host/common/file_paths.h"
#include "host/common/input_error.h"

namespace ep {
namespace {

constexpr const char* kRadiusColumns[body::kJointsPerLeg] = {"hip_radius_mm", "knee_radius_mm",
                                                             "ankle_radius_mm"};
constexpr const char* kRateColumn = "spring_coefficient_n_per_m2";
constexpr const char* kLengthColumn = "natural_length_mm";

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream stream(line);
  while (std::getline(stream, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  for (std::string& value : fields) {
    while (!value.empty() && (value.back() == '\r' || value.back() == ' ')) value.pop_back();
    while (!value.empty() && value.front() == ' ') value.erase(0, 1);
  }
  return fields;
}

}  // namespace

std::string measured_template_csv(const ManufacturingSpec& spec) {
  std::string csv = "name";
  for (const char* column : kRadiusColumns) csv += std::string(",") + column;
  csv += std::string(",") + kRateColumn + "," + kLengthColumn + "\n";
  for (const MuscleSpec& muscle : spec.muscles) csv += muscle.name + ",,,,,\n";
  return csv;
}

MeasuredMuscles read_measured_muscles_csv(const std::filesystem::path& path,
                                          const ManufacturingSpec& spec) {
  require_input_file("measured muscles file", path);
  std::ifstream stream(path);
  if (!stream) throw InputError("cannot read measured muscles '" + path.string() + "'");
  const std::string where = "measured muscles '" + path.string() + "'";
  std::string line;
  if (!std::getline(stream, line)) throw InputError(where + " is empty");
  const std::vector<std::string> header = split(line);
  std::map<std::string, std::size_t> column;
  // "notes": the builder's own words on a part, free text the reader skips.
  const auto known = [](const std::string& name) {
    return name == "name" || name == "notes" || name == kRateColumn || name == kLengthColumn ||
           std::find(std::begin(kRadiusColumns), std::end(kRadiusColumns), name) !=
               std::end(kRadiusColumns);
  };
  for (std::size_t index = 0; index < header.size(); ++index) {
    // A column the reader does not know would be measured and then ignored: a typo in a
    // header ("natural_lenght_mm") would otherwise leave the real column missing, or worse.
    if (!known(header[index])) {
      throw InputError(where + ": unknown column '" + header[index] +
                       "' (the columns of measured_template.csv: name, hip_radius_mm, "
                       "knee_radius_mm, ankle_radius_mm, spring_coefficient_n_per_m2, "
                       "natural_length_mm; and notes, free text)");
    }
    if (column.count(header[index])) {
      throw InputError(where + ": column '" + header[index] + "' is given twice");
    }
    column[header[index]] = index;
  }
  for (const char* required : {"name", kRateColumn, kLengthColumn, kRadiusColumns[0],
                               kRadiusColumns[1], kRadiusColumns[2]}) {
    if (!column.count(required)) {
      throw InputError(where + ": no column '" + required + "' (the columns of " +
                       "measured_template.csv: name, hip_radius_mm, knee_radius_mm, "
                       "ankle_radius_mm, spring_coefficient_n_per_m2, natural_length_mm)");
    }
  }
  std::map<std::string, std::vector<std::string>> rows;
  for (int line_number = 2; std::getline(stream, line); ++line_number) {
    if (split(line).empty() || line.find_first_not_of(" ,\r") == std::string::npos) continue;
    std::vector<std::string> fields = split(line);
    fields.resize(header.size());
    const std::string& name = fields[column["name"]];
    if (rows.count(name)) throw InputError(where + ": " + name + " is given twice");
    rows[name] = fields;
  }
  MeasuredMuscles measured{};
  for (const MuscleSpec& muscle : spec.muscles) {
    const auto found = rows.find(muscle.name);
    if (found == rows.end()) throw InputError(where + ": muscle " + muscle.name + " is missing");
    const std::vector<std::string>& fields = found->second;
    auto number = [&](const char* name) -> std::optional<double> {
      const std::string& text = fields[column[name]];
      if (text.empty()) return std::nullopt;
      double value = 0;
      const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
      if (error != std::errc() || end != text.data() + text.size() || !(value > 0.0)) {
        throw InputError(where + ": " + muscle.name + " " + name + " = '" + text +
                         "' is not a positive number");
      }
      return value;
    };
    auto required = [&](const char* name) {
      const std::optional<double> value = number(name);
      if (!value) throw InputError(where + ": " + muscle.name + " has no " + name);
      return *value;
    };
    MeasuredMuscle& deviation = measured[std::size_t(muscle.leg)][std::size_t(muscle.row)];
    deviation.spring_rate_percent =
        100.0 * (required(kRateColumn) / muscle.spring_coefficient_n_per_m2 - 1.0);
    deviation.natural_length_mm = required(kLengthColumn) - 1e3 * muscle.natural_length_m;
    for (int joint = 0; joint < body::kJointsPerLeg; ++joint) {
      const PulleySpec* pulley = nullptr;
      for (const PulleySpec& candidate : muscle.pulleys) {
        if (candidate.joint == joint) pulley = &candidate;
      }
      const char* name = kRadiusColumns[joint];
      if (!pulley) {
        if (number(name)) {
          throw InputError(where + ": " + muscle.name + " has no pulley at this joint, but " +
                           name + " is given");
        }
        continue;
      }
      deviation.pulley_radius_mm[std::size_t(joint)] = required(name) - 1e3 * pulley->radius_m;
    }
    rows.erase(found);
  }
  if (!rows.empty()) {
    throw InputError(where + ": unknown muscle '" + rows.begin()->first + "'");
  }
  return measured;
}

}  // namespace ep
