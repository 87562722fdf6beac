#include "tests/support/output_keys.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ep::test {
namespace {

constexpr const char* kNoUnit = "—";
constexpr const char* kUnitBeside = "as `unit`";

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(' ');
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(' ') - first + 1);
}

// The cells of a Markdown table row "| a | b |".
std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> result;
  std::size_t start = 1;
  while (start < line.size()) {
    const std::size_t end = line.find(" |", start);
    if (end == std::string::npos) break;
    result.push_back(trim(line.substr(start, end - start)));
    start = end + 2;
  }
  return result;
}

// The first `code` span of a cell.
std::string code_of(const std::string& cell) {
  const std::size_t open = cell.find('`');
  const std::size_t close = open == std::string::npos ? open : cell.find('`', open + 1);
  if (close == std::string::npos) return "";
  return cell.substr(open + 1, close - open - 1);
}

std::set<std::string> split_files(const std::string& cell) {
  std::set<std::string> files;
  std::istringstream stream(cell);
  std::string file;
  while (std::getline(stream, file, ',')) files.insert(trim(file));
  return files;
}

bool ends_with(const std::string& text, const std::string& ending) {
  return text.size() >= ending.size() &&
         text.compare(text.size() - ending.size(), ending.size(), ending) == 0;
}

struct Walk {
  const OutputKeyList& list;
  const std::string& file;
  SeenKeys& seen;
  std::vector<std::string> problems;

  // Every leaf under a key with a unit is a number (or null: none).
  void check_quantity(const nlohmann::json& value, const std::string& path) {
    if (value.is_object() || value.is_array()) {
      for (const auto& [key, item] : value.items()) check_quantity(item, path + "." + key);
    } else if (!value.is_number() && !value.is_null()) {
      problems.push_back(path + ": holds " + value.dump() + " where the unit says a quantity");
    }
  }

  void check_settings(const nlohmann::json& config, const std::string& path) {
    if (!config.is_object()) {
      problems.push_back(path + ": the settings are not an object");
      return;
    }
    for (const auto& [group, names] : config.items()) {
      if (!names.is_object()) {
        problems.push_back(path + "." + group + ": not a settings group");
        continue;
      }
      for (const auto& [name, value] : names.items()) {
        if (!list.settings.count(group + "." + name)) {
          problems.push_back(path + "." + group + "." + name + ": no such setting");
        }
      }
    }
  }

  void walk(const nlohmann::json& value, const std::string& path) {
    if (value.is_array()) {
      for (const nlohmann::json& item : value) walk(item, path + "[]");
      return;
    }
    if (!value.is_object()) return;
    for (const auto& [key, item] : value.items()) {
      const std::string at = path + "." + key;
      if (list.model_names.count(key)) {
        walk(item, at);
        continue;
      }
      if (key == "config") {
        check_settings(item, at);
        seen.insert({key, file});
        continue;
      }
      const auto found = list.keys.find(key);
      if (found == list.keys.end()) {
        problems.push_back(at + ": '" + key + "' is not in docs/output-keys.md");
      } else {
        seen.insert({key, file});
        if (!found->second.files.count(file)) {
          problems.push_back(at + ": '" + key + "' is not listed for " + file);
        }
        if (found->second.unit != kNoUnit) check_quantity(item, at);
      }
      walk(item, at);
    }
  }
};

}  // namespace

OutputKeyList read_output_key_list(const std::filesystem::path& page) {
  std::ifstream input(page);
  if (!input) throw std::runtime_error("cannot read " + page.string());
  OutputKeyList list;
  std::string section;
  std::string line;
  int number = 0;
  const std::string names_mark = "<!-- model names:";
  while (std::getline(input, line)) {
    ++number;
    const std::string where = page.string() + ":" + std::to_string(number);
    if (line.rfind("## ", 0) == 0) {
      section = line.substr(3);
      continue;
    }
    if (line.rfind(names_mark, 0) == 0) {
      std::istringstream names(line.substr(names_mark.size()));
      std::string name;
      while (names >> name && name != "-->") list.model_names.insert(name);
      continue;
    }
    if (line.rfind("| ", 0) != 0 || line.rfind("|---", 0) == 0) continue;
    const std::vector<std::string> row = cells(line);
    if (section == "The files" && row.size() == 2 && row[0] != "file") {
      list.files.insert(row[0]);
    } else if (section == "Units" && row.size() == 2 && row[0] != "ending") {
      const std::string ending = code_of(row[0]);
      if (ending.empty()) throw std::runtime_error(where + ": no `ending` in the row");
      list.unit_of_ending[ending] = row[1];
    } else if (section == "Keys" && row[0] != "key") {
      if (row.size() != 4) throw std::runtime_error(where + ": a key row has four cells");
      const std::string key = code_of(row[0]);
      if (key.empty()) throw std::runtime_error(where + ": no `key` in the row");
      if (!list.keys.emplace(key, OutputKey{row[1], split_files(row[2])}).second) {
        throw std::runtime_error(where + ": '" + key + "' is listed twice");
      }
    }
  }
  if (list.keys.empty() || list.files.empty() || list.unit_of_ending.empty() ||
      list.model_names.empty()) {
    throw std::runtime_error(page.string() + " lacks its files, units, keys or model names");
  }
  return list;
}

std::string unit_of_name(const OutputKeyList& list, const std::string& key) {
  std::string unit = kNoUnit;
  std::size_t longest = 0;
  for (const auto& [ending, ending_unit] : list.unit_of_ending) {
    // "_ticks" also names a bare "ticks".
    const bool matches = ends_with(key, ending) || key == ending.substr(1);
    if (matches && ending.size() > longest) {
      unit = ending_unit;
      longest = ending.size();
    }
  }
  return unit;
}

std::vector<std::string> output_key_list_problems(const OutputKeyList& list) {
  std::vector<std::string> problems;
  for (const auto& [key, entry] : list.keys) {
    const std::string by_name = unit_of_name(list, key);
    const bool beside = by_name == kNoUnit && entry.unit == kUnitBeside;
    if (entry.unit != by_name && !beside) {
      problems.push_back("'" + key + "' is listed in " + entry.unit + ", its name says " + by_name);
    }
    for (const std::string& file : entry.files) {
      if (!list.files.count(file)) {
        problems.push_back("'" + key + "' names the file '" + file + "', not in the files table");
      }
    }
    if (entry.files.empty()) problems.push_back("'" + key + "' names no file");
  }
  return problems;
}

std::vector<std::string> output_key_problems(const nlohmann::json& document,
                                             const std::string& file, const OutputKeyList& list,
                                             SeenKeys& seen) {
  Walk walk{list, file, seen, {}};
  if (!list.files.count(file)) {
    walk.problems.push_back("'" + file + "' is not a file of docs/output-keys.md");
    return walk.problems;
  }
  walk.walk(document, "");
  return walk.problems;
}

std::vector<std::string> unseen_output_keys(const OutputKeyList& list,
                                            const std::set<std::string>& files,
                                            const SeenKeys& seen) {
  std::vector<std::string> unseen;
  for (const auto& [key, entry] : list.keys) {
    for (const std::string& file : entry.files) {
      if (files.count(file) && !seen.count({key, file})) unseen.push_back(key + " in " + file);
    }
  }
  return unseen;
}

}  // namespace ep::test
