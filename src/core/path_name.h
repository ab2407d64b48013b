#pragma once
// Names a user gives that become a file or folder name: a scenario's, sweep's or dataset's name
// (results/NAME), a sweep block's (NAME.png in the report). Each is one path component below
// the output folder, so no name can reach outside it, replace a folder around it or add a line
// to a generated job script: one rule, checked where each name is read.

#include <cstddef>
#include <string>
#include <string_view>

namespace vfg {

/// Longest such name [bytes]: file systems take 255, and vfgrasp adds suffixes ("_smoke",
/// ".png") and the prefixes and suffixes of its staging folders.
inline constexpr std::size_t kMaxPathNameBytes = 200;

/// True if `text` holds a control character (bytes 0-31 and 127: newline, CR, tab, ...).
bool HasControlCharacter(std::string_view text);

/// `text` with control characters written as \n, \r, \t or \xNN, for messages.
std::string Printable(std::string_view text);

/// Why `name` cannot be such a name ("" if it can): empty, "." or "..", a leading '.' (hidden,
/// like vfgrasp's staging folders) or '-' (read as an option), '/' or '\', a control character,
/// or longer than kMaxPathNameBytes.
std::string PathNameProblem(std::string_view name);

}  // namespace vfg
