#pragma once
// One share of a list of episodes: shard i of N holds the episodes whose index is i modulo N.
// Sweeps and datasets split the same way, so Slurm array task i runs shard i of N.

#include <string>

namespace vfg {

struct Shard {
  int index = 0;  ///< 0 <= index < count
  int count = 1;

  bool Owns(int episode) const { return episode % count == index; }
  bool IsWhole() const { return count == 1; }
  /// "i/N"
  std::string Text() const;
};

/// "i/N": two whole numbers (digits only, no sign or spaces) with 0 <= i < N. Throws vfg::Error
/// naming `option` and the reason otherwise (an empty text too: no shard is no --shard).
Shard ParseShard(const std::string& text, const std::string& option = "--shard");

}  // namespace vfg
