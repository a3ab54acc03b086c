// A read-only list of the means of some state variables (the clones, the landmarks), in state
// order: indexable and iterable as values, whatever owns them.
#pragma once

#include <cstddef>
#include <iterator>
#include <utility>
#include <vector>

namespace dsvio::estimator {

template <class Value>
class ValueList {
 public:
  class const_iterator {
   public:
    using iterator_category = std::random_access_iterator_tag;
    using value_type = Value;
    using difference_type = std::ptrdiff_t;
    using pointer = const Value*;
    using reference = const Value&;
    explicit const_iterator(typename std::vector<const Value*>::const_iterator it) : it_(it) {}
    reference operator*() const { return **it_; }
    pointer operator->() const { return *it_; }
    const_iterator& operator++() {
      ++it_;
      return *this;
    }
    bool operator==(const const_iterator& o) const { return it_ == o.it_; }
    bool operator!=(const const_iterator& o) const { return it_ != o.it_; }

   private:
    typename std::vector<const Value*>::const_iterator it_;
  };

  ValueList() = default;
  explicit ValueList(std::vector<const Value*> items) : items_(std::move(items)) {}
  // A list over plain values (tests, tools).
  ValueList(const std::vector<Value>& values) {  // NOLINT(google-explicit-constructor)
    items_.reserve(values.size());
    for (const Value& v : values) items_.push_back(&v);
  }

  std::size_t size() const { return items_.size(); }
  bool empty() const { return items_.empty(); }
  const Value& operator[](std::size_t i) const { return *items_[i]; }
  const Value& front() const { return *items_.front(); }
  const Value& back() const { return *items_.back(); }
  const_iterator begin() const { return const_iterator(items_.begin()); }
  const_iterator end() const { return const_iterator(items_.end()); }

 private:
  std::vector<const Value*> items_;
};

}  // namespace dsvio::estimator
