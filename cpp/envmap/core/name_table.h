#pragma once
/// Name tables: the one place each enum's names are written. A table gives parsing (with one
/// error style for every enum), printing, and the list of names that front ends offer as
/// choices (the Python package and its command line read them from the bindings). Adding a
/// value to an enum is one line in its table; `static_assert(table.size() == kCount)` beside a
/// table catches a value left out.
///
/// Error style, for every enum:
///   unknown filter "bilnear" (did you mean "bilinear"?); expected one of "nearest", "bilinear", "trilinear"

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "envmap/core/error.h"

namespace envmap {

/// The name of `valid` nearest to `name` by edit distance, if `name` is plausibly a misspelling
/// of it (at most a third of the longer of the two edited, at least one edit allowed); "" if none.
std::string nearest_name(std::string_view name, const std::vector<std::string>& valid);

/// `unknown <what> "<name>" (did you mean "<nearest>"?); expected one of "a", "b"`, the suggestion
/// only when nearest_name() finds one.
std::string unknown_name_message(std::string_view what, std::string_view name,
                                 const std::vector<std::string>& valid);

/// `"a", "b", "c"`.
std::string quoted_names(const std::vector<std::string>& names);
/// The names with `separator` between them: join({"a", "b"}, ", ") is "a, b".
std::string join(const std::vector<std::string>& names, std::string_view separator);

template <typename E, std::size_t N>
class NameTable {
 public:
  using Entry = std::pair<const char*, E>;

  /// `what` names the kind of value in messages ("filter", "render mode").
  constexpr NameTable(const char* what, const std::array<Entry, N>& entries) : m_what(what), m_entries(entries) {}

  constexpr const char* what() const { return m_what; }
  constexpr std::size_t size() const { return N; }
  constexpr const std::array<Entry, N>& entries() const { return m_entries; }

  /// The value named `name`; InvalidArgument in the style above otherwise.
  E parse(std::string_view name) const {
    for (const Entry& entry : m_entries) {
      if (name == entry.first) return entry.second;
    }
    throw InvalidArgument(unknown_name_message(m_what, name, names()));
  }

  /// The name of `value`; Error for a value the table lacks (a programming error).
  const char* name(E value) const {
    for (const Entry& entry : m_entries) {
      if (entry.second == value) return entry.first;
    }
    throw Error(concat("no ", m_what, " has the value ", static_cast<long long>(value)));
  }

  bool contains(std::string_view name) const {
    for (const Entry& entry : m_entries) {
      if (name == entry.first) return true;
    }
    return false;
  }

  /// Every name, in table order.
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    out.reserve(N);
    for (const Entry& entry : m_entries) out.emplace_back(entry.first);
    return out;
  }

 private:
  const char* m_what;
  std::array<Entry, N> m_entries;
};

}  // namespace envmap
