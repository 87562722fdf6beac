// The list of every JSON key the programs write (docs/output-keys.md), read from its tables, and
// the check of a written file against it: each key listed, listed for that file, its unit the
// one its name ends in, and numbers where the unit says a quantity.
#pragma once

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace ep::test {

struct OutputKey {
  std::string unit;             // "—" for none, "as `unit`" for the unit beside it
  std::set<std::string> files;  // labels of the page's "The files" table
};

struct OutputKeyList {
  std::map<std::string, OutputKey> keys;
  std::map<std::string, std::string> unit_of_ending;  // "_n_per_mm" -> "N/mm"
  std::set<std::string> files;                        // every file label
  std::set<std::string> model_names;                  // joints and links used as keys
  std::set<std::string> settings;                     // "group.name" of every setting
};

// Reads the page's tables; throws std::runtime_error naming the line it cannot read.
OutputKeyList read_output_key_list(const std::filesystem::path& page);

// The unit `key`'s name gives by its longest ending ("—" when it has none).
std::string unit_of_name(const OutputKeyList& list, const std::string& key);

// The list's own problems: a key whose unit is not the one its name ends in, or whose file is
// not one of the files.
std::vector<std::string> output_key_list_problems(const OutputKeyList& list);

// (key, file label) pairs met in written files.
using SeenKeys = std::set<std::pair<std::string, std::string>>;

// The problems of `document`, written as `file` (a file label): each as "PATH: what". Every
// listed key met goes into `seen` with `file`.
std::vector<std::string> output_key_problems(const nlohmann::json& document,
                                             const std::string& file, const OutputKeyList& list,
                                             SeenKeys& seen);

// The listed (key, file) pairs for `files` that `seen` lacks: what the written files never
// showed, as "KEY in FILE".
std::vector<std::string> unseen_output_keys(const OutputKeyList& list,
                                            const std::set<std::string>& files,
                                            const SeenKeys& seen);

}  // namespace ep::test
