#include "core/shard.h"

#include <fmt/format.h>

#include <sstream>

#include "core/error.h"

namespace vfg {

std::string Shard::Text() const { return fmt::format("{}/{}", index, count); }

Shard ParseShard(const std::string& text, const std::string& option) {
  if (text.empty()) return {};
  Shard s{-1, 0};
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> s.index >> slash >> s.count) || slash != '/' || !in.eof() || s.count < 1 ||
      s.index < 0 || s.index >= s.count)
    throw Error(fmt::format("{} '{}': expected i/N with 0 <= i < N", option, text));
  return s;
}

}  // namespace vfg
