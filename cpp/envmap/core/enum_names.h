#pragma once
/// Internal: name <-> enum tables for the parse_*/*_name functions of the render module.

#include <cstddef>
#include <string>
#include <utility>

#include "envmap/core/error.h"

namespace envmap::detail {

template <typename E, std::size_t N>
using NameTable = std::pair<const char*, E>[N];

/// The value named `name`, or InvalidArgument "unknown <what> 'name' (expected a, b or c)".
template <typename E, std::size_t N>
E parse_name(const NameTable<E, N>& table, const std::string& name, const char* what) {
  for (const auto& entry : table) {
    if (name == entry.first) return entry.second;
  }
  std::string expected;
  for (std::size_t k = 0; k < N; ++k) {
    expected += concat(k == 0 ? "" : (k + 1 == N ? " or " : ", "), "'", table[k].first, "'");
  }
  throw InvalidArgument(concat("unknown ", what, " '", name, "' (expected ", expected, ")"));
}

template <typename E, std::size_t N>
const char* name_of(const NameTable<E, N>& table, E value) {
  for (const auto& entry : table) {
    if (entry.second == value) return entry.first;
  }
  return "?";
}

}  // namespace envmap::detail
