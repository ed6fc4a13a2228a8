#pragma once
/// envmap's exceptions. The library never prints or exits on error; it throws one of these,
/// with a message that names the offending value (file, field, argument) and what was expected.
/// The bindings map them to Python: InvalidArgument -> envmap.InvalidInputError (a ValueError),
/// FileNotFound -> envmap.EnvmapFileNotFoundError (a FileNotFoundError), IoError ->
/// envmap.EnvmapIOError (an OSError), Cancelled -> KeyboardInterrupt, Error -> envmap.EnvmapError.

#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace envmap {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// A caller passed a value outside its documented domain.
class InvalidArgument : public Error {
 public:
  using Error::Error;
};

/// A file could not be read or written, or its contents are not what was expected.
class IoError : public Error {
 public:
  using Error::Error;
};

/// A file named by the caller does not exist.
class FileNotFound : public IoError {
 public:
  using IoError::IoError;
};

/// A long job was stopped by its caller (Ctrl-C, a progress callback); not a failure.
class Cancelled : public Error {
 public:
  using Error::Error;
};

/// Concatenates its arguments with operator<< into one message string.
template <typename... Args>
std::string concat(Args&&... args) {
  std::ostringstream out;
  (out << ... << std::forward<Args>(args));
  return out.str();
}

}  // namespace envmap
