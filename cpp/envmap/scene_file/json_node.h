#pragma once
/// Internal to scene_file/ (includes nlohmann-json; never include it from elsewhere): the JSON
/// types of the reader and the writer, and Node, a JSON value that knows its JSON pointer, so
/// every reading error names the file and the field:
///   "<file>: <JSON pointer>: <what was expected>, got <value>"
/// with the nearest valid name suggested for an unknown field or enum name.

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "envmap/core/error.h"
#include "envmap/core/name_table.h"
#include "envmap/core/types.h"

namespace envmap::scene_file {

/// Read with ordered keys, so "unknown field" errors come in file order.
using Json = nlohmann::ordered_json;
/// Written with float numbers, so a float field prints as its shortest float form ("0.1", not
/// "0.10000000149011612") and reads back to the same float.
using OutJson = nlohmann::basic_json<nlohmann::ordered_map, std::vector, std::string, bool, std::int64_t,
                                     std::uint64_t, float>;
using Names = std::vector<std::string>;

/// True if `name` is one of `names`.
bool contains(const Names& names, const std::string& name);

/// Parses JSON text; throws IoError "<name>: not valid JSON: parse error at line L, column C: ...".
Json parse_json(const std::string& text, const std::string& name);

/// What every Node of one document shares: the label of its errors and the folder relative
/// paths resolve against.
struct Context {
  std::string name;
  std::filesystem::path base_dir;
};

/// A JSON value at a JSON pointer of a document. Borrowed: the value and the context must
/// outlive the node. Every check throws InvalidArgument (FileNotFound for a missing file)
/// "<context.name>: <pointer>: ...".
class Node {
 public:
  Node(const Json& value, std::string pointer, const Context& context);

  const Json& json() const { return *m_value; }
  const Context& context() const { return *m_context; }

  [[noreturn]] void fail(const std::string& message) const;
  /// fail("expected <what>, got <this value>").
  [[noreturn]] void expected(const std::string& what) const;

  /// Checks that this is an object with only `allowed` keys and every `required` one.
  const Node& object(const Names& allowed, const Names& required = {}) const;
  bool has(const std::string& key) const { return m_value->is_object() && m_value->contains(key); }
  /// The member `key`; fails with "missing required field" if there is none.
  Node operator[](const std::string& key) const;
  /// Checks that this is an array of at least `min_size` items; `what` describes it in errors.
  std::size_t array(std::size_t min_size = 0, const char* what = "an array") const;
  /// Item `index` of an array (checked by array() first).
  Node operator[](std::size_t index) const;

  /// A finite number in [lo, hi] (open: in (lo, hi)); `what` describes it in errors.
  double number(double lo, double hi, bool open, const char* what) const;
  float real() const { return float(number(-kHuge, kHuge, false, "a finite number")); }
  float positive() const { return float(number(0.0, kHuge, true, "a number > 0")); }
  /// An integer in [lo, hi]; as in JSON Schema, 2.0 is an integer.
  int integer(int lo, int hi) const;
  bool boolean() const;
  std::string string() const;
  /// One of `names`; otherwise fails with core/name_table.h's message for an unknown `what`
  /// (the nearest name suggested).
  std::string name(const Names& names, std::string_view what) const;
  /// The value of `table` (core/name_table.h) this string names.
  template <typename Table>
  auto choice(const Table& table) const {
    return table.parse(name(table.names(), table.what()));
  }
  /// An array of N finite numbers (non_negative: each >= 0).
  template <int N>
  glm::vec<N, float> vector(bool non_negative = false) const {
    if (!m_value->is_array() || m_value->size() != std::size_t(N)) {
      expected(concat("an array of ", N, " numbers", non_negative ? " >= 0" : ""));
    }
    glm::vec<N, float> v;
    for (int k = 0; k < N; ++k) {
      v[k] = float((*this)[std::size_t(k)].number(non_negative ? 0.0 : -kHuge, kHuge, false,
                                                  non_negative ? "a number >= 0" : "a finite number"));
    }
    return v;
  }
  Vec3 vec3() const { return vector<3>(); }
  Color color() const { return vector<3>(true); }
  /// A path to an existing file, relative to the scene file's folder; absolute and normalised.
  std::string existing_file() const;

  /// Runs `parse` and re-labels an InvalidArgument / IoError / FileNotFound it throws (e.g. from
  /// Scene or Camera validation) with this node's file and pointer, unless it already names the file.
  template <typename F>
  auto checked(F&& parse) const {
    try {
      return parse();
    } catch (const FileNotFound& e) {
      throw FileNotFound(prefixed(e.what()));
    } catch (const IoError& e) {
      throw IoError(prefixed(e.what()));
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(prefixed(e.what()));
    }
  }

 private:
  static constexpr double kHuge = std::numeric_limits<double>::max();

  std::string child_pointer(const std::string& key) const;
  std::string prefixed(const std::string& message) const;

  const Json* m_value;
  std::string m_pointer;
  const Context* m_context;
};

/// Vectors as JSON arrays of their components.
OutJson out(const Vec2& v);
OutJson out(const Vec3& v);

}  // namespace envmap::scene_file
