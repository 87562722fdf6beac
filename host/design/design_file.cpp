#include "host/common/file_paths.h"
#include "host/design/design_file.h"

#include <cmath>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

#include "host/common/atomic_file.h"
#include "host/common/input_error.h"
#include "host/config/settings.h"

namespace ep {

namespace {

using nlohmann::json;

class Reader {
 public:
  explicit Reader(const std::filesystem::path& path) : path_(path) {}

  [[noreturn]] void fail(const std::string& where, const std::string& message) const {
    throw InputError("design '" + path_.string() + "': " + where + ": " + message);
  }

  void require_keys(const json& object, const std::string& where,
                    const std::set<std::string>& required,
                    const std::set<std::string>& optional) const {
    if (!object.is_object()) fail(where, "expected an object");
    for (const std::string& key : required) {
      if (!object.contains(key)) fail(where, "missing \"" + key + "\"");
    }
    for (const auto& [key, value] : object.items()) {
      if (!required.count(key) && !optional.count(key)) fail(where, "unknown key \"" + key + "\"");
    }
  }

  std::string string_at(const json& object, const std::string& key,
                        const std::string& where) const {
    const json& value = object.at(key);
    if (!value.is_string()) fail(where + "." + key, "expected a string");
    return value.get<std::string>();
  }

  double number(const json& value, const std::string& where) const {
    if (!value.is_number()) fail(where, "expected a number, got " + value.dump());
    const double result = value.get<double>();
    if (!std::isfinite(result)) fail(where, "not a finite number");
    return result;
  }

  std::vector<double> numbers(const json& value, const std::string& where,
                              std::size_t expected_size) const {
    if (!value.is_array()) fail(where, "expected an array of numbers");
    if (expected_size != 0 && value.size() != expected_size) {
      fail(where, "expected " + std::to_string(expected_size) + " values, found " +
                      std::to_string(value.size()));
    }
    std::vector<double> result;
    result.reserve(value.size());
    for (std::size_t index = 0; index < value.size(); ++index) {
      result.push_back(number(value[index], where + "[" + std::to_string(index) + "]"));
    }
    return result;
  }

  template <std::size_t N>
  std::array<double, N> fixed_numbers(const json& value, const std::string& where) const {
    const std::vector<double> values = numbers(value, where, N);
    std::array<double, N> result{};
    std::copy(values.begin(), values.end(), result.begin());
    return result;
  }

  DenseLayer layer(const json& value, const std::string& where) const {
    require_keys(value, where, {"activation", "weights", "bias"}, {});
    DenseLayer result;
    const std::string activation = string_at(value, "activation", where);
    if (!parse_activation(activation, result.activation)) {
      fail(where + ".activation", "expected \"tanh\" or \"identity\", got \"" + activation + "\"");
    }
    const json& weights = value.at("weights");
    if (!weights.is_array() || weights.empty()) {
      fail(where + ".weights", "expected a non-empty array of rows (outputs x inputs)");
    }
    result.outputs = int(weights.size());
    for (std::size_t row = 0; row < weights.size(); ++row) {
      const std::string row_where = where + ".weights[" + std::to_string(row) + "]";
      const std::vector<double> values =
          numbers(weights[row], row_where, row == 0 ? 0 : std::size_t(result.inputs));
      if (row == 0) {
        if (values.empty()) fail(row_where, "a row needs at least one weight");
        result.inputs = int(values.size());
      }
      result.weights.insert(result.weights.end(), values.begin(), values.end());
    }
    result.bias = numbers(value.at("bias"), where + ".bias", std::size_t(result.outputs));
    return result;
  }

  ControllerKind kind(const json& controller) const {
    const std::string text = string_at(controller, "kind", "controller");
    if (text == "embodied") return ControllerKind::embodied;
    if (text == "conventional") return ControllerKind::conventional;
    fail("controller.kind", "expected \"embodied\" or \"conventional\", got \"" + text + "\"");
  }

