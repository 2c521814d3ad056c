#include "mesh/commands/report.h"

#include "base/json.h"

namespace imc::mesh::commands {

using base::json_string;

void Report::add(const std::string& key, std::uint64_t value) {
  add_raw(key, std::to_string(value));
}

void Report::add_raw(const std::string& key, std::string text) {
  items_.push_back({key, std::move(text), false});
}

void Report::add_text(const std::string& key, std::string text) {
  items_.push_back({key, std::move(text), true});
}

void Report::add_list(const std::string& key, std::vector<std::string> items) {
  lists_.emplace_back(key, std::move(items));
}

std::string Report::text(bool json) const {
  std::string out;
  if (!json) {
    for (const Item& i : items_) out.append(i.key).append(": ").append(i.text).append("\n");
    for (const auto& [key, list] : lists_) {
      for (const std::string& s : list) out.append(key).append(": ").append(s).append("\n");
    }
    return out;
  }
  out = "{";
  bool first = true;
  auto next_key = [&](const std::string& key) {
    if (!first) out += ',';
    first = false;
    out += json_string(key);
    out += ':';
  };
  for (const Item& i : items_) {
    next_key(i.key);
    out += i.is_string ? json_string(i.text) : i.text;
  }
  for (const auto& [key, list] : lists_) {
    next_key(key);
    out += '[';
    for (std::size_t k = 0; k < list.size(); ++k) {
      if (k > 0) out += ',';
      out += json_string(list[k]);
    }
    out += ']';
  }
  return out + "}\n";
}

}  // namespace imc::mesh::commands
