#pragma once
// How a particle is shared between grid control volumes: by area overlap, not by the cell
// of its centre. The particle's footprint is the square of the disc's cross-section area
// (side s = d √π / 2), clipped to the box; its weight in a control volume is the fraction
// of the footprint inside it. Because the footprint slides continuously across cell edges,
// voidage and coupling forces change smoothly as particles move (centre-in-cell counting
// makes them jump by a whole particle, which shows up as noise in ΔP and as false bubbles).
//
// The same rule serves three staggered grids: cell centres (voidage, ε at the particle),
// x-faces (u and the x-drag) and y-faces (v and the y-drag). Interpolating a field to the
// particle and spreading the particle's reaction back use the same weights, so the momentum
// the particles receive equals what the gas loses, to round-off.

#include <array>
#include <cstdint>
#include <vector>

namespace spa {

// One axis of a grid of control volumes: volume k spans [first_lo + k·h, first_lo + (k+1)·h]
// clipped to [0, length]; n volumes. Cells: first_lo = 0, n = cells. Faces: first_lo = −h/2,
// n = cells + 1 (the end volumes are half volumes).
struct Axis {
  double first_lo;
  double h;
  int n;
  double length;
};

// Up to two control volumes per axis share a footprint no wider than h.
struct AxisWeights {
  std::array<int, 2> index{0, 0};
  std::array<double, 2> weight{0.0, 0.0};
  int count = 0;
};

// Footprint [centre − half, centre + half] on one axis; requires 2·half ≤ h.
AxisWeights axis_weights(const Axis& a, double centre, double half);

// Side of the area-equivalent square of a disc of diameter d.
double footprint_side(double d);

// Spreading particles onto a grid in parallel, without races and with the same bits for
// any thread count. Each particle is filed under the lowest grid row its footprint
// touches; it then adds to rows first..first + 2 at most (two cell rows, or the face rows
// of a grid staggered by half a cell). Rows three apart therefore never add to the same
// control volume: `for_each` visits the rows in three passes (first % 3 = 0, 1, 2), rows of
// one pass in parallel, each row's particles in index order. A control volume so receives
// its shares in one fixed order, whatever the threads.
class RowSpread {
 public:
  // first_row[i] in [0, rows) for particle i.
  RowSpread(const std::vector<int>& first_row, int rows);

  // f(i) for every particle, in the order above.
  template <class F>
  void for_each(F&& f) const {
    const int rows = static_cast<int>(start_.size()) - 1;
    for (int pass = 0; pass < 3; ++pass) {
#pragma omp parallel for schedule(dynamic, 1)
      for (int row = pass; row < rows; row += 3)
        for (std::int32_t k = start_[static_cast<std::size_t>(row)]; k < start_[static_cast<std::size_t>(row) + 1]; ++k)
          f(static_cast<std::size_t>(particle_[static_cast<std::size_t>(k)]));
    }
  }

 private:
  std::vector<std::int32_t> start_, particle_;  // particles of row r: particle_[start_[r] .. start_[r + 1])
};

}  // namespace spa
