#pragma once
/// A value derived once from a live object and shared while the object lives: the renderers'
/// data derived from an environment map (its importance sampler, SH9 projection, GGX prefilter).
/// Keyed by the object itself, not its address: a changed map is another object and gets its
/// value anew; entries whose object has died are dropped on the next lookup. Thread-safe; the
/// value is made under the lock, so concurrent first requests make it once.

#include <algorithm>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

namespace envmap {

template <class Key, class Value>
class ObjectCache {
 public:
  /// The value of `key`, made by `make()` (returning std::shared_ptr<const Value>) if absent.
  template <class Make>
  std::shared_ptr<const Value> get(const std::shared_ptr<const Key>& key, Make&& make) {
    const std::lock_guard<std::mutex> lock(m_mutex);
    m_entries.erase(
        std::remove_if(m_entries.begin(), m_entries.end(), [](const Entry& e) { return e.first.expired(); }),
        m_entries.end());
    for (const Entry& entry : m_entries) {
      if (entry.first.lock() == key) return entry.second;
    }
    std::shared_ptr<const Value> value = make();
    m_entries.emplace_back(key, value);
    return value;
  }

 private:
  using Entry = std::pair<std::weak_ptr<const Key>, std::shared_ptr<const Value>>;
  std::mutex m_mutex;
  std::vector<Entry> m_entries;
};

}  // namespace envmap
