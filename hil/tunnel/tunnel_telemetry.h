// A telemetry sample as the tunnel carries it from the guest's reader to the harness: JSON with
// every field of the record, floats exactly (each float's double, printed to round-trip).
#pragma once

#include <string>

#include "host/telemetry/telemetry_subscriber.h"

namespace ep::hil::tunnel {

std::string telemetry_json(const telemetry::TelemetryRecord& record);
// Throws InputError when `text` is not a sample.
telemetry::TelemetryRecord telemetry_from_json(const std::string& text);

}  // namespace ep::hil::tunnel
