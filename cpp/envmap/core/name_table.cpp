#include "envmap/core/name_table.h"

#include <algorithm>
#include <limits>

namespace envmap {
namespace {

// Levenshtein distance with one row of the table.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitute = diagonal + (a[i - 1] != b[j - 1]);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitute});
    }
  }
  return row[b.size()];
}

}  // namespace

std::string nearest_name(std::string_view name, const std::vector<std::string>& valid) {
  const std::string* best = nullptr;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const std::string& candidate : valid) {
    const std::size_t d = edit_distance(name, candidate);
    if (d < best_distance) best = &candidate, best_distance = d;
  }
  if (!best) return {};
  // A third of the longer name: "bilnear" -> "bilinear" (1 edit) is a slip, "foo" -> "box" is not.
  const std::size_t allowed = std::max<std::size_t>(1, std::max(name.size(), best->size()) / 3);
  return best_distance <= allowed ? *best : std::string();
}

std::string quoted_names(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t k = 0; k < names.size(); ++k) out += concat(k ? ", " : "", "\"", names[k], "\"");
  return out;
}

std::string join(const std::vector<std::string>& names, std::string_view separator) {
  std::string out;
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (k) out += separator;
    out += names[k];
  }
  return out;
}

std::string unknown_name_message(std::string_view what, std::string_view name,
                                 const std::vector<std::string>& valid) {
  const std::string nearest = nearest_name(name, valid);
  return concat("unknown ", what, " \"", name, "\"",
                nearest.empty() ? std::string() : concat(" (did you mean \"", nearest, "\"?)"),
                "; expected one of ", quoted_names(valid));
}

}  // namespace envmap
