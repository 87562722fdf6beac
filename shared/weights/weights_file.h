// The controller weights file (.epw): what the exporter writes and the firmware loads. The
// format is specified in docs/weights-format.md; this header is its one implementation, used by
// the host (write, inspect) and the target (read).
//
// Layout, little-endian, offsets in bytes:
//   0   magic 89 45 50 57 0D 0A 1A 0A ("\x89EPW\r\n\x1a\n": catches text-mode transfers)
//   8   u16 format version (2)          10  u16 flags (bit 0: signed)
//   12  u32 file size, bytes            16  u8 mode (0 physical, 1 emulated, 2 direct)
//   17  u8 layer count (1..4)           18  u8 input count (12..16)   19  u8 joint count (6)
//   20  u32 control period [us]         24  model SHA-256 (32)        56  config SHA-256 (32)
//   88  input scale                     96  torque scale              (scale: i32 significand,
//   104 6 x actuator: u8 CAN id, i8 direction, i16 torque limit,        i32 exponent)
//       i16 position min, i16 position max, f32 no-load speed [rad/s]
//   176 layers, each: u16 inputs, u16 outputs, u8 activation, 3 zero bytes, weight scale,
//       output scale, requantizer (i32 multiplier, i32 shift), i16 weights[outputs x inputs],
//       i32 bias[outputs]
//   then, modes physical and emulated: body: scales of moment arm, stiffness, extension,
//       stretch, force; i16 moment arm[14], i16 stiffness[10], i32 bias[10]; requantizers
//       extension, stretch, tension, torque
//   then u32 CRC-32 of every byte before it; then, when signed, the 64-byte Ed25519 signature
//   of every byte before it (header to CRC).
//
// The reader checks, in this order: size, magic, version, flags, declared size, CRC, the
// signature (when the caller requires one), then every field against its range and the shapes
// against each other. It never reads outside the buffer and never trusts a count before
// checking it, so any byte string gives either valid weights or one specific error.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <span>

#include "shared/fixed/controller_weights.h"
#include "shared/util/crc32.h"
#include "shared/util/little_endian.h"

