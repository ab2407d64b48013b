#pragma once
// Things registered by name (controllers, estimators): the built-in ones given at creation, more
// added at run time. An entry is a struct with a `name` and a `make` factory. Thread-safe.

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"

namespace vfg {

template <class Entry>
class NamedRegistry {
 public:
  /// `kind` names the entries in messages ("controller", "estimator").
  NamedRegistry(std::string kind, std::vector<Entry> builtins) : kind_(std::move(kind)) {
    for (Entry& e : builtins) entries_[e.name] = std::move(e);
  }

  /// Adds an entry, or replaces the one of the same name; throws vfg::Error without a name or
  /// factory.
  void Add(Entry entry) {
    if (entry.name.empty() || !entry.make)
      throw vfg::Error(fmt::format("a {} needs a name and a factory", kind_));
    const std::lock_guard lock(mutex_);
    std::string name = entry.name;
    entries_[name] = std::move(entry);
  }

  /// The entry named `name`, or nullptr.
  const Entry* Find(std::string_view name) const {
    const std::lock_guard lock(mutex_);
    const auto it = entries_.find(name);
    return it == entries_.end() ? nullptr : &it->second;
  }

  /// The entry named `name`; throws vfg::Error naming the registered ones if there is none.
  const Entry& Get(std::string_view name) const {
    if (const Entry* e = Find(name)) return *e;
    throw vfg::Error(
        fmt::format("no {} named '{}' (registered: {})", kind_, name, fmt::join(Names(), ", ")));
  }

  /// Every registered name, sorted.
  std::vector<std::string> Names() const {
    const std::lock_guard lock(mutex_);
    std::vector<std::string> names;
    for (const auto& [name, entry] : entries_) names.push_back(name);
    return names;
  }

 private:
  std::string kind_;
  mutable std::mutex mutex_;
  std::map<std::string, Entry, std::less<>> entries_;
};

}  // namespace vfg
