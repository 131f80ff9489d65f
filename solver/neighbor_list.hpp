#pragma once
// Neighbour search: linked cells build a Verlet list with a skin.
//
// The list holds every pair whose centres are closer than r_i + r_j + range + skin, where
// `range` is the widest interaction beyond contact any model declares (0 for dry contact).
// It stays valid while no particle has moved more than skin/2 since the build, so
// `needs_rebuild` checks that displacement criterion. Building is O(N): particles are
// binned into cells at least one cutoff wide and each particle scans the nine cells
// around it.
//
// Layout: a half list in compressed rows. Pair p = (i, j) with j > i lives in row i
// (row_start[i] <= p < row_start[i+1], partner neighbors[p]); rows are ascending in j
// when the particles are stored in cell order (see cell_order).
//
// The force pass (dem.hpp) walks the rows in blocks of kBlock consecutive particles and
// sums a pair's force into both partners in place when they share a block; the reverse
// index lists, for each particle j, the pairs from other blocks in which j is the second
// partner, so those are gathered afterwards without atomics and in a fixed order. Blocks
// are fixed in size, not by thread, so the sums, and the bits, do not depend on the
// number of threads.

#include <cstdint>
#include <vector>

#include "particles.hpp"

namespace spa {

// Particles per block of the force pass. In cell order a particle's partners lie within
// one cell row or so of it, ~150 particles in the nightly bed and ~600 in the paper's, so
// at 1024 most pairs share a block; smaller blocks would send more pairs through the
// reverse index, larger ones leave threads idle at the end of the pass.
inline constexpr std::size_t kBlock = 1024;

class NeighborList {
 public:
  // Box [0, width] x [0, height] (m).
  NeighborList(double width, double height);

  // Skin (m, > 0) and interaction range beyond contact (m, >= 0); set before building.
  void set_cutoff(double skin, double range);

  // Stable order of the particles by cell (row-major), for the spatial sort that keeps
  // neighbours close in memory. order[i] is the index of the particle that goes to i.
  std::vector<std::int32_t> cell_order(const Particles& p) const;

  void build(const Particles& p);
  bool needs_rebuild(const Particles& p) const;

  // Restores a list saved with a checkpoint (positions at its build and its rows), so a
  // restarted run sees exactly the pairs, in the same order, as the run that saved it.
  void restore(std::vector<double> x_ref, std::vector<double> y_ref, std::vector<std::int32_t> row_start,
               std::vector<std::int32_t> neighbors);

  std::size_t pair_count() const { return neighbors_.size(); }
  const std::vector<std::int32_t>& row_start() const { return row_start_; }
  const std::vector<std::int32_t>& neighbors() const { return neighbors_; }
  // The first partner i of each pair.
  const std::vector<std::int32_t>& first() const { return first_; }
  // Pairs whose first partner lies in another block (kBlock), by second partner.
  const std::vector<std::int32_t>& reverse_start() const { return reverse_start_; }
  const std::vector<std::int32_t>& reverse_pairs() const { return reverse_pairs_; }
  const std::vector<double>& x_ref() const { return x_ref_; }
  const std::vector<double>& y_ref() const { return y_ref_; }
  double skin() const { return skin_; }
  double range() const { return range_; }
  std::int64_t builds() const { return builds_; }

 private:
  struct Grid {
    int nx, ny;
    double cell_w, cell_h;
  };
  Grid grid_for(const Particles& p) const;
  static int cell_of(const Grid& g, double x, double y);
  static std::vector<std::int32_t> cells_of(const Grid& g, const Particles& p);  // cell_of of each particle
  void build_indices(std::size_t n);  // first_ and the reverse index, from the rows

  double width_, height_, skin_, range_;
  std::vector<double> x_ref_, y_ref_;
  std::vector<std::int32_t> row_start_, neighbors_, first_;
  std::vector<std::int32_t> reverse_start_, reverse_pairs_;
  std::int64_t builds_ = 0;
};

}  // namespace spa
