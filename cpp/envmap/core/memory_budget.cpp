#include "envmap/core/memory_budget.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "envmap/core/error.h"

namespace envmap {
namespace {

constexpr const char* kVariable = "ENVMAP_MEMORY_BUDGET";

std::size_t physical_memory() {
  const long pages = sysconf(_SC_PHYS_PAGES), page_size = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page_size > 0 ? std::size_t(pages) * std::size_t(page_size) : 0;
}

std::size_t parse_budget(const std::string& text) {
  std::string s;
  for (char c : text)
    if (!std::isspace(static_cast<unsigned char>(c))) s += char(std::tolower(static_cast<unsigned char>(c)));
  if (s == "none" || s == "unlimited") return 0;
  auto invalid = [&]() {
    return InvalidArgument(
        concat(kVariable, "='", text,
               "': expected a size in bytes with an optional K, M, G or T suffix (e.g. 8G), "
               "or 'unlimited'"));
  };
  char* end = nullptr;
  const double number = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || !std::isfinite(number) || number < 0.0) throw invalid();
  std::string suffix(end);
  if (suffix.size() == 3 && suffix.compare(1, 2, "ib") == 0) suffix.resize(1);  // "GiB" -> "g"
  if (suffix.size() == 2 && suffix[1] == 'b') suffix.resize(1);                 // "GB" -> "g"
  double scale = 1.0;
  if (suffix == "k")
    scale = 1024.0;
  else if (suffix == "m")
    scale = 1024.0 * 1024.0;
  else if (suffix == "g")
    scale = 1024.0 * 1024.0 * 1024.0;
  else if (suffix == "t")
    scale = 1024.0 * 1024.0 * 1024.0 * 1024.0;
  else if (!suffix.empty() && suffix != "b")
    throw invalid();
  const double bytes = number * scale;
  // Clamp so the conversion is defined; a budget beyond 2^63 bytes is unlimited in practice.
  return bytes >= 9.2e18 ? std::size_t(9.2e18) : std::size_t(bytes);
}

}  // namespace

std::size_t memory_budget() {
  if (const char* value = std::getenv(kVariable); value && *value) return parse_budget(value);
  return physical_memory() / 2;
}

std::string format_bytes(double bytes) {
  static const char* const units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int unit = 0;
  while (bytes >= 1024.0 && unit < 6) {
    bytes /= 1024.0;
    ++unit;
  }
  char text[32];
  std::snprintf(text, sizeof text, unit == 0 ? "%.0f %s" : "%.1f %s", bytes, units[unit]);
  return text;
}

void check_allocation(double bytes, const std::string& what) {
  const std::size_t budget = memory_budget();
  if (budget != 0 && bytes > double(budget)) {
    throw InvalidArgument(concat(what, " would need ", format_bytes(bytes), ", over the budget of ",
                                 format_bytes(double(budget)), " (set ", kVariable, ")"));
  }
}

}  // namespace envmap
