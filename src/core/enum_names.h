#pragma once
// Names of enum values, written once per enum. Each enum gets one table, found by argument-
// dependent lookup from the enum's own namespace:
//
//   enum class Colour { kRed, kGreen };
//   inline constexpr vfg::EnumTable<Colour, 2> kColourNames = {{{Colour::kRed, "red"}, ...}};
//   constexpr const auto& NamesOf(Colour) { return kColourNames; }
//
// and every conversion reads that table: EnumName(Colour::kRed) == "red",
// ParseEnum<Colour>("green"), EnumNameList<Colour>() == "red | green" (for error messages),
// EnumCode (the value's index in the table, for numeric trace columns) and EnumCodeLegend.

#include <array>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace vfg {

template <class E>
struct EnumEntry {
  E value;
  const char* name;
};

template <class E, std::size_t N>
using EnumTable = std::array<EnumEntry<E>, N>;

/// The name of `value` ("?" for a value missing from its table).
template <class E>
const char* EnumName(E value) {
  for (const EnumEntry<E>& e : NamesOf(value))
    if (e.value == value) return e.name;
  return "?";
}

/// The value named `name`, or nullopt.
template <class E>
std::optional<E> ParseEnum(std::string_view name) {
  for (const EnumEntry<E>& e : NamesOf(E{}))
    if (name == e.name) return e.value;
  return std::nullopt;
}

/// "a | b | c": the names in table order.
template <class E>
std::string EnumNameList() {
  std::string list;
  for (const EnumEntry<E>& e : NamesOf(E{}))
    list += (list.empty() ? "" : " | ") + std::string(e.name);
  return list;
}

/// The value's position in its table (a stable numeric code, e.g. for trace columns), or -1.
template <class E>
int EnumCode(E value) {
  int code = 0;
  for (const EnumEntry<E>& e : NamesOf(value)) {
    if (e.value == value) return code;
    ++code;
  }
  return -1;
}

/// Code -> name for every value (the legend of a numeric column).
template <class E>
std::map<int, std::string> EnumCodeLegend() {
  std::map<int, std::string> legend;
  for (const EnumEntry<E>& e : NamesOf(E{})) legend[EnumCode(e.value)] = e.name;
  return legend;
}

}  // namespace vfg
