#include "firmware/linux/firmware_version.h"

#include "ep_source_revision.h"  // generated at build time: EP_SOURCE_REVISION
#include "shared/motor/actuators_file.h"
#include "shared/weights/weights_file.h"

namespace ep::firmware {

const FirmwareVersion& firmware_version() {
  static const FirmwareVersion version = {
      EP_PACKAGE_VERSION,
      EP_SOURCE_REVISION,
      {weights::kFormatVersion},
      std::uint16_t(motor::kActuatorsFileVersion),
#ifdef EP_HAVE_DDS
      true,
#else
      false,
#endif
  };
  return version;
}

std::string version_text(const FirmwareVersion& version) {
  std::string formats;
  for (const std::uint16_t format : version.weights_format_versions) {
    if (!formats.empty()) formats += ", ";
    formats += std::to_string(format);
  }
  return std::string("ep-firmware ") + version.package_version + "\n" +
         "source revision: " + version.source_revision + "\n" + "weights file formats: " + formats +
         "\n" + "actuators file format: " + std::to_string(version.actuators_format_version) +
         "\n" +
         "DDS telemetry: " + (version.dds_telemetry ? "yes" : "no (built without Fast DDS)") + "\n";
}

}  // namespace ep::firmware
