// "name=value,name=value" option lists (mofa train --weights, --size).
#pragma once

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

namespace mofa {

// Splits `text` at commas into (name, value) pairs; false with *error
// "WHAT: expected name=value, got 'ITEM'" for an item without '=' or with an
// empty value. Names and values are checked by the caller.
inline bool split_assignments(const std::string& text, const char* what,
                              std::vector<std::pair<std::string, std::string>>* out, std::string* error) {
  out->clear();
  size_t at = 0;
  while (at <= text.size()) {
    const size_t comma = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, comma - at);
    at = comma + 1;
    const size_t eq = item.find('=');
    if (eq == std::string::npos || eq + 1 == item.size()) {
      *error = std::string(what) + ": expected name=value, got '" + item + "'";
      return false;
    }
    out->emplace_back(item.substr(0, eq), item.substr(eq + 1));
  }
  return true;
}

}  // namespace mofa
