#pragma once
// The project's error types: configuration errors name file, line, key and reason.

#include <stdexcept>
#include <string>

namespace vfg {

/// Base of vfgrasp's own errors (bad input, missing assets, unusable resources).
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A configuration file that cannot be used. The message reads
/// "FILE:LINE: key 'a.b.c': REASON" (line omitted when unknown, key when not applicable).
class ConfigError : public Error {
 public:
  ConfigError(const std::string& file, int line, const std::string& key, const std::string& reason);
  /// An error about a key that the override `assignment` (given at `origin`) set.
  ConfigError(const std::string& file, const std::string& key, const std::string& reason,
              const std::string& assignment, const std::string& origin);

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }
  const std::string& reason() const { return reason_; }
  /// The override that set the key ("" if the key came from the file itself).
  const std::string& override_assignment() const { return override_assignment_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
  std::string reason_;
  std::string override_assignment_;
};

}  // namespace vfg
