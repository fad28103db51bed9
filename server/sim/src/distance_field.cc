#include "svc/sim/distance_field.h"

#include <algorithm>

#include "heap_bytes.h"

namespace svc::sim {

void DistanceField::reset(std::size_t cells, std::ptrdiff_t stride) {
  neighbours_ = {-stride, -1, 1, stride};
  // UNKNOWN is a target or blocked, never passable: an unknown map is all distance 0 or none.
  distance_.assign(cells, role(Known::kUnknown) == Role::kTarget ? 0 : kBlocked);
  // Only a deferred field keeps the marks; they are cleared where they were set.
  for (const ExploredMap::Change& c : deferred_) is_deferred_[c.index] = 0;
  deferred_.clear();
  if (is_deferred_.size() != cells) is_deferred_.clear();
}

void DistanceField::defer(std::span<const ExploredMap::Change> changes) {
  if (is_deferred_.size() != distance_.size()) is_deferred_.assign(distance_.size(), 0);
  for (const ExploredMap::Change& c : changes) {
    if (is_deferred_[c.index]) continue;
    is_deferred_[c.index] = 1;
    deferred_.push_back(c);
  }
}

void DistanceField::catch_up(std::span<const Known> kinds) {
  if (deferred_.empty()) return;
  for (const ExploredMap::Change& c : deferred_) is_deferred_[c.index] = 0;
  update(kinds, deferred_);  // reads each cell's kind after from `kinds`
  deferred_.clear();
}

void DistanceField::update(std::span<const Known> kinds,
                           std::span<const ExploredMap::Change> changes) {
  raise_.clear();
  lower_.clear();
  recompute_.clear();
  for (const ExploredMap::Change& c : changes) {
    const Role before = role(c.before), after = role(kinds[c.index]);
    if (before == after) continue;
    std::uint32_t& d = distance_[c.index];
    if (after == Role::kTarget) {
      d = 0;
      lower_.push_back({c.index, 0});
      continue;
    }
    // A target gone, or a cell now blocked: whatever rested on it must look again.
    if (d < kNone) raise_.push_back({c.index, d});
    d = after == Role::kBlocked ? kBlocked : kNone;
    if (after == Role::kPassable) recompute_.push_back(c.index);
  }
  std::size_t raised = 0;
  if (!raise_.empty()) raised = raise();
  // Only targets and passable cells have a distance, so a finite one is a way through.
  auto recompute = [&](std::uint32_t i) {
    std::uint32_t best = kNone;
    for (const std::ptrdiff_t o : neighbours_) best = std::min(best, distance_[i + o]);
    if (best >= kNone) return;
    distance_[i] = best + 1;
    lower_.push_back({i, best + 1});
  };
  for (const std::uint32_t i : recompute_) recompute(i);
  for (std::size_t q = 0; q < raised; ++q) recompute(queue_[q].index);  // what raise() gave up
  if (!lower_.empty()) lower();
}

void DistanceField::sort_by_distance(std::vector<Entry>& entries) {
  const auto nearer = [](const Entry& a, const Entry& b) { return a.distance < b.distance; };
  // A step's seeds are a handful, often in order already, or a few dozen over a few levels.
  if (entries.size() <= 16) {
    for (std::size_t i = 1; i < entries.size(); ++i) {
      const Entry e = entries[i];
      std::size_t j = i;
      for (; j > 0 && nearer(e, entries[j - 1]); --j) entries[j] = entries[j - 1];
      entries[j] = e;
    }
    return;
  }
  const auto [low, high] = std::minmax_element(entries.begin(), entries.end(), nearer);
  const std::uint32_t first = low->distance, range = high->distance - first + 1;
  if (range > 4 * entries.size()) {
    std::sort(entries.begin(), entries.end(), nearer);
    return;
  }
  // Counting sort: a count per distance, then each entry to its place.
  counts_.assign(range + 1, 0);
  for (const Entry& e : entries) ++counts_[e.distance - first + 1];
  for (std::uint32_t d = 1; d <= range; ++d) counts_[d] += counts_[d - 1];
  sorted_.resize(entries.size());
  for (const Entry& e : entries) sorted_[counts_[e.distance - first]++] = e;
  entries.swap(sorted_);
}

template <class Visit>
std::size_t DistanceField::by_level(std::vector<Entry>& seeds, Visit&& visit, bool sort) {
  if (sort) sort_by_distance(seeds);
  // The queue is written through a pointer with room for a visit's four entries made
  // beforehand, so that a visit appends without a branch per neighbour.
  std::size_t seed = 0, head = 0, tail = 0;
  while (seed < seeds.size() || head < tail) {
    if (queue_.size() < tail + 4) queue_.resize(std::max<std::size_t>(64, 2 * queue_.size()));
    const bool from_seeds =
        seed < seeds.size() && (head == tail || seeds[seed].distance <= queue_[head].distance);
    const Entry e = from_seeds ? seeds[seed++] : queue_[head++];
    Entry* out = queue_.data() + tail;
    visit(e, out);
    tail = static_cast<std::size_t>(out - queue_.data());
  }
  return tail;
}

// Both passes keep the array and the offsets in locals: the queue they write could alias the
// members as far as the compiler knows, and reloading them costs more than the work.
std::size_t DistanceField::raise() {
  // Every cell of e's level that gives up its distance has done so by the time e is taken, so
  // a neighbour one level further that finds no other cell of e's level beside it has lost
  // all of its shortest ways.
  std::uint32_t* const distance = distance_.data();
  const std::array<std::ptrdiff_t, 4> neighbours = neighbours_;
  return by_level(
      raise_,
      [&](const Entry e, Entry*& out) {
        const std::uint32_t level = e.distance + 1;
        for (const std::ptrdiff_t o : neighbours) {
          std::uint32_t* const n = distance + e.index + o;
          if (*n != level) continue;
          // Bitwise on 0/1 ints: no short-circuit branches in this hot loop.
          const bool supported = (static_cast<int>(n[neighbours[0]] == e.distance) |
                                  static_cast<int>(n[neighbours[1]] == e.distance) |
                                  static_cast<int>(n[neighbours[2]] == e.distance) |
                                  static_cast<int>(n[neighbours[3]] == e.distance)) != 0;
          *n = supported ? level : kNone;
          *out = {static_cast<std::uint32_t>(n - distance), level};
          out += !supported;
        }
      },
      true);
}

void DistanceField::lower() {
  // Unlike raise(), this pass is right in any order: a cell shortened again is queued again
  // and its stale entries skipped. In order it does the least work, which only a big batch
  // (a whole map's field built at once) needs the sort for: a step's seeds are a few dozen,
  // almost in order already.
  const bool sort = lower_.size() > 64;
  std::uint32_t* const distance = distance_.data();
  const std::array<std::ptrdiff_t, 4> neighbours = neighbours_;
  by_level(
      lower_,
      [&](const Entry e, Entry*& out) {
        if (distance[e.index] != e.distance) return;  // shortened again since it was queued
        const std::uint32_t level = e.distance + 1;
        for (const std::ptrdiff_t o : neighbours) {
          std::uint32_t* const n = distance + e.index + o;
          // Targets are at 0; the rest that is not passable is kBlocked.
          const bool shorter = (*n > level) & (*n != kBlocked);
          *n = shorter ? level : *n;
          *out = {static_cast<std::uint32_t>(n - distance), level};
          out += shorter;
        }
      },
      sort);
}

std::size_t DistanceField::heap_bytes() const {
  return heap_bytes_of(distance_, raise_, lower_, queue_, recompute_, counts_, sorted_, deferred_,
                       is_deferred_);
}

}  // namespace svc::sim
