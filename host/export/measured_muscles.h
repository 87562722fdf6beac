// The muscles of a robot as its builder measured them (ep retune): a CSV with the columns of
// muscles.csv that matter (the export writes an empty template, measured_template.csv),
//
//   name,hip_radius_mm,knee_radius_mm,ankle_radius_mm,spring_coefficient_n_per_m2,natural_length_mm
//   hip_extensor_l,30.05,,,13500000,40.2
//
// read as each muscle's deviation from the spec in built units (host/config/variations_file.h
// MeasuredMuscle), which a variations file's muscles.measured carries into training.
#pragma once

#include <filesystem>
#include <string>

#include "host/config/variations_file.h"
#include "host/export/muscle_spec.h"

namespace ep {

// Every muscle of `spec` by name, the measured columns empty.
std::string measured_template_csv(const ManufacturingSpec& spec);

// Throws InputError naming the file, the muscle and the column: a muscle of the spec missing or
// given twice, an unknown muscle, a value that is not a number, a negative or zero rate or
// length or radius, a radius for a joint the muscle does not span. Columns may come in any order;
// others (the rest of muscles.csv) are ignored.
MeasuredMuscles read_measured_muscles_csv(const std::filesystem::path& path,
                                          const ManufacturingSpec& spec);

}  // namespace ep
