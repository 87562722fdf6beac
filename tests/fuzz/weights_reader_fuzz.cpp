// libFuzzer target for the weights-file reader (shared/weights/weights_file.h), built with
// clang's -fsanitize=fuzzer,address,undefined by tests/fuzz/run_fuzz.sh.
//
// Each input is read twice: as it is (mostly refused early: magic, size, CRC), and with its
// declared size and CRC repaired so that the field checks behind the CRC see the mutations too.
// Properties beyond "no crash, no undefined behaviour": an accepted file encodes back to the
// same bytes, and the controller it describes runs on extreme observations within its limits.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "shared/fixed/fixed_controller.h"
#include "shared/weights/weights_file.h"

namespace {

using ep::fixed::ControllerWeights;
namespace weights = ep::weights;

ControllerWeights g_weights;  // 35 KB: static, as in the firmware
std::vector<std::uint8_t> g_encoded(weights::kMaxFileSize);

void check_accepted(std::span<const std::uint8_t> file, bool is_signed) {
  const std::size_t size = weights::write_weights(g_weights, is_signed, g_encoded);
  const std::size_t compared = is_signed ? file.size() - weights::kSignatureSize : file.size();
  if (size != file.size() || std::memcmp(g_encoded.data(), file.data(), compared) != 0) {
    std::abort();  // accepted, but not what it encodes to: the reader lost or invented a field
  }
  ep::fixed::ControllerStep step;
  std::int16_t observation[ep::fixed::kMaxInputs];
  for (const std::int16_t value : {std::int16_t(0), std::int16_t(32767), std::int16_t(-32768)}) {
    for (std::int16_t& entry : observation) entry = value;
    ep::fixed::run_controller(g_weights, observation, step);
    for (std::size_t joint = 0; joint < step.torque.size(); ++joint) {
      const int limit = g_weights.actuators[joint].torque_limit;
      if (step.torque[joint] > limit || step.torque[joint] < -limit) std::abort();
    }
  }
}

void put_u32(std::vector<std::uint8_t>& bytes, std::size_t offset, std::uint32_t value) {
  for (std::size_t byte = 0; byte < 4; ++byte) bytes[offset + byte] = std::uint8_t(value >> (8 * byte));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> input(data, size);
  weights::ReadResult result = weights::read_weights(input, nullptr, g_weights);
  if (result.ok()) check_accepted(input, result.signature_present);

  if (size < weights::kHeaderSize + weights::kCrcSize || size > weights::kMaxFileSize) return 0;
  std::vector<std::uint8_t> repaired(data, data + size);
  const bool is_signed = (repaired[10] & weights::kFlagSigned) != 0;
  const std::size_t trailer = weights::kCrcSize + (is_signed ? weights::kSignatureSize : 0);
  if (size < weights::kHeaderSize + trailer) return 0;
  put_u32(repaired, 12, std::uint32_t(size));
  const std::size_t crc_offset = size - trailer;
  put_u32(repaired, crc_offset, ep::util::crc32(std::span(repaired).first(crc_offset)));
  result = weights::read_weights(repaired, nullptr, g_weights);
  if (result.ok()) check_accepted(repaired, is_signed);

  // With a key required: a verifier that rejects everything must never let a file through.
  const weights::SignatureVerifier reject{[](const void*, auto, auto) { return false; }, nullptr};
  if (weights::read_weights(repaired, &reject, g_weights).ok()) std::abort();
  return 0;
}
