#include "firmware/linux/actuators_file.h"

#include <fstream>
#include <iterator>
#include <string>

#include "firmware/linux/firmware_error.h"
#include "shared/motor/actuators_file.h"

namespace ep::firmware {
namespace {

// An actuators file is a few hundred bytes; anything this large is not one.
constexpr std::size_t kMaxActuatorsFileBytes = 1 << 16;

}  // namespace

motor::ActuatorsConfig read_actuators_file(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw FirmwareError("cannot read actuators file '" + path.string() + "'");
  std::string text;
  text.resize(kMaxActuatorsFileBytes + 1);
  stream.read(text.data(), std::streamsize(text.size()));
  text.resize(std::size_t(stream.gcount()));
  if (text.size() > kMaxActuatorsFileBytes) {
    throw FirmwareError("actuators file '" + path.string() + "' is larger than " +
                        std::to_string(kMaxActuatorsFileBytes) + " bytes: not an actuators file");
  }
  motor::ActuatorsConfig config;
  const motor::ActuatorsFileResult result = motor::parse_actuators_file(text, config);
  if (!result.ok) {
    throw FirmwareError("actuators file '" + path.string() + "': " + result.message.data());
  }
  return config;
}

}  // namespace ep::firmware
