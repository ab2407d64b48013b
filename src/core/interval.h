#pragma once
// A closed range [lo, hi] of a config (YAML: a two-entry list [lo, hi], lo <= hi), e.g. the
// interval a randomised value is drawn from uniformly.

namespace vfg {

template <class T>
struct Range {
  T lo{};
  T hi{};
};
using Interval = Range<double>;
using IntRange = Range<int>;

}  // namespace vfg
