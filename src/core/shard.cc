#include "core/shard.h"

#include <fmt/format.h>

#include <charconv>
#include <regex>

#include "core/error.h"
#include "core/path_name.h"

namespace vfg {

std::string Shard::Text() const { return fmt::format("{}/{}", index, count); }

Shard ParseShard(const std::string& text, const std::string& option) {
  // Digits, '/', digits: no sign, space or other spelling of a number.
  static const std::regex kShape("([0-9]+)/([0-9]+)");
  const std::string expected = "expected i/N (two whole numbers, no spaces) with 0 <= i < N";
  std::smatch m;
  if (!std::regex_match(text, m, kShape))
    throw Error(fmt::format("{} '{}': {}", option, Printable(text), expected));
  const auto number = [&](const std::ssub_match& digits) {
    int value = 0;
    const auto [end, ec] = std::from_chars(&*digits.first, &*digits.first + digits.length(), value);
    if (ec != std::errc())
      throw Error(fmt::format("{} '{}': {} is too large", option, text, digits.str()));
    return value;
  };
  const Shard s{number(m[1]), number(m[2])};
  if (s.count < 1) throw Error(fmt::format("{} '{}': N must be at least 1", option, text));
  if (s.index >= s.count)
    throw Error(fmt::format("{} '{}': i must be less than N ({})", option, text, expected));
  return s;
}

}  // namespace vfg
