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

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
  std::string reason_;
};

}  // namespace vfg
