// Open lists of the searches (internal to planner/search/).
//
//   TieBreakingOpenList   entries by (key, tie), then first in first out: a binary heap
//                         (eager searches: f and h, or h and 0).
//   BucketOpenList<E>     entries by an integer key, first in first out within a key: one FIFO
//                         bucket per key, O(1) insertion and removal (lazy greedy search).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <queue>
#include <vector>

#include "planner/state.h"

namespace betty::planner {

class TieBreakingOpenList {
 public:
  struct Entry {
    int64_t key, tie;
    uint64_t seq;  // insertion order
    StateId id;
    int64_t
        g;  // the g the state had when pushed: an entry whose g is no longer the state's is stale
    bool operator>(const Entry& o) const {
      if (key != o.key) return key > o.key;
      if (tie != o.tie) return tie > o.tie;
      return seq > o.seq;
    }
  };

  bool empty() const { return heap_.empty(); }
  void push(int64_t key, int64_t tie, StateId id, int64_t g) {
    heap_.push({key, tie, seq_++, id, g});
  }
  Entry pop() {
    Entry e = heap_.top();
    heap_.pop();
    return e;
  }

 private:
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap_;
  uint64_t seq_ = 0;
};

template <typename E>
class BucketOpenList {
 public:
  bool empty() const { return size_ == 0; }
  void push(int64_t key, E e) {
    size_t k = static_cast<size_t>(key);
    if (k >= buckets_.size()) buckets_.resize(k + 1);
    buckets_[k].items.push_back(e);
    if (k < min_) min_ = k;
    ++size_;
  }
  // Removes the first entry of the lowest key; `key` receives that key. Not on an empty list.
  E pop(int64_t& key) {
    while (buckets_[min_].head == buckets_[min_].items.size()) ++min_;
    key = static_cast<int64_t>(min_);
    Bucket& b = buckets_[min_];
    E e = b.items[b.head++];
    if (b.head == b.items.size()) {
      b.items.clear();
      b.head = 0;
    }
    --size_;
    return e;
  }

 private:
  struct Bucket {
    std::vector<E> items;
    size_t head = 0;
  };
  std::vector<Bucket> buckets_;
  size_t min_ = 0, size_ = 0;
};

}  // namespace betty::planner
