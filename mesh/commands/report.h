// The report every imc-mesh command prints: "key: value" lines, or one JSON object
// with the same keys in the same order (--json). Lists (violations, warnings) come
// after the single values: one line per item, or one JSON array. Plain values; not on
// the replicated path.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace imc::mesh::commands {

class Report {
 public:
  // A number or other JSON literal, printed as it is.
  void add(const std::string& key, std::uint64_t value);
  void add_raw(const std::string& key, std::string text);
  // A string, quoted and escaped in JSON.
  void add_text(const std::string& key, std::string text);
  void add_list(const std::string& key, std::vector<std::string> items);
  // "key: value\n" lines, or "{...}\n".
  [[nodiscard]] std::string text(bool json) const;

 private:
  struct Item {
    std::string key;
    std::string text;
    bool is_string;
  };
  std::vector<Item> items_;
  std::vector<std::pair<std::string, std::vector<std::string>>> lists_;
};

}  // namespace imc::mesh::commands
