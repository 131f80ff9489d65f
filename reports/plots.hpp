#pragma once
// The nightly report's plots, drawn by gnuplot from an analysed Study (analysis/study.hpp). Each plot is three
// files in out_dir besides its pictures: <id>.dat (the numbers, in the plot's units, one
// gnuplot `index` block per curve), <id>.gp (the script that reads it and draws both
// pictures; rerun it by hand to restyle) and <id>.gp.log (gnuplot's output).
//
// Ids, one per scenario with the data (the report links to them):
//   defluidization_<scenario>  dP against u0 on the defluidization branch, Ergun fit and
//                              plateau, u_mf of each m, Wen–Yu u_mf
//   H_L_<scenario>             H_L(t), mean height of the lower-half particles
//   bubble_sizes_<scenario>    histograms of D_b, one panel per eps_bcl
//   bubble_cdf_<scenario>      empirical distribution of D_b, every seed of an m pooled, one
//                              panel per eps_bcl (what the KS and W1 bands compare)
//   rise_velocity_<scenario>   u_b of each track against its mean D_b, one panel per eps_bcl,
//                              Davidson & Harrison line
//   bed_<scenario>_<k>         particles to scale coloured by half set, at the paper's k-th
//                              instant (k = 0, 1, …; the last snapshot when the paper has none)
//   voidage_<scenario>         voidage map of the middle snapshot with eps_bcl contours
// Curves are m = 1, 3, 6, each from its lowest seed (bubble_cdf: all its seeds); a study holding control-arm runs
// (naive) gets them dashed (open points) beside SPA's at m = 3 and 6. Only the struct members of Study are
// read. Missing data drops that curve, panel or plot; an unreadable snapshot file, or
// gnuplot failing, throws (naming the file).

#include <string>
#include <vector>

#include "analysis/study.hpp"
#include "reports/history.hpp"

namespace spa::reports {

struct Plot {
  std::string id, title, scenario, png, svg;  // png, svg: file names relative to out_dir; svg "" when PNG only
  std::string caption;                        // what a reader should see in it (plot_caption)
};

// The caption of a plot kind, by its id: what to look at and what agreement looks like.
std::string plot_caption(const std::string& id);

// Every plot the study's data allows, into out_dir (created).
std::vector<Plot> draw_plots(const analysis::Study& study, const std::string& out_dir);

// The history page's trends (reports/history.hpp): one plot per band, its measured value in
// each set (x: the sets, oldest first, labelled by date), a line per m and arm in the
// colours of every other plot, the band's edges dashed.
std::vector<Plot> draw_history_plots(const std::vector<HistorySet>& sets, const std::vector<Series>& series,
                                     const std::string& out_dir);

// Two result sets overlaid (compare DIR_A DIR_B): the same ids, curves of A solid (filled
// points) and of B dashed (open points); beds and voidage maps get one row of panels each.
std::vector<Plot> draw_comparison_plots(const analysis::Study& a, const analysis::Study& b, const std::string& label_a,
                                        const std::string& label_b, const std::string& out_dir);

}  // namespace spa::reports