namespace ep::weights {

inline constexpr std::array<std::uint8_t, 8> kMagic = {0x89, 'E', 'P', 'W', '\r', '\n', 0x1A, '\n'};
// 2: the actuators carry the no-load speed (format 1 files are refused: re-export them).
inline constexpr std::uint16_t kFormatVersion = 2;
inline constexpr std::uint16_t kFlagSigned = 1;
inline constexpr std::size_t kSignatureSize = 64;
inline constexpr std::size_t kCrcSize = 4;
inline constexpr std::size_t kActuatorSize = 12;
inline constexpr std::size_t kHeaderSize = 104 + robot::kActuatedJointCount * kActuatorSize;
inline constexpr std::size_t kLayerHeaderSize = 32;
inline constexpr std::size_t kBodySize =
    5 * 8 + 2 * body::kMomentArmCount + 2 * body::kMusclesPerLeg + 4 * body::kMusclesPerLeg + 4 * 8;
inline constexpr std::size_t kMaxFileSize =
    kHeaderSize +
    fixed::kMaxLayers * (kLayerHeaderSize + 2 * fixed::kMaxLayerWidth * fixed::kMaxLayerWidth +
                         4 * fixed::kMaxLayerWidth) +
    kBodySize + kCrcSize + kSignatureSize;
// Control periods a file may ask for: 0.1 ms .. 1 s.
inline constexpr std::uint32_t kMinControlPeriodUs = 100;
inline constexpr std::uint32_t kMaxControlPeriodUs = 1000000;

enum class ReadError : std::uint8_t {
  none,
  too_short,            // shorter than the fixed header
  bad_magic,            // not a weights file
  unsupported_version,  // another format version
  unknown_flags,        // flag bits this version does not define
  truncated,            // fewer bytes than the header declares
  trailing_bytes,       // more bytes than the header declares
  bad_crc,              // corrupted
  unsigned_file,        // a key is required and the file carries no signature
  bad_signature,        // the signature does not verify with the required key
  bad_mode,
  bad_shape,  // layer count, widths, chaining, input or joint count
  bad_activation,
  bad_scale,  // a tensor scale outside its normalized range
  bad_requantizer,
  bad_actuator,  // CAN id, direction, torque limit, joint range or no-load speed
  bad_control_period,
  bad_layout,  // reserved bytes set, or the fields do not end at the CRC
};

constexpr const char* read_error_message(ReadError error) {
  switch (error) {
    case ReadError::none:
      return "valid";
    case ReadError::too_short:
      return "too short to be a weights file";
    case ReadError::bad_magic:
      return "not a weights file (bad magic)";
    case ReadError::unsupported_version:
      return "unsupported format version";
    case ReadError::unknown_flags:
      return "unknown flag bits";
    case ReadError::truncated:
      return "truncated: fewer bytes than the header declares";
    case ReadError::trailing_bytes:
      return "more bytes than the header declares";
    case ReadError::bad_crc:
      return "CRC mismatch: the file is corrupted";
    case ReadError::unsigned_file:
      return "not signed, and a signing key is required";
    case ReadError::bad_signature:
      return "signature does not verify with the given key";
    case ReadError::bad_mode:
      return "unknown controller mode";
    case ReadError::bad_shape:
      return "controller shape out of range or layers do not chain";
    case ReadError::bad_activation:
      return "unknown activation";
    case ReadError::bad_scale:
      return "tensor scale out of range";
    case ReadError::bad_requantizer:
      return "requantizer out of range";
    case ReadError::bad_actuator:
      return "bad actuator map (CAN id, direction, torque limit, range or no-load speed)";
    case ReadError::bad_control_period:
      return "control period out of range";
    case ReadError::bad_layout:
      return "fields do not match the layout";
  }
  return "unknown error";
}

struct ReadResult {
  ReadError error = ReadError::none;
  std::uint32_t offset = 0;   // byte where the problem was found
  std::uint16_t version = 0;  // the file's format version, once the magic matched
  bool signature_present = false;
  bool signature_verified = false;
  constexpr bool ok() const { return error == ReadError::none; }
};

// The problem in words into `out` (NUL-terminated): the error, the byte, and for another format
// version the one found and the one this reader reads.
inline void describe_read_result(const ReadResult& result, std::span<char> out) {
  if (out.empty()) return;
  if (result.error == ReadError::unsupported_version) {
    std::snprintf(out.data(), out.size(),
                  "unsupported format version %u (this program reads version %u: export the "
                  "design again with ep export)",
                  unsigned(result.version), unsigned(kFormatVersion));
  } else {
    std::snprintf(out.data(), out.size(), "%s (byte %u)", read_error_message(result.error),
                  unsigned(result.offset));
  }
}

// Checks an Ed25519 signature with a key it holds; the platform supplies it (the host and
// the Linux firmware use libsodium), so this header needs no crypto library.
struct SignatureVerifier {
  bool (*verify)(const void* context, std::span<const std::uint8_t> message,
                 std::span<const std::uint8_t, kSignatureSize> signature) = nullptr;
  const void* context = nullptr;
};

namespace detail {

inline void put_scale(util::LittleEndianWriter& writer, const fixed::TensorScale& scale) {
  writer.put(scale.significand);
  writer.put(scale.exponent);
}

inline void put_requantizer(util::LittleEndianWriter& writer,
                            const fixed::Requantizer& requantizer) {
  writer.put(requantizer.multiplier);
  writer.put(requantizer.shift);
}

inline fixed::TensorScale get_scale(util::LittleEndianReader& reader) {
  fixed::TensorScale scale{};
  scale.significand = reader.get<std::int32_t>();
  scale.exponent = reader.get<std::int32_t>();
  return scale;
}

inline fixed::Requantizer get_requantizer(util::LittleEndianReader& reader) {
  fixed::Requantizer requantizer{};
  requantizer.multiplier = reader.get<std::int32_t>();
  requantizer.shift = reader.get<std::int32_t>();
  return requantizer;
}

// The mode byte: 0 physical and 1 emulated muscles (muscle forces), 2 direct (joint torques).
inline constexpr std::uint8_t kModeDirect = 2;

constexpr std::uint8_t mode_byte(const fixed::ControllerWeights& weights) {
  return weights.has_body() ? std::uint8_t(weights.muscles) : kModeDirect;
}

}  // namespace detail

// Bytes of the file for `weights` (valid shapes assumed), with or without a signature.
constexpr std::size_t encoded_size(const fixed::ControllerWeights& weights, bool is_signed) {
  std::size_t size = kHeaderSize;
  for (int index = 0; index < weights.layer_count && index < fixed::kMaxLayers; ++index) {
    const fixed::QuantizedLayer& layer = weights.layers[std::size_t(index)];
    size += kLayerHeaderSize + 2 * std::size_t(layer.outputs) * layer.inputs + 4 * layer.outputs;
  }
  if (weights.has_body()) size += kBodySize;
  return size + kCrcSize + (is_signed ? kSignatureSize : 0);
}

namespace detail {

// The file in the order it is laid out (the header comment above); read_weights reads it back
// in the same stages.
inline void put_header(util::LittleEndianWriter& writer, const fixed::ControllerWeights& weights,
                       bool is_signed, std::size_t size) {
  writer.put_bytes(kMagic);
  writer.put(kFormatVersion);
  writer.put(std::uint16_t(is_signed ? kFlagSigned : 0));
  writer.put(std::uint32_t(size));
  writer.put(mode_byte(weights));
  writer.put(weights.layer_count);
  writer.put(weights.input_count);
  writer.put(std::uint8_t(robot::kActuatedJointCount));
  writer.put(weights.control_period_us);
  writer.put_bytes(weights.model_sha256);
  writer.put_bytes(weights.config_sha256);
  put_scale(writer, weights.input_scale);
  put_scale(writer, weights.torque_scale);
}

inline void put_actuator(util::LittleEndianWriter& writer, const fixed::JointActuator& actuator) {
  writer.put(actuator.can_id);
  writer.put(actuator.direction);
  writer.put(actuator.torque_limit);
  writer.put(actuator.position_min);
  writer.put(actuator.position_max);
  writer.put(std::bit_cast<std::uint32_t>(actuator.no_load_speed_rad_s));
}

inline void put_layer(util::LittleEndianWriter& writer, const fixed::QuantizedLayer& layer) {
  writer.put(layer.inputs);
  writer.put(layer.outputs);
  writer.put(std::uint8_t(layer.activation));
  for (int pad = 0; pad < 3; ++pad) writer.put(std::uint8_t(0));
  put_scale(writer, layer.weight_scale);
  put_scale(writer, layer.output_scale);
  put_requantizer(writer, layer.requantizer);
  for (std::size_t item = 0; item < std::size_t(layer.outputs) * layer.inputs; ++item) {
    writer.put(layer.weights[item]);
  }
  for (std::size_t item = 0; item < layer.outputs; ++item) writer.put(layer.bias[item]);
}

inline void put_body(util::LittleEndianWriter& writer, const fixed::QuantizedBody& body) {
  for (const fixed::TensorScale& scale :
       {body.moment_arm_scale, body.stiffness_scale, body.extension_scale, body.stretch_scale,
        body.force_scale}) {
    put_scale(writer, scale);
  }
  for (const std::int16_t value : body.moment_arm) writer.put(value);
  for (const std::int16_t value : body.stiffness) writer.put(value);
  for (const std::int32_t value : body.bias) writer.put(value);
  for (const fixed::Requantizer& requantizer :
       {body.extension, body.stretch, body.tension, body.torque}) {
    put_requantizer(writer, requantizer);
  }
}

}  // namespace detail

// Writes the file into `out`: header to CRC, and with `is_signed` the signed flag and room for
// the signature, which the caller fills: the last kSignatureSize bytes, an Ed25519 signature of
// every byte before them. Returns the file size, or 0 when `out` is too small.
inline std::size_t write_weights(const fixed::ControllerWeights& weights, bool is_signed,
                                 std::span<std::uint8_t> out) {
  const std::size_t size = encoded_size(weights, is_signed);
  if (out.size() < size) return 0;
  util::LittleEndianWriter writer(out.first(size));
  detail::put_header(writer, weights, is_signed, size);
  for (const fixed::JointActuator& actuator : weights.actuators)
    detail::put_actuator(writer, actuator);
  for (int index = 0; index < weights.layer_count; ++index) {
    detail::put_layer(writer, weights.layers[std::size_t(index)]);
  }
  if (weights.has_body()) detail::put_body(writer, weights.body);
  const std::size_t crc_offset = writer.position();
  writer.put(util::crc32(out.first(crc_offset)));
  return writer.overflowed() ? 0 : size;
}

namespace detail {

// What a reading stage found wrong, and where; error none: the stage passed.
struct ReadProblem {
  ReadError error = ReadError::none;
  std::size_t offset = 0;
  constexpr explicit operator bool() const { return error != ReadError::none; }
};

// The envelope: magic, size, CRC, version, flags and signature, in the order that names a
// problem best. The CRC is checked before the version, so a flipped bit in the version field is
// corruption, not another format (every version has this envelope). Fills result's version and
// signature fields and `crc_offset`.
inline ReadProblem read_envelope(std::span<const std::uint8_t> file,
                                 const SignatureVerifier* verifier, ReadResult& result,
                                 std::size_t& crc_offset) {
  if (file.size() < kHeaderSize) {
    if (file.size() >= kMagic.size() && !std::equal(kMagic.begin(), kMagic.end(), file.begin())) {
      return {ReadError::bad_magic, 0};
    }
    return {ReadError::too_short, file.size()};
  }
  util::LittleEndianReader header(file);
  std::array<std::uint8_t, 8> magic{};
  header.get_bytes(magic);
  if (magic != kMagic) return {ReadError::bad_magic, 0};
  const auto version = header.get<std::uint16_t>();
  const auto flags = header.get<std::uint16_t>();
  const bool is_signed = (flags & kFlagSigned) != 0;
  const auto declared_size = header.get<std::uint32_t>();
  if (file.size() < declared_size) return {ReadError::truncated, file.size()};
  if (file.size() > declared_size) return {ReadError::trailing_bytes, declared_size};
  const std::size_t trailer = kCrcSize + (is_signed ? kSignatureSize : 0);
  if (declared_size < kHeaderSize + trailer) return {ReadError::bad_layout, 12};
  crc_offset = declared_size - trailer;
  util::LittleEndianReader crc_reader(file.subspan(crc_offset, kCrcSize));
  if (crc_reader.get<std::uint32_t>() != util::crc32(file.first(crc_offset))) {
    return {ReadError::bad_crc, crc_offset};
  }
  result.version = version;
  if (version != kFormatVersion) return {ReadError::unsupported_version, 8};
  if ((flags & ~kFlagSigned) != 0) return {ReadError::unknown_flags, 10};
  result.signature_present = is_signed;
  if (verifier == nullptr) return {};
  if (!is_signed) return {ReadError::unsigned_file, 10};
  const std::size_t signed_size = crc_offset + kCrcSize;
  if (verifier->verify == nullptr ||
      !verifier->verify(verifier->context, file.first(signed_size),
                        file.subspan(signed_size).first<kSignatureSize>())) {
    return {ReadError::bad_signature, signed_size};
  }
  result.signature_verified = true;
  return {};
}

// From the mode byte (offset 16) to the torque scale.
inline ReadProblem read_header(util::LittleEndianReader& reader,
                               fixed::ControllerWeights& weights) {
  reader.skip(16);  // magic, version, flags, size: the envelope's
  const auto mode = reader.get<std::uint8_t>();
  if (mode > kModeDirect) return {ReadError::bad_mode, 16};
  weights.output = mode == kModeDirect ? fixed::ControllerOutput::joint_torques
                                       : fixed::ControllerOutput::muscle_forces;
  if (weights.has_body()) weights.muscles = body::MuscleRealization(mode);
  weights.layer_count = reader.get<std::uint8_t>();
  weights.input_count = reader.get<std::uint8_t>();
  const auto joint_count = reader.get<std::uint8_t>();
  if (weights.layer_count < 1 || weights.layer_count > fixed::kMaxLayers) {
    return {ReadError::bad_shape, 17};
  }
  if (weights.input_count < 2 * robot::kActuatedJointCount ||
      weights.input_count > fixed::kMaxInputs) {
    return {ReadError::bad_shape, 18};
  }
  if (joint_count != robot::kActuatedJointCount) return {ReadError::bad_shape, 19};
  weights.control_period_us = reader.get<std::uint32_t>();
  if (weights.control_period_us < kMinControlPeriodUs ||
      weights.control_period_us > kMaxControlPeriodUs) {
    return {ReadError::bad_control_period, 20};
  }
  reader.get_bytes(weights.model_sha256);
  reader.get_bytes(weights.config_sha256);
  weights.input_scale = get_scale(reader);
  if (!fixed::valid_scale(weights.input_scale)) return {ReadError::bad_scale, 88};
  weights.torque_scale = get_scale(reader);
  if (!fixed::valid_scale(weights.torque_scale)) return {ReadError::bad_scale, 96};
  return {};
}

// Joint `joint`'s actuator; its CAN id must differ from the joints' before it.
inline ReadProblem read_actuator(util::LittleEndianReader& reader,
                                 fixed::ControllerWeights& weights, std::size_t joint) {
  const std::size_t offset = reader.position();
  fixed::JointActuator& actuator = weights.actuators[joint];
  actuator.can_id = reader.get<std::uint8_t>();
  actuator.direction = reader.get<std::int8_t>();
  actuator.torque_limit = reader.get<std::int16_t>();
  actuator.position_min = reader.get<std::int16_t>();
  actuator.position_max = reader.get<std::int16_t>();
  actuator.no_load_speed_rad_s = std::bit_cast<float>(reader.get<std::uint32_t>());
  bool duplicate = false;
  for (std::size_t other = 0; other < joint; ++other) {
    duplicate = duplicate || weights.actuators[other].can_id == actuator.can_id;
  }
  if (actuator.can_id < 1 || actuator.can_id > 127 || duplicate ||
      (actuator.direction != 1 && actuator.direction != -1) || actuator.torque_limit <= 0 ||
      actuator.position_min >= actuator.position_max ||
      !(actuator.no_load_speed_rad_s > 0.0f && actuator.no_load_speed_rad_s < 1e6f)) {
    return {ReadError::bad_actuator, offset};
  }
  return {};
}

// Layer `index`, whose inputs must be `previous_outputs`; the last one gives the controller's
// outputs.
inline ReadProblem read_layer(util::LittleEndianReader& reader, fixed::ControllerWeights& weights,
                              int index, int previous_outputs) {
  const std::size_t offset = reader.position();
  fixed::QuantizedLayer& layer = weights.layers[std::size_t(index)];
  layer.inputs = reader.get<std::uint16_t>();
  layer.outputs = reader.get<std::uint16_t>();
  const bool last = index + 1 == weights.layer_count;
  if (reader.exhausted()) return {ReadError::bad_layout, offset};
  if (layer.inputs != previous_outputs || layer.outputs < 1 ||
      layer.outputs > fixed::kMaxLayerWidth || (last && layer.outputs != weights.output_count())) {
    return {ReadError::bad_shape, offset};
  }
  const auto activation = reader.get<std::uint8_t>();
  if (activation > std::uint8_t(fixed::LayerActivation::tanh)) {
    return {ReadError::bad_activation, offset + 4};
  }
  layer.activation = fixed::LayerActivation(activation);
  for (int pad = 0; pad < 3; ++pad) {
    if (reader.get<std::uint8_t>() != 0) return {ReadError::bad_layout, offset + 5};
  }
  layer.weight_scale = get_scale(reader);
  layer.output_scale = get_scale(reader);
  if (!fixed::valid_scale(layer.weight_scale) || !fixed::valid_scale(layer.output_scale)) {
    return {ReadError::bad_scale, offset + 8};
  }
  layer.requantizer = get_requantizer(reader);
  if (!fixed::valid_requantizer(layer.requantizer)) {
    return {ReadError::bad_requantizer, offset + 24};
  }
  for (std::size_t item = 0; item < std::size_t(layer.outputs) * layer.inputs; ++item) {
    layer.weights[item] = reader.get<std::int16_t>();
  }
  for (std::size_t item = 0; item < layer.outputs; ++item) {
    layer.bias[item] = reader.get<std::int32_t>();
  }
  if (reader.exhausted()) return {ReadError::bad_layout, reader.position()};
  return {};
}

inline ReadProblem read_body(util::LittleEndianReader& reader, fixed::QuantizedBody& body) {
  const std::size_t offset = reader.position();
  for (fixed::TensorScale* scale :
       {&body.moment_arm_scale, &body.stiffness_scale, &body.extension_scale, &body.stretch_scale,
        &body.force_scale}) {
    *scale = get_scale(reader);
    if (!reader.exhausted() && !fixed::valid_scale(*scale)) {
      return {ReadError::bad_scale, reader.position() - 8};
    }
  }
  for (std::int16_t& value : body.moment_arm) value = reader.get<std::int16_t>();
  for (std::int16_t& value : body.stiffness) value = reader.get<std::int16_t>();
  for (std::int32_t& value : body.bias) value = reader.get<std::int32_t>();
  for (fixed::Requantizer* requantizer :
       {&body.extension, &body.stretch, &body.tension, &body.torque}) {
    *requantizer = get_requantizer(reader);
    if (!reader.exhausted() && !fixed::valid_requantizer(*requantizer)) {
      return {ReadError::bad_requantizer, reader.position() - 8};
    }
  }
  if (reader.exhausted()) return {ReadError::bad_layout, offset};
  return {};
}

}  // namespace detail

// Reads and checks a whole file, in the writer's stages: the envelope (magic, size, CRC,
// version, flags, signature), then, only from the checked region before the CRC, the header,
// the actuators, each layer and the body, and that the fields end at the CRC. `verifier`: when
// given, the file must carry a signature that it accepts. On any error `out` holds no usable
// controller.
inline ReadResult read_weights(std::span<const std::uint8_t> file,
                               const SignatureVerifier* verifier, fixed::ControllerWeights& out) {
  out = fixed::ControllerWeights{};  // parsed in place: the firmware's stack is small
  ReadResult result;
  const auto fail = [&](const detail::ReadProblem& problem) {
    out = fixed::ControllerWeights{};
    result.error = problem.error;
    result.offset = std::uint32_t(problem.offset);
    return result;
  };
  std::size_t crc_offset = 0;
  if (const detail::ReadProblem problem =
          detail::read_envelope(file, verifier, result, crc_offset)) {
    return fail(problem);
  }
  fixed::ControllerWeights& weights = out;
  weights.format_version = result.version;
  util::LittleEndianReader reader(file.first(crc_offset));
  if (const detail::ReadProblem problem = detail::read_header(reader, weights))
    return fail(problem);
  for (std::size_t joint = 0; joint < weights.actuators.size(); ++joint) {
    if (const detail::ReadProblem problem = detail::read_actuator(reader, weights, joint)) {
      return fail(problem);
    }
  }
  int previous_outputs = weights.input_count;
  for (int index = 0; index < weights.layer_count; ++index) {
    if (const detail::ReadProblem problem =
            detail::read_layer(reader, weights, index, previous_outputs)) {
      return fail(problem);
    }
    previous_outputs = weights.layers[std::size_t(index)].outputs;
  }
  if (weights.has_body()) {
    if (const detail::ReadProblem problem = detail::read_body(reader, weights.body)) {
      return fail(problem);
    }
  }
  if (reader.exhausted() || reader.position() != crc_offset) {
    return fail({ReadError::bad_layout, reader.position()});
  }
  // The network's output feeds the torque stage directly (direct) or as muscle force.
  const fixed::TensorScale& output_scale =
      weights.layers[std::size_t(weights.layer_count - 1)].output_scale;
  if (output_scale != (weights.has_body() ? weights.body.force_scale : weights.torque_scale)) {
    return fail({ReadError::bad_scale, kHeaderSize});
  }
  return result;
}

}  // namespace ep::weights
