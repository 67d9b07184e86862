// An interning set of small integer tuples (ground atoms as [predicate, arg1, arg2, ...]).
//
// Tuples are stored back to back in one array; ids are dense and given in insertion order, so a
// caller can use them as indices. Lookups take a pointer and a length and never allocate.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace betty::planner {

class TupleSet {
 public:
  TupleSet() { table_.assign(1024, kEmpty); }

  // Returns the id of the tuple and whether it was new.
  std::pair<uint32_t, bool> insert(const int32_t* data, uint32_t len) {
    if ((offset_.size() + 1) * 2 > table_.size()) grow();
    uint64_t h = hash(data, len);
    size_t mask = table_.size() - 1;
    for (size_t i = h & mask;; i = (i + 1) & mask) {
      uint32_t id = table_[i];
      if (id == kEmpty) {
        id = static_cast<uint32_t>(offset_.size());
        offset_.push_back(static_cast<uint32_t>(data_.size()));
        data_.insert(data_.end(), data, data + len);
        length_.push_back(len);
        hashes_.push_back(h);
        table_[i] = id;
        return {id, true};
      }
      if (hashes_[id] == h && equal(id, data, len)) return {id, false};
    }
  }

  // Id of the tuple, or -1.
  int64_t find(const int32_t* data, uint32_t len) const {
    uint64_t h = hash(data, len);
    size_t mask = table_.size() - 1;
    for (size_t i = h & mask;; i = (i + 1) & mask) {
      uint32_t id = table_[i];
      if (id == kEmpty) return -1;
      if (hashes_[id] == h && equal(id, data, len)) return id;
    }
  }
  int64_t find(const std::vector<int32_t>& t) const {
    return find(t.data(), static_cast<uint32_t>(t.size()));
  }

  const int32_t* get(uint32_t id) const { return data_.data() + offset_[id]; }
  uint32_t length(uint32_t id) const { return length_[id]; }
  size_t size() const { return offset_.size(); }

 private:
  static constexpr uint32_t kEmpty = 0xffffffffu;

  static uint64_t hash(const int32_t* data, uint32_t len) {
    uint64_t h = 0x9e3779b97f4a7c15ull ^ len;
    for (uint32_t i = 0; i < len; ++i) {
      h ^= static_cast<uint32_t>(data[i]);
      h *= 0xff51afd7ed558ccdull;
      h ^= h >> 32;
    }
    return h;
  }
  bool equal(uint32_t id, const int32_t* data, uint32_t len) const {
    if (length_[id] != len) return false;
    const int32_t* p = get(id);
    for (uint32_t i = 0; i < len; ++i) {
      if (p[i] != data[i]) return false;
    }
    return true;
  }
  void grow() {
    std::vector<uint32_t> t(table_.size() * 2, kEmpty);
    size_t mask = t.size() - 1;
    for (uint32_t id = 0; id < offset_.size(); ++id) {
      size_t i = hashes_[id] & mask;
      while (t[i] != kEmpty) i = (i + 1) & mask;
      t[i] = id;
    }
    table_.swap(t);
  }

  std::vector<int32_t> data_;
  std::vector<uint32_t> offset_;
  std::vector<uint32_t> length_;
  std::vector<uint64_t> hashes_;
  std::vector<uint32_t> table_;
};

}  // namespace betty::planner
