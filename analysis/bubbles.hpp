#pragma once
// Bubbles in a 2D voidage field, their size distribution, and their rise velocities.
//
// Detection (the paper's method): threshold the voidage ε at the bubble-boundary value
// ε_bcl, take the connected regions of ε > ε_bcl as bubbles, their area A_b (m²) and the
// equivalent-circle diameter D_b = sqrt(4 A_b / π) (m). The centroid (x, y) is the mean
// position of the region's cells (m).
//
// Rules, and why:
//  * Connected components (cv::connectedComponentsWithStats, 8-connectivity by default, as
//    cv::findContours traces), not contour areas. A region's cells are exactly the cells
//    above ε_bcl, so A_b = cells · dx · dy is exact for the thresholded field, and a dense
//    hole inside a bubble is not in the region: the bubble counts once with the hole's
//    area subtracted (what RETR_CCOMP's outer area minus hole area would give, without the
//    half-cell-per-edge bias of polygon areas through cell centres).
//  * Touching bubbles are one region, hence one bubble with the union area: that is what
//    thresholding sees and what the paper's A_b counts. 8-connectivity also joins two
//    regions touching only at a corner.
//  * Freeboard: per column, the bed surface is the lowest height above which ε stays
//    ≥ freeboard_eps up to the top. Cells above it are freeboard. They are added to the
//    thresholded mask, and any region that holds a freeboard cell or a cell of the top row
//    is freeboard, not a bubble — so a bubble erupting through the surface, or a gas
//    channel reaching the top, is never reported. Regions at the side walls or the bottom
//    are bubbles (wall bubbles, jets at the distributor count in the paper's sense).
//  * Regions of fewer than min_cells cells are dropped (default 4: one cell or a pair of
//    cells above ε_bcl is noise of the coarse-grained field, not a resolved bubble).
//
// Histogram: counts of D_b in bins [k w, (k+1) w), k = 0 … ceil(max / w) − 1; D_b at or
// above the last edge go to `overflow`. kDefaultBinWidthGroupD = 10 mm suits Group D beds
// (bubbles of several cm); the caller picks the width for other beds.
//
// Tracking: bubbles are matched one-to-one between successive snapshots. The cost of a
// pair is |c − p| / D_prev + area_weight · |A − A_prev| / max(A, A_prev), with p the
// predicted centroid (previous centroid + previous velocity · Δt; the previous centroid
// for a track seen once) and c the candidate centroid; pairs with |c − p| > max_distance ·
// D_prev are never matched. Pairs are taken greedily, lowest cost first (Hungarian would
// differ only for crowded, ambiguous frames, where a velocity from one Δt is doubtful
// anyway). An unmatched bubble starts a new track; an unmatched track ends (no gap
// bridging, so a bubble that splits keeps its id on the closer piece, the other starts a
// new track, and after a coalescence only one id continues).
// u_b = Δy / Δt between the two snapshots (m/s, y upward), so a bubble moving down has
// u_b < 0; it is NaN at a track's first appearance.
//
// Invalid input throws spa::ParameterError naming the parameter.

#include <cstddef>
#include <vector>

#include "analysis/vtk.hpp"

namespace spa::analysis {

struct Bubble {
  double x = 0.0, y = 0.0;  // centroid, m
  double area = 0.0;        // A_b, m²
  double D_b = 0.0;         // equivalent-circle diameter, m
  int cells = 0;            // cells above ε_bcl in the region
};

struct BubbleOptions {
  double freeboard_eps = 0.95;  // ε at and above which the top of a column is freeboard, -
  int min_cells = 4;            // smaller regions are dropped
  int connectivity = 8;         // 4 or 8
};

// Bubbles in `eps` with ε > eps_bcl, in order of their lowest-then-leftmost cell.
std::vector<Bubble> find_bubbles(const ScalarField& eps, double eps_bcl, const BubbleOptions& options = {});

inline constexpr double kDefaultBinWidthGroupD = 0.010;  // m
inline constexpr double kDefaultHistogramMax = 0.2;       // m, the width of the paper's Group D bed is 0.5

struct Histogram {
  std::vector<double> edges;  // counts.size() + 1 edges, m: 0, w, 2w, …
  std::vector<int> counts;    // counts[k]: edges[k] <= D_b < edges[k+1]
  int overflow = 0;           // D_b >= edges.back()
};

Histogram histogram(const std::vector<double>& D_b, double bin_width = kDefaultBinWidthGroupD,
                    double max = kDefaultHistogramMax);

struct TrackOptions {
  double max_distance = 1.0;  // largest centroid miss from the prediction, in D_b of the earlier bubble
  double area_weight = 1.0;   // weight of the relative area change in the cost, -
};

struct TrackedBubble {
  std::size_t snapshot = 0;  // index into the snapshots
  double t = 0.0;            // s
  int track = 0;             // track id, 0, 1, … in order of first appearance
  double x = 0.0, y = 0.0;   // m
  double area = 0.0;         // m²
  double D_b = 0.0;          // m
  double u_b = 0.0;          // rise velocity since the previous snapshot, m/s; NaN when first seen
};

// Rows ordered by snapshot, then track id. times must be strictly increasing, one per snapshot.
std::vector<TrackedBubble> track(const std::vector<std::vector<Bubble>>& snapshots, const std::vector<double>& times,
                                 const TrackOptions& options = {});

// The whole analysis of a snapshot sequence at each contour level: bubbles found, tracked
// and binned (histogram of D_b in bins of bin_width up to max_D_b).
struct BubbleLevel {
  double eps_bcl = 0.0;
  std::vector<TrackedBubble> bubbles;  // all snapshots, with u_b where tracked
  Histogram histogram;
};

std::vector<BubbleLevel> analyse_snapshots(const std::vector<ScalarField>& fields, const std::vector<double>& times,
                                           const std::vector<double>& eps_bcl, double bin_width, double max_D_b,
                                           const BubbleOptions& options = {});

// The tables `spa-validate bubbles` writes: bubbles.csv (snapshot, t, eps_bcl, id, track, x,
// y, area, D_b, u_b; u_b empty when untracked) and histogram.csv (eps_bcl, D_b_lo, D_b_hi,
// count; the overflow bin has D_b_hi = inf).
std::string bubbles_csv(const std::vector<BubbleLevel>& levels);
std::string histogram_csv(const std::vector<BubbleLevel>& levels);

}  // namespace spa::analysis
