// The JSON node framework of the scene-file reader (json_node.h).
#include "envmap/scene_file/json_node.h"

#include <algorithm>
#include <cmath>
#include <system_error>
#include <utility>

namespace envmap::scene_file {
namespace fs = std::filesystem;

namespace {

// A JSON value as an error message shows it: strings quoted, long values cut.
std::string describe(const Json& value) {
  if (value.is_object()) return "an object";
  std::string text = value.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return text;
}

}  // namespace

bool contains(const Names& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

Json parse_json(const std::string& text, const std::string& name) {
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    // nlohmann's message reads "[json.exception.parse_error.101] parse error at line L, column C: ..."
    const std::string what = e.what();
    const std::size_t at = what.find("parse error");
    throw IoError(concat(name, ": not valid JSON: ", at == std::string::npos ? what : what.substr(at)));
  }
}

Node::Node(const Json& value, std::string pointer, const Context& context)
    : m_value(&value), m_pointer(std::move(pointer)), m_context(&context) {}

void Node::fail(const std::string& message) const {
  throw InvalidArgument(concat(m_context->name, ": ", m_pointer.empty() ? "/" : m_pointer, ": ", message));
}

void Node::expected(const std::string& what) const {
  fail(concat("expected ", what, ", got ", describe(*m_value)));
}

const Node& Node::object(const Names& allowed, const Names& required) const {
  if (!m_value->is_object()) expected("an object");
  for (const auto& item : m_value->items()) {
    if (!contains(allowed, item.key())) {
      Node(item.value(), child_pointer(item.key()), *m_context)
          .fail(unknown_name_message("field", item.key(), allowed));
    }
  }
  for (const std::string& key : required) {
    if (!has(key)) fail(concat("missing required field \"", key, "\""));
  }
  return *this;
}

Node Node::operator[](const std::string& key) const {
  if (!has(key)) fail(concat("missing required field \"", key, "\""));
  return Node(m_value->at(key), child_pointer(key), *m_context);
}

std::size_t Node::array(std::size_t min_size, const char* what) const {
  if (!m_value->is_array() || m_value->size() < min_size) expected(what);
  return m_value->size();
}

Node Node::operator[](std::size_t index) const {
  return Node(m_value->at(index), concat(m_pointer, "/", index), *m_context);
}

double Node::number(double lo, double hi, bool open, const char* what) const {
  const bool numeric = m_value->is_number();
  const double x = numeric ? m_value->get<double>() : 0.0;
  if (!numeric || !std::isfinite(x) || x < lo || x > hi || (open && (x == lo || x == hi))) expected(what);
  return x;
}

int Node::integer(int lo, int hi) const {
  // A non-number becomes 0.5, which fails the test.
  const double x = m_value->is_number() ? m_value->get<double>() : 0.5;
  if (x != std::floor(x) || x < lo || x > hi) expected(concat("an integer in [", lo, ", ", hi, "]"));
  return int(x);
}

bool Node::boolean() const {
  if (!m_value->is_boolean()) expected("true or false");
  return m_value->get<bool>();
}

std::string Node::string() const {
  if (!m_value->is_string()) expected("a string");
  return m_value->get<std::string>();
}

std::string Node::name(const Names& names, std::string_view what) const {
  if (!m_value->is_string()) expected(concat("one of ", quoted_names(names)));
  const std::string value = m_value->get<std::string>();
  if (!contains(names, value)) fail(unknown_name_message(what, value, names));
  return value;
}

std::string Node::existing_file() const {
  const std::string text = string();
  if (text.empty()) expected("a file path");
  const fs::path path = (m_context->base_dir / fs::path(text)).lexically_normal();
  std::error_code error;
  if (!fs::is_regular_file(path, error)) {
    throw FileNotFound(concat(m_context->name, ": ", m_pointer, ": file not found: ", path.string()));
  }
  return path.string();
}

std::string Node::child_pointer(const std::string& key) const {
  std::string escaped;  // RFC 6901: '~' -> "~0", '/' -> "~1"
  for (char c : key)
    escaped += c == '~' ? std::string("~0") : c == '/' ? std::string("~1") : std::string(1, c);
  return concat(m_pointer, "/", escaped);
}

std::string Node::prefixed(const std::string& message) const {
  const std::string head = concat(m_context->name, ": ");
  return message.rfind(head, 0) == 0 ? message
                                     : concat(head, m_pointer.empty() ? "/" : m_pointer, ": ", message);
}

OutJson out(const Vec2& v) { return OutJson::array({v.x, v.y}); }
OutJson out(const Vec3& v) { return OutJson::array({v.x, v.y, v.z}); }

}  // namespace envmap::scene_file
