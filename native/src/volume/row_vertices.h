// Internal: how the iso-surface extractors (the super spline's on Δ, the
// comparison models' on the Kuhn split) turn the triangle corners that rows
// of cells emit as edge keys into numbered vertices, in parallel and in an
// order that does not depend on the thread count.
//
// Every key has an owner row, which is certain to emit it too. A row
// numbers the keys it owns in order of first use (KeyTable) and marks the
// others foreign; join_rows then numbers the vertices row by row and looks
// the foreign corners up in their owners' tables. No global hash table or
// sort: each row's table is small and private to the thread that fills it.
#pragma once
#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "common/parallel.h"
#include "surfvol/errors.h"
#include "surfvol/isosurface.h"

namespace surfvol::detail {

// Key -> number in order of first insertion: open addressing with linear
// probing, grown at half load.
class KeyTable {
 public:
  uint32_t find_or_insert(uint64_t key) {
    if (2 * (keys_.size() + 1) > slots_.size()) grow();
    for (std::size_t s = slot(key);; s = (s + 1) & (slots_.size() - 1)) {
      if (slots_[s] == kEmpty) {
        slots_[s] = key;
        ids_[s] = uint32_t(keys_.size());
        keys_.push_back(key);
        return ids_[s];
      }
      if (slots_[s] == key) return ids_[s];
    }
  }
  // The number of a key, or kMissing.
  static constexpr std::size_t kMissing = ~std::size_t(0);
  std::size_t find(uint64_t key) const {
    if (slots_.empty()) return kMissing;
    for (std::size_t s = slot(key);; s = (s + 1) & (slots_.size() - 1)) {
      if (slots_[s] == key) return ids_[s];
      if (slots_[s] == kEmpty) return kMissing;
    }
  }
  std::size_t size() const { return keys_.size(); }
  const std::vector<uint64_t>& keys() const { return keys_; }

 private:
  static constexpr uint64_t kEmpty = ~uint64_t(0);
  std::size_t slot(uint64_t key) const { return std::size_t((key * 0x9E3779B97F4A7C15ull) >> shift_); }
  void grow() {
    const std::size_t capacity = std::max<std::size_t>(64, 2 * slots_.size());
    shift_ = 64 - std::countr_zero(capacity);
    slots_.assign(capacity, kEmpty);
    ids_.assign(capacity, 0);
    for (std::size_t i = 0; i < keys_.size(); ++i) {
      std::size_t s = slot(keys_[i]);
      while (slots_[s] != kEmpty) s = (s + 1) & (capacity - 1);
      slots_[s] = keys_[i];
      ids_[s] = uint32_t(i);
    }
  }
  std::vector<uint64_t> slots_;
  std::vector<uint32_t> ids_;
  std::vector<uint64_t> keys_;
  int shift_ = 64;
};

// What one row of cells emits.
struct RowOutput {
  KeyTable owned;
  std::vector<uint64_t> corners;  // 3 per triangle: owned id (high bit clear) or foreign key (high bit set)
  std::size_t active = 0, caps = 0;
};

// Keys must leave the high bit free for this mark.
inline constexpr uint64_t kForeignCorner = uint64_t(1) << 63;

// Row r's corner keys into out.corners: numbers for the keys row r owns
// (owner_row(key) == r), marked keys for the others.
template <class OwnerRow>
void number_row_corners(const std::vector<uint64_t>& corner_keys, std::size_t r, const OwnerRow& owner_row,
                        RowOutput& out) {
  out.corners.resize(corner_keys.size());
  for (std::size_t c = 0; c < corner_keys.size(); ++c) {
    const uint64_t k = corner_keys[c];
    out.corners[c] = owner_row(k) == r ? out.owned.find_or_insert(k) : (k | kForeignCorner);
  }
}

// The mesh's triangles and counts from all rows, with positions and normals
// sized (not computed); returns the key of every vertex, in vertex order.
template <class OwnerRow>
HugePageVector<uint64_t> join_rows(const std::vector<RowOutput>& rows, const OwnerRow& owner_row, int threads,
                                   IsosurfaceMesh& mesh) {
  const std::size_t num_rows = rows.size();
  std::vector<std::size_t> first_vertex(num_rows + 1, 0), first_corner(num_rows + 1, 0);
  for (std::size_t r = 0; r < num_rows; ++r) {
    first_vertex[r + 1] = first_vertex[r] + rows[r].owned.size();
    first_corner[r + 1] = first_corner[r] + rows[r].corners.size();
    mesh.active_cubes += rows[r].active;
    mesh.cap_triangles += rows[r].caps;
  }
  const std::size_t num_vertices = first_vertex[num_rows];
  if (num_vertices > std::size_t(std::numeric_limits<int32_t>::max()))
    throw InvalidInput("iso-surface has " + std::to_string(num_vertices) + " vertices, more than int32 indices allow");
  mesh.triangles.resize(first_corner[num_rows]);
  mesh.positions.resize(3 * num_vertices);
  mesh.normals.resize(3 * num_vertices);
  HugePageVector<uint64_t> keys(num_vertices);
  parallel_for(num_rows, threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t r = begin; r < end; ++r) {
      const RowOutput& row = rows[r];
      std::copy(row.owned.keys().begin(), row.owned.keys().end(), keys.begin() + std::ptrdiff_t(first_vertex[r]));
      for (std::size_t c = 0; c < row.corners.size(); ++c) {
        const uint64_t v = row.corners[c];
        std::size_t id;
        if (v & kForeignCorner) {
          const uint64_t k = v & ~kForeignCorner;
          const std::size_t owner = owner_row(k), owned = rows[owner].owned.find(k);
          // Not reached: the owner row emits every key it owns.
          if (owned == KeyTable::kMissing) throw Error("isosurface: internal error: key without owner");
          id = first_vertex[owner] + owned;
        } else {
          id = first_vertex[r] + std::size_t(v);
        }
        mesh.triangles[first_corner[r] + c] = int32_t(id);
      }
    }
  });
  return keys;
}

}  // namespace surfvol::detail