 private:
  const std::filesystem::path& path_;
};

json parse_json_file(const std::filesystem::path& path) {
  require_input_file("design file", path);
  std::ifstream stream(path);
  if (!stream) throw InputError("design '" + path.string() + "' cannot be opened");
  json document = json::parse(stream, nullptr, /*allow_exceptions=*/false);
  if (document.is_discarded()) {
    // Parse again with exceptions on to get the position of the error.
    stream.clear();
    stream.seekg(0);
    try {
      document = json::parse(stream);
    } catch (const json::parse_error& error) {
      throw InputError("design '" + path.string() + "' is not valid JSON: " + error.what());
    }
  }
  return document;
}

void check_header(const json& document, const Reader& reader) {
  reader.require_keys(document, "top level", {"format", "version", "model", "controller"},
                      {"name", "description", "config", "body", "model_sha256", "training"});
  if (reader.string_at(document, "format", "top level") != "ep-design") {
    reader.fail("format", "expected \"ep-design\"");
  }
  if (!document.at("version").is_number_integer() ||
      document.at("version").get<int>() != kDesignFormatVersion) {
    reader.fail("version", "this program reads version " + std::to_string(kDesignFormatVersion) +
                               ", the file has " + document.at("version").dump());
  }
}

// An optional top-level string; "" when absent.
std::string optional_string(const json& document, const Reader& reader, const char* key) {
  return document.contains(key) ? reader.string_at(document, key, "top level") : std::string();
}

std::string read_model_sha256(const json& document, const Reader& reader) {
  const std::string model_sha256 = optional_string(document, reader, "model_sha256");
  const bool hex = model_sha256.size() == 64 &&
                   model_sha256.find_first_not_of("0123456789abcdef") == std::string::npos;
  if (document.contains("model_sha256") && !hex) {
    reader.fail("model_sha256", "expected 64 lower-case hex digits");
  }
  return model_sha256;
}

// The defaults with the file's "config" applied, validated.
RunConfig read_config(const json& document, const Reader& reader,
                      const std::filesystem::path& path) {
  RunConfig config = default_run_config();
  if (document.contains("config")) {
    apply_config_json(config, document.at("config"), "design '" + path.string() + "': config");
    try {
      validate_run_config(config);
    } catch (const InputError& error) {
      reader.fail("config", error.what());
    }
  }
  return config;
}

MlpController read_controller(const json& controller, const Reader& reader, ControllerKind kind) {
  const json& layers = controller.at("layers");
  if (!layers.is_array() || layers.empty()) {
    reader.fail("controller.layers", "expected a non-empty array of layers");
  }
  std::vector<DenseLayer> dense_layers;
  for (std::size_t index = 0; index < layers.size(); ++index) {
    dense_layers.push_back(
        reader.layer(layers[index], "controller.layers[" + std::to_string(index) + "]"));
  }
  std::optional<MlpController> mlp;
  try {
    mlp.emplace(std::move(dense_layers));
  } catch (const InputError& error) {
    reader.fail("controller", error.what());
  }
  if (mlp->output_size() != controller_output_size(kind)) {
    reader.fail("controller.layers",
                "a " + std::string(controller_kind_name(kind)) + " controller ends in " +
                    std::to_string(controller_output_size(kind)) + " outputs, this one in " +
                    std::to_string(mlp->output_size()));
  }
  return std::move(*mlp);
}

// An embodied design's body; none for a conventional one (which must not have one).
std::optional<body::BodyDesign<double>> read_body(const json& document, const Reader& reader,
                                                  ControllerKind kind) {
  if (kind != ControllerKind::embodied) {
    if (document.contains("body")) reader.fail("body", "a conventional design has no body");
    return std::nullopt;
  }
  if (!document.contains("body")) reader.fail("top level", "an embodied design needs \"body\"");
  const json& body_json = document.at("body");
  reader.require_keys(body_json, "body", {"moment_arm_m", "stiffness", "bias_m"}, {});
  body::BodyDesign<double> body;
  body.moment_arm_m = reader.fixed_numbers<body::kMomentArmCount>(body_json.at("moment_arm_m"),
                                                                  "body.moment_arm_m");
  body.stiffness =
      reader.fixed_numbers<body::kMusclesPerLeg>(body_json.at("stiffness"), "body.stiffness");
  body.bias_m = reader.fixed_numbers<body::kMusclesPerLeg>(body_json.at("bias_m"), "body.bias_m");
  return body;
}

}  // namespace

DesignFile load_design_file(const std::filesystem::path& path) {
  return read_design_document(parse_json_file(path), path);
}

DesignFile read_design_document(const json& document, const std::filesystem::path& path) {
  const Reader reader(path);
  check_header(document, reader);
  std::string name = optional_string(document, reader, "name");
  std::string description = optional_string(document, reader, "description");
  const std::string model_sha256 = read_model_sha256(document, reader);
  const json training = document.contains("training") ? document.at("training") : json();
  const RunConfig config = read_config(document, reader, path);
  const json& controller = document.at("controller");
  reader.require_keys(controller, "controller", {"kind", "layers"}, {});
  const ControllerKind kind = reader.kind(controller);
  MlpController mlp = read_controller(controller, reader, kind);
  std::optional<body::BodyDesign<double>> body = read_body(document, reader, kind);
  return DesignFile{
      path,
      std::move(name),
      std::move(description),
      (path.parent_path() / reader.string_at(document, "model", "top level")).lexically_normal(),
      model_sha256,
      config,
      Design{kind, std::move(mlp), std::move(body)},
      training};
}

void check_model_hash(const DesignFile& file, std::string_view actual_sha256) {
  if (!file.model_sha256.empty() && file.model_sha256 != actual_sha256) {
    throw InputError("design '" + file.path.string() + "' was made for a model with SHA-256 " +
                     file.model_sha256 + ", but '" + file.model_path.string() + "' has " +
                     std::string(actual_sha256) + " (another or an edited model)");
  }
}

json design_file_json(const Design& design, const RunConfig& config,
                      const std::string& model_reference, const std::string& model_sha256,
                      const std::string& name, const std::string& description,
                      const json& training) {
  json layers = json::array();
  for (const DenseLayer& layer : design.controller.layers()) {
    json rows = json::array();
    for (int row = 0; row < layer.outputs; ++row) {
      rows.push_back(std::vector<double>(layer.weights.begin() + row * layer.inputs,
                                         layer.weights.begin() + (row + 1) * layer.inputs));
    }
    layers.push_back({{"activation", activation_name(layer.activation)},
                      {"weights", rows},
                      {"bias", layer.bias}});
  }
  json document = {
      {"format", "ep-design"},
      {"version", kDesignFormatVersion},
      {"name", name},
      {"description", description},
      {"model", model_reference},
      {"model_sha256", model_sha256},
      {"config", run_config_to_json(config)},
      {"controller", {{"kind", controller_kind_name(design.kind)}, {"layers", layers}}}};
  if (!training.is_null()) document["training"] = training;
  if (design.body) {
    document["body"] = {{"moment_arm_m", design.body->moment_arm_m},
                        {"stiffness", design.body->stiffness},
                        {"bias_m", design.body->bias_m}};
  }
  return document;
}

void write_design_file(const std::filesystem::path& path, const Design& design,
                       const RunConfig& config, const std::filesystem::path& model_path,
                       const std::string& model_sha256, const std::string& name,
                       const std::string& description, const json& training) {
  const std::filesystem::path folder =
      path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  std::error_code error;
  std::filesystem::path reference = std::filesystem::relative(
      std::filesystem::absolute(model_path), std::filesystem::absolute(folder), error);
  if (error || reference.empty()) reference = std::filesystem::absolute(model_path);
  const json document = design_file_json(design, config, reference.string(), model_sha256, name,
                                         description, training);
  write_file_atomically(path, document.dump(2) + "\n");
}

}  // namespace ep
