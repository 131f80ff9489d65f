#pragma once
// Bubbles in a 2D voidage field, their size distribution, and their rise velocities.
//
// Detection (the paper's method): threshold the voidage ε at the bubble-boundary value
// ε_bcl, take the connected regions of ε > ε_bcl as bubbles, their area A_b (m²) and the
// equivalent-circle diameter D_b = sqrt(4 A_b / π) (m). The centroid (x, y) weighs each
// cell of the region by how far its voidage is past the contour, ε − ε_bcl (m): a cell
// enters and leaves the bubble with weight zero, so the centroid moves with the bubble
// instead of in whole cells. Measured on a coarse-grained 8-cell disc at 20 sub-cell
// offsets: within 0.12 cells (the 0/1 mask's mean: 0.18; a linearly interpolated contour
// did no better, 0.11). What makes u_b accurate is the fit over a track (below).
//
// Rules, and why:
//  * Connected components (cv::connectedComponents, 8-connectivity by default, as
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
//    channel reaching the top, is never reported. Regions at the side walls are bubbles
//    (wall bubbles). A region holding a cell of the bottom row is a jet at the
//    distributor, not a bubble, and is not reported either: the paper counts the bubbles
//    in the bed, and a jet's size is the distributor's, whose gas enters uniformly here
//    (issue 32: in the smoke beds every D_b of one band was such a four-cell jet).
//  * Regions of fewer than min_cells cells are dropped (default 4: one cell or a pair of
//    cells above ε_bcl is noise of the coarse-grained field, not a resolved bubble).
//
// Histogram: counts of D_b in bins [k w, (k+1) w), k = 0 … ceil(max / w) − 1; D_b at or
// above the last edge go to `overflow`. kDefaultBinWidthGroupD = 10 mm suits Group D beds
// (bubbles of several cm); the caller picks the width for other beds.
//
// Tracking links a bubble's snapshots into a track, by these rules:
//  * Prediction: a track is expected at its last centroid plus its last velocity times the
//    time since it was last seen (at its last centroid when seen once).
//  * Gate: a bubble of the next snapshot can belong to a track only if its centroid lies
//    within max_distance · D_b (of the track's last bubble) of that prediction.
//  * Only an unambiguous pair continues a track: the track has that one bubble in its
//    gate, and that bubble is in no other track's gate. Two or more bubbles in one gate
//    is a split (or a neighbour too close to tell apart), one bubble in two or more gates a
//    merge: either way the centroid jumps, so every track involved ends and every bubble
//    involved starts a new track. No guess hands a track to the wrong fragment.
//  * Gap: a track with nothing in its gate may miss up to max_gap snapshots (default one,
//    e.g. a bubble that dips below min_cells once) and continue; then it ends.
//  * A bubble in no gate starts a new track.
// Rise velocity, m/s, y upward (a bubble moving down has u_b < 0):
//  * u_b: the slope of a least-squares fit of y(t) over all snapshots of the track, with
//    its standard error u_b_se; NaN for tracks of fewer than kMinTrackSnapshots, and the
//    same on every row of a track. The fit averages the centroids' remaining sub-cell
//    error over the track instead of dividing one cell's error by one step.
//  * u_b_step: Δy / Δt since the track's previous snapshot; NaN at its first.
//
// Invalid input throws spa::ParameterError naming the parameter.

#include <cstddef>
#include <string>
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

// A bin width the sample supports (Freedman and Diaconis): 2 IQR / n^(1/3), quartiles by
// linear interpolation between order statistics. Where the sample is dense a bin then
// holds about n^(1/3) values, so a hundred bubbles fill a handful of bins instead of a comb
// of ones and twos. With fewer than 4 values, or no spread between the quartiles: a tenth
// of the range; 0 for an empty or constant sample.
double sample_bin_width(std::vector<double> x);

struct TrackOptions {
  double max_distance = 1.0;  // gate radius around the prediction, in D_b of the track's last bubble
  int max_gap = 1;            // snapshots a track may miss and still continue
};

inline constexpr std::size_t kMinTrackSnapshots = 3;  // fewest snapshots a u_b fit takes

struct TrackedBubble {
  std::size_t snapshot = 0;  // index into the snapshots
  double t = 0.0;            // s
  int track = 0;             // track id, 0, 1, … in order of first appearance
  double x = 0.0, y = 0.0;   // m
  double area = 0.0;         // m²
  double D_b = 0.0;          // m
  double u_b = 0.0;          // the track's rise velocity (fit), m/s; NaN below kMinTrackSnapshots
  double u_b_se = 0.0;       // its standard error, m/s; NaN with u_b
  double u_b_step = 0.0;     // rise velocity since the track's previous snapshot, m/s; NaN when first seen
};

// One track: what a u_b-against-D_b plot or a u_b distribution counts once.
struct BubbleTrack {
  int track = 0;
  std::size_t snapshots = 0;
  double t_first = 0.0, t_last = 0.0;  // s
  double D_b = 0.0;                    // mean over its snapshots, m
  double u_b = 0.0, u_b_se = 0.0;      // m/s, as on its rows
};

// Rows ordered by snapshot, then track id. times must be strictly increasing, one per snapshot.
std::vector<TrackedBubble> track(const std::vector<std::vector<Bubble>>& snapshots, const std::vector<double>& times,
                                 const TrackOptions& options = {});

// The tracks of track()'s rows, in order of id.
std::vector<BubbleTrack> tracks_of(const std::vector<TrackedBubble>& rows);

// The whole analysis of a snapshot sequence at each contour level: bubbles found, tracked
// and binned (histogram of D_b in bins of bin_width up to max_D_b).
struct BubbleLevel {
  double eps_bcl = 0.0;
  std::vector<TrackedBubble> bubbles;  // all snapshots, with u_b where tracked
  std::vector<BubbleTrack> tracks;     // tracks_of(bubbles)
  Histogram histogram;
};

// u_b of the tracks that have one (kMinTrackSnapshots or more), one value per track.
std::vector<double> rise_velocities(const BubbleLevel& level);

std::vector<BubbleLevel> analyse_snapshots(const std::vector<ScalarField>& fields, const std::vector<double>& times,
                                           const std::vector<double>& eps_bcl, double bin_width, double max_D_b,
                                           const BubbleOptions& options = {});

// The tables `spa-validate bubbles` writes: bubbles.csv (snapshot, t, eps_bcl, id, track, x,
// y, area, D_b, u_b, u_b_se, u_b_step; empty where NaN; u_b repeats on a track's rows, so
// count it once per eps_bcl and track) and histogram.csv (eps_bcl, D_b_lo, D_b_hi, count;
// the overflow bin has D_b_hi = inf).
std::string bubbles_csv(const std::vector<BubbleLevel>& levels);
std::string histogram_csv(const std::vector<BubbleLevel>& levels);

}  // namespace spa::analysis
