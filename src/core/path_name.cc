#include "core/path_name.h"

#include <fmt/format.h>

#include <algorithm>

namespace vfg {

namespace {

bool IsControl(char c) {
  const auto byte = static_cast<unsigned char>(c);
  return byte < 0x20 || byte == 0x7f;
}

}  // namespace

bool HasControlCharacter(std::string_view text) {
  return std::any_of(text.begin(), text.end(), IsControl);
}

std::string Printable(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (IsControl(c)) {
      out += fmt::format("\\x{:02x}", static_cast<unsigned char>(c));
    } else {
      out += c;
    }
  }
  return out;
}

std::string PathNameProblem(std::string_view name) {
  // The name as messages quote it (a long one cut).
  const std::string quoted = name.size() <= 64
                                 ? fmt::format("'{}'", Printable(name))
                                 : fmt::format("'{}...'", Printable(name.substr(0, 60)));
  if (name.empty()) return "must not be empty";
  if (name == "." || name == "..")
    return fmt::format("{} is the {} folder, not a name", quoted,
                       name == "." ? "current" : "parent");
  if (name.find_first_of("/\\") != std::string_view::npos)
    return fmt::format("{} holds '/' or '\\': a name is one file or folder name, not a path",
                       quoted);
  if (HasControlCharacter(name))
    return fmt::format("{} holds a control character (newline, CR, tab, ...)", quoted);
  if (name.front() == '.')
    return fmt::format("{} starts with '.': it would be hidden, like vfgrasp's staging folders",
                       quoted);
  if (name.front() == '-')
    return fmt::format("{} starts with '-': it would read as an option", quoted);
  if (name.size() > kMaxPathNameBytes)
    return fmt::format("is {} bytes long, more than the {} a name may have", name.size(),
                       kMaxPathNameBytes);
  return "";
}

}  // namespace vfg
