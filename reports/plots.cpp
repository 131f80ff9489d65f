#include "plots.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "analysis/vtk.hpp"
#include "reports/gnuplot.hpp"
#include "analysis/correlations.hpp"
#include "analysis/vtk_particles.hpp"
#include "solver/constants.hpp"
#include "solver/spa/scaling.hpp"

namespace spa::reports {
namespace {

namespace fs = std::filesystem;

// Instants of the paper's bed snapshot figures. A scenario not listed gets its last snapshot.
struct PaperInstants {
  const char* scenario;
  std::vector<double> t;  // s
  const char* figure;
};
const std::vector<PaperInstants>& paper_instants() {
  static const std::vector<PaperInstants> table = {
      {"group_d_dry", {0.79, 1.31, 2.36}, "Fig 3"},
      {"group_a_homogeneous", {1.14, 1.80}, "Fig 5"},
      {"group_d_wet", {0.79, 1.31}, "Fig 9"},
  };
  return table;
}

// Okabe & Ito's colour-blind-safe palette: one colour per m, one per eps_bcl level.
std::string m_colour(int m) {
  switch (m) {
    case 1: return "#0072b2";
    case 3: return "#e69f00";
    case 6: return "#009e73";
    default: return "#555555";
  }
}
std::string level_colour(std::size_t k) {
  static const std::array<const char*, 5> colours = {"#d55e00", "#0072b2", "#009e73", "#cc79a7", "#f0e442"};
  return colours[k % colours.size()];
}

// A gnuplot single-quoted string: nothing is special inside but the quote, written twice.
std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// Numbers in scripts and titles: six digits keep axis ranges exact enough; three are what a
// reader compares in a legend (u_mf).
std::string num(double v, int digits = 6) {
  std::ostringstream out;
  out.precision(digits);
  out << v;
  return out.str();
}

// The .dat file: blocks separated by two blank lines, addressed in the script by `index`.
class Data {
 public:
  Data() { text_.precision(std::numeric_limits<double>::max_digits10); }
  int block(const std::string& what) {
    if (blocks_ > 0) text_ << "\n\n";
    text_ << "# " << what << '\n';
    return blocks_++;
  }
  void row(std::initializer_list<double> values) {
    const char* sep = "";
    for (double v : values) {
      text_ << sep << v;
      sep = " ";
    }
    text_ << '\n';
  }
  void scan_break() { text_ << '\n'; }  // between grid rows, for splot and `with image`
  std::string text() const { return text_.str(); }

 private:
  std::ostringstream text_;
  int blocks_ = 0;
};

struct Figure {
  Figure(std::string id_, std::string title_, std::string scenario_)
      : id(std::move(id_)), title(std::move(title_)), scenario(std::move(scenario_)) {}
  std::string id, title, scenario;
  int width = 900, height = 600;  // px; the SVG gets the same size
  bool svg = true;                // false: PNG only (see kMaxSvgCircles)
  Data data;
  std::string body;  // gnuplot commands drawing from the variable `data`, the .dat name
};

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

// The one writer: data, script (the body once per terminal, after a reset, because a
// multiplot cannot be replotted on another terminal), gnuplot, and the Plot naming the files.
Plot render(const Figure& f, const fs::path& dir) {
  const std::string dat = f.id + ".dat", gp = f.id + ".gp";
  write_text(dir / dat, f.data.text());
  std::ostringstream s;
  s << "# " << f.title << "\n# Written by spa-validate (reports/plots.cpp) with " << dat << "; rerun: gnuplot " << gp
    << "\n";
  s << "cd " << quote(fs::absolute(dir).string()) << "\ndata = " << quote(dat) << "\nset encoding utf8\n";
  const std::string size = " size " + std::to_string(f.width) + "," + std::to_string(f.height);
  for (const auto& [terminal, ext] : {std::pair{"pngcairo", "png"}, std::pair{"svg", "svg"}}) {
    if (std::string(ext) == "svg" && !f.svg) continue;
    s << "\nset terminal " << terminal << size << " noenhanced font 'Sans,11'\nset output "
      << quote(f.id + "." + ext) << "\nreset\n"
      << f.body << "set output\n";
  }
  write_text(dir / gp, s.str());
  run_gnuplot((dir / gp).string());
  return Plot{f.id, f.title, f.scenario, f.id + ".png", f.svg ? f.id + ".svg" : "", plot_caption(f.id)};
}

// A result set; the label is empty when there is only one. A control arm's view of the
// study (analysis::control_arm) shares m = 1 with SPA, which is drawn once, from SPA.
struct Source {
  const analysis::Study* study;
  std::string label;
  bool shares_original = false;
};

// The run shown for one m of one source: its lowest seed.
struct Curve {
  std::size_t source;
  int m;
  const analysis::RunAnalysis* run;
};

// The shown runs of a scenario that pass `has_data`, by source then m.
std::vector<Curve> curves(const std::vector<Source>& sources, const std::string& scenario,
                          const std::function<bool(const analysis::RunAnalysis&)>& has_data) {
  std::vector<Curve> out;
  for (std::size_t s = 0; s < sources.size(); ++s) {
    for (int m : kPaperMagnifications) {
      if (m == 1 && sources[s].shares_original) continue;
      const analysis::RunAnalysis* best = nullptr;
      for (const analysis::RunAnalysis& r : sources[s].study->runs)
        if (r.scenario == scenario && r.m == m && (!best || r.seed < best->seed)) best = &r;
      if (best && has_data(*best)) out.push_back({s, m, best});
    }
  }
  return out;
}

std::string label(const std::vector<Source>& sources, const Curve& c, const std::string& text) {
  const std::string& source = sources[c.source].label;
  return source.empty() ? text : source + ": " + text;
}
std::string m_text(const Curve& c) { return "m = " + std::to_string(c.m); }

// Source A solid lines and filled points, source B dashed lines and open points.
std::string line_style(const Curve& c, const std::string& colour) {
  return "lc rgb '" + colour + "' lw 2 dt " + (c.source == 0 ? "1" : "2");
}
std::string point_style(const Curve& c, const std::string& colour) {
  return "lc rgb '" + colour + "' pt " + (c.source == 0 ? "7" : "6") + " ps 0.8";
}

std::string title_suffix(const std::vector<Source>& sources) {
  if (sources.size() < 2) return "";
  return " (" + sources[0].label + " solid, " + sources[1].label + " dashed)";
}

// One element of a plot command drawing block `index` of the data file.
std::string element(int index, const std::string& columns, const std::string& style, const std::string& title) {
  return "data index " + std::to_string(index) + " using " + columns + " " + style +
         (title.empty() ? " notitle" : " title " + quote(title));
}
std::string plot_command(const std::vector<std::string>& elements) {
  std::string out = "plot ";
  for (std::size_t i = 0; i < elements.size(); ++i) out += (i ? ", \\\n     " : "") + elements[i];
  return out + "\n";
}

// Panels in a grid. Maps (beds, voidage) get fixed margins and spacing, in screen
// fractions, so that a key placed in screen coordinates (shared_key) shrinks no panel and
// the picture can be sized to its equal-aspect panels (size_for_maps).
constexpr double kMapLeft = 0.06, kMapBottom = 0.14, kMapTop = 0.88, kMapSpacingX = 0.06, kMapSpacingY = 0.1;
std::string multiplot(int rows, int cols, const std::string& title, double map_right_margin = 0.0) {
  std::string out = "set multiplot layout " + std::to_string(rows) + "," + std::to_string(cols) + " title " + quote(title);
  if (map_right_margin > 0.0)
    out += " margins " + num(kMapLeft) + "," + num(map_right_margin) + "," + num(kMapBottom) + "," + num(kMapTop) +
           " spacing " + num(kMapSpacingX) + "," + num(kMapSpacingY);
  return out + "\n";
}
// Picture size for rows × cols map panels of aspect height / width.
void size_for_maps(Figure& f, int rows, int cols, double aspect, double right_margin) {
  f.width = std::min(1600, 420 * cols + 100);
  const double panel_w = f.width * (right_margin - kMapLeft - kMapSpacingX * (cols - 1)) / cols;
  const double panels_h = kMapTop - kMapBottom - kMapSpacingY * (rows - 1);
  f.height = std::clamp(static_cast<int>(rows * panel_w * aspect / panels_h), 400, 1600);
}
// Room at the right of voidage maps for their one colour box.
constexpr double kVoidageRight = 0.88, kBedRight = 0.97;
std::string shared_key(bool first_panel) {
  return first_panel ? "set key at screen 0.5,0.04 center horizontal\n" : "unset key\n";
}

std::vector<std::string> scenarios_of(const std::vector<Source>& sources) {
  std::set<std::string> names;
  for (const Source& s : sources)
    for (const analysis::RunAnalysis& r : s.study->runs) names.insert(r.scenario);
  return {names.begin(), names.end()};
}

std::optional<Figure> defluidization_plot(const std::vector<Source>& sources, const std::string& scenario) {
  const std::vector<Curve> cs =
      curves(sources, scenario, [](const analysis::RunAnalysis& r) { return !r.defluidization.empty(); });
  if (cs.empty()) return std::nullopt;
  double max_dP = 0.0;
  for (const Curve& c : cs) {
    for (const analysis::UmfSample& s : c.run->defluidization) max_dP = std::max(max_dP, s.dP);
    if (c.run->umf) max_dP = std::max(max_dP, c.run->umf->plateau_dP);
    max_dP = std::max(max_dP, c.run->dP_weight);
  }
  // kPa once the numbers need four digits in Pa.
  const bool kPa = max_dP >= 1000.0;
  const double scale = kPa ? 1e-3 : 1.0;
  Figure f{"defluidization_" + scenario,
           scenario + ": pressure drop on defluidization" + title_suffix(sources), scenario};
  std::vector<std::string> elements;
  std::string labels;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const Curve& c = cs[i];
    const std::string colour = m_colour(c.m);
    const int points = f.data.block(label(sources, c, m_text(c)) + ": defluidization branch, u0 (m/s), dP");
    double max_u0 = 0.0;
    for (const analysis::UmfSample& s : c.run->defluidization) {
      f.data.row({s.u0, s.dP * scale});
      max_u0 = std::max(max_u0, s.u0);
    }
    // A branch without a fit says so in its legend entry (issue 32); the verdict's note says why.
    const std::string no_fit = c.run->umf ? "" : ", no u_mf fit (the verdict's note says why)";
    elements.push_back(element(points, "1:2", "with points " + point_style(c, colour), label(sources, c, m_text(c) + no_fit)));
    // The weight-line estimator (analysis/umf.hpp): where the fixed-bed fit meets the weight.
    if (const auto& w = c.run->umf_weight_line) {
      const int mark = f.data.block(label(sources, c, m_text(c)) + ": weight-line u_mf (m/s), weight per area");
      f.data.row({w->u_mf, w->plateau_dP * scale});
      elements.push_back(element(mark, "1:2", "with points lc rgb '" + colour + "' pt " + (c.source == 0 ? "9" : "8") + " ps 2",
                                 label(sources, c, m_text(c) + " weight line, u_mf = " + num(w->u_mf, 3) + " m/s")));
    }
    if (!c.run->umf) continue;
    const analysis::UmfFit& fit = *c.run->umf;
    // The fitted model: a u0 + b u0² up to u_mf, then the plateau to the largest u0.
    const int model = f.data.block(label(sources, c, m_text(c)) + ": Ergun fit to u_mf, then plateau");
    constexpr int kSegments = 40;
    for (int k = 0; k <= kSegments; ++k) {
      const double u = fit.u_mf * k / kSegments;
      f.data.row({u, (fit.a * u + fit.b * u * u) * scale});
    }
    f.data.row({std::max(max_u0, fit.u_mf), fit.plateau_dP * scale});
    elements.push_back(element(model, "1:2", "with lines " + line_style(c, colour),
                               label(sources, c, m_text(c) + " fit, u_mf = " + num(fit.u_mf, 3) + " m/s")));
    labels += "set label " + quote("u_mf " + label(sources, c, m_text(c))) + " at " + num(fit.u_mf) + "," +
              num(fit.plateau_dP * scale) + " point pt " + (c.source == 0 ? "5" : "4") + " ps 1.5 lc rgb '" + colour +
              "' tc rgb '" + colour + "' offset 0.8," + num(-1.2 * (static_cast<double>(i) + 1.0)) + "\n";
  }
  // The bed's weight per area, the plateau of a fluidized bed (the same for every m): a
  // branch that stays well below it never fluidized (analysis::kFluidizedWeightFraction).
  if (const double w = cs.front().run->dP_weight; w > 0.0) {
    double max_u0 = 0.0;
    for (const Curve& c : cs) max_u0 = std::max(max_u0, c.run->u0_max);
    const int line = f.data.block("bed weight less buoyancy per area (Pa)");
    f.data.row({0.0, w * scale});
    f.data.row({max_u0, w * scale});
    elements.push_back(element(line, "1:2", "with lines lc rgb '#888888' lw 1 dt 3",
                               "bed weight per area = " + num(w * scale, 3) + (kPa ? " kPa" : " Pa")));
  }
  // Wen & Yu is a property of the original particle, the same for every m of a scenario.
  if (const double wy = cs.front().run->umf_wen_yu; wy > 0.0) {
    const int line = f.data.block("Wen-Yu u_mf (m/s)");
    f.data.row({wy, 0.0});
    f.data.row({wy, 1.1 * max_dP * scale});
    elements.push_back(element(line, "1:2", "with lines lc rgb 'black' lw 1.5 dt 2",
                               "Wen-Yu u_mf = " + num(wy, 3) + " m/s"));
  }
  f.body = "set grid\nset key left top\nset xlabel 'u0 (m/s)'\nset ylabel 'dP (" + std::string(kPa ? "kPa" : "Pa") +
           ")'\nset xrange [0:*]\nset yrange [0:*]\nset title " + quote(f.title) + "\n" + labels +
           plot_command(elements);
  return f;
}

std::optional<Figure> mixing_plot(const std::vector<Source>& sources, const std::string& scenario) {
  const std::vector<Curve> cs = curves(sources, scenario, [](const analysis::RunAnalysis& r) {
    return !r.H_L.empty() && !r.t.empty();
  });
  if (cs.empty()) return std::nullopt;
  Figure f{"H_L_" + scenario, scenario + ": mean height of the lower-half particles H_L(t)" + title_suffix(sources),
           scenario};
  std::vector<std::string> elements;
  for (const Curve& c : cs) {
    const int k = f.data.block(label(sources, c, m_text(c)) + ": t (s), H_L (mm)");
    for (std::size_t i = 0; i < std::min(c.run->t.size(), c.run->H_L.size()); ++i)
      f.data.row({c.run->t[i], c.run->H_L[i] * 1e3});
    elements.push_back(element(k, "1:2", "with lines " + line_style(c, m_colour(c.m)), label(sources, c, m_text(c))));
  }
  f.body = "set grid\nset key left top\nset xlabel 't (s)'\nset ylabel 'H_L (mm)'\nset title " + quote(f.title) +
           "\n" + plot_command(elements);
  return f;
}

bool has_histogram(const analysis::BubbleLevel& l) {
  const analysis::Histogram& h = l.histogram;
  return h.edges.size() == h.counts.size() + 1 && std::any_of(h.counts.begin(), h.counts.end(), [](int n) { return n > 0; });
}

bool has_rise_velocities(const analysis::BubbleLevel& l) { return !analysis::rise_velocities(l).empty(); }

// The eps_bcl levels at which a shown run has something to draw (`has`), in first-seen
// order. Levels are matched by value, so one run's extra level does not shift the others.
std::vector<double> levels_where(const std::vector<Curve>& cs, bool (*has)(const analysis::BubbleLevel&)) {
  std::vector<double> levels;
  for (const Curve& c : cs)
    for (const analysis::BubbleLevel& l : c.run->bubbles)
      if (has(l) && std::find(levels.begin(), levels.end(), l.eps_bcl) == levels.end()) levels.push_back(l.eps_bcl);
  return levels;
}

int grid_cols(std::size_t panels) { return static_cast<int>(std::min<std::size_t>(panels, 3)); }
int grid_rows(std::size_t panels) { return static_cast<int>((panels + 2) / 3); }

std::optional<Figure> bubble_size_plot(const std::vector<Source>& sources, const std::string& scenario) {
  const std::vector<Curve> cs = curves(sources, scenario, [](const analysis::RunAnalysis& r) { return !r.bubbles.empty(); });
  const std::vector<double> levels = levels_where(cs, has_histogram);
  if (levels.empty()) return std::nullopt;
  Figure f{"bubble_sizes_" + scenario, scenario + ": bubble size distribution, all snapshots" + title_suffix(sources),
           scenario};
  f.width = 450 * grid_cols(levels.size()) + 100;
  f.height = (450 + 25 * static_cast<int>(cs.size())) * grid_rows(levels.size()) + 60;
  f.body = multiplot(grid_rows(levels.size()), grid_cols(levels.size()), f.title);
  // Clustered boxes: bin k holds one box per curve, side by side in curve order. The bins
  // are one width for every curve of a panel, the width the panel's pooled sample supports.
  const double slots = static_cast<double>(cs.size());
  const auto D_b_of = [](const analysis::BubbleLevel& l) {
    std::vector<double> d;
    for (const analysis::TrackedBubble& b : l.bubbles) d.push_back(b.D_b);
    return d;
  };
  for (std::size_t p = 0; p < levels.size(); ++p) {
    std::vector<double> pooled;
    for (const Curve& c : cs)
      if (const analysis::BubbleLevel* level = c.run->level(levels[p]))
        for (double d : D_b_of(*level)) pooled.push_back(d);
    const double width = analysis::sample_bin_width(pooled);
    const double top = pooled.empty() ? 0.0 : *std::max_element(pooled.begin(), pooled.end()) + width;
    std::vector<std::string> elements;
    double x_max = 0.0;
    int n_max = 1;
    for (std::size_t slot = 0; slot < cs.size(); ++slot) {
      const Curve& c = cs[slot];
      const analysis::BubbleLevel* level = c.run->level(levels[p]);
      if (!level || !has_histogram(*level)) continue;
      const analysis::Histogram h = width > 0.0 ? analysis::histogram(D_b_of(*level), width, top) : level->histogram;
      for (int count : h.counts) n_max = std::max(n_max, count);
      const int k = f.data.block(label(sources, c, m_text(c)) + ", eps_bcl = " + num(levels[p]) +
                                 ": box centre D_b (mm), N_b, box width (mm)");
      for (std::size_t b = 0; b < h.counts.size(); ++b) {
        const double lo = h.edges[b] * 1e3, w = (h.edges[b + 1] - h.edges[b]) * 1e3;
        f.data.row({lo + w * (static_cast<double>(slot) + 0.5) / slots, static_cast<double>(h.counts[b]), w / slots});
        if (h.counts[b] > 0) x_max = std::max(x_max, lo + w);
      }
      const std::string over = h.overflow > 0 ? " (+" + std::to_string(h.overflow) + " above " +
                                                    num(h.edges.back() * 1e3) + " mm)"
                                              : "";
      const std::string fill = c.source == 0 ? "fs solid 0.6 border fc rgb '" + m_colour(c.m) + "'" : "fs empty";
      elements.push_back(element(k, "1:2:3", "with boxes " + fill + " " + line_style(c, m_colour(c.m)),
                                 label(sources, c, m_text(c)) + over));
    }
    const std::string bins =
        width > 0.0 ? ": " + num(width * 1e3, 2) + " mm bins, " + std::to_string(pooled.size()) + " bubbles" : "";
    // Counts are whole: a tick step of 1, 2 or 5 times a power of ten, at most eight ticks.
    int tick = 1;
    for (int scale = 1; tick * 8 < n_max; scale *= 10)
      for (int f : {1, 2, 5})
        if (tick * 8 < n_max) tick = f * scale;
    f.body += "set grid ytics\nset key below Left reverse\nset xlabel 'D_b (mm)'\nset ylabel 'N_b (-)'\nset title " +
              quote("ε_bcl = " + num(levels[p]) + bins) + "\nset xrange [0:" + num(x_max) +
              "]\nset yrange [0:*]\nset ytics " + std::to_string(tick) + "\n" + plot_command(elements);
  }
  f.body += "unset multiplot\n";
  return f;
}

// The empirical distribution of D_b at each eps_bcl, every seed of an m pooled: what the KS
// bands test (their largest vertical gap) and the W1 bands measure (the area between two).
std::optional<Figure> bubble_cdf_plot(const std::vector<Source>& sources, const std::string& scenario) {
  const std::vector<Curve> cs = curves(sources, scenario, [](const analysis::RunAnalysis& r) { return !r.bubbles.empty(); });
  const std::vector<double> levels = levels_where(cs, has_histogram);
  if (levels.empty()) return std::nullopt;
  Figure f{"bubble_cdf_" + scenario, scenario + ": distribution of D_b, the seeds pooled" + title_suffix(sources), scenario};
  f.width = 450 * grid_cols(levels.size()) + 100;
  f.height = (450 + 25 * static_cast<int>(cs.size())) * grid_rows(levels.size()) + 60;
  f.body = multiplot(grid_rows(levels.size()), grid_cols(levels.size()), f.title);
  for (double eps : levels) {
    std::vector<std::string> elements;
    for (const Curve& c : cs) {
      std::vector<double> d;
      std::vector<int> seeds;
      for (const analysis::RunAnalysis& r : sources[c.source].study->runs)
        if (r.scenario == scenario && r.m == c.m)
          if (const analysis::BubbleLevel* l = r.level(eps)) {
            const std::vector<double> x = analysis::diameters(*l);
            d.insert(d.end(), x.begin(), x.end());
            seeds.push_back(r.seed);
          }
      if (d.empty()) continue;
      std::sort(d.begin(), d.end());
      const std::string what = label(sources, c, m_text(c)) + " (seeds " + analysis::seeds_text(seeds) + ": " +
                               std::to_string(d.size()) + ")";
      const int k = f.data.block(what + ", eps_bcl = " + num(eps) + ": D_b (mm), share of bubbles at or below it");
      f.data.row({d.front() * 1e3, 0.0});
      for (std::size_t i = 0; i < d.size(); ++i)
        f.data.row({d[i] * 1e3, static_cast<double>(i + 1) / static_cast<double>(d.size())});
      elements.push_back(element(k, "1:2", "with steps " + line_style(c, m_colour(c.m)), what));
    }
    // Inside, top left: a distribution function leaves that corner empty.
    f.body += "set grid\nset key left top Left reverse opaque\nset xlabel 'D_b (mm)'\nset ylabel 'share of bubbles (-)'\nset title " +
              quote("ε_bcl = " + num(eps)) + "\nset xrange [0:*]\nset yrange [0:1]\n" + plot_command(elements);
  }
  f.body += "unset multiplot\n";
  return f;
}

bool has_rise_velocity(const analysis::RunAnalysis& r) {
  return std::any_of(r.bubbles.begin(), r.bubbles.end(), has_rise_velocities);
}

// A panel per eps_bcl, as the histograms have, and each m in its own colour, as everywhere.
std::optional<Figure> rise_velocity_plot(const std::vector<Source>& sources, const std::string& scenario) {
  const std::vector<Curve> cs = curves(sources, scenario, has_rise_velocity);
  const std::vector<double> levels = levels_where(cs, has_rise_velocities);
  if (levels.empty()) return std::nullopt;
  Figure f{"rise_velocity_" + scenario, scenario + ": bubble rise velocity per track" + title_suffix(sources), scenario};
  f.width = 450 * grid_cols(levels.size()) + 100;
  f.height = (450 + 25 * static_cast<int>(cs.size() + 1)) * grid_rows(levels.size()) + 60;
  f.body = "g = " + num(kGravity) + "\n# Davidson & Harrison (1963), D_b in mm\ndavidson(D) = " + num(analysis::kDavidsonHarrison) +
           "*sqrt(g*D/1000.0)\n" + multiplot(grid_rows(levels.size()), grid_cols(levels.size()), f.title);
  for (double eps : levels) {
    std::vector<std::string> elements;
    double d_max = 0.0;
    for (const Curve& c : cs) {
      const analysis::BubbleLevel* level = c.run->level(eps);
      if (!level || !has_rise_velocities(*level)) continue;
      const int k = f.data.block(label(sources, c, m_text(c)) + ", eps_bcl = " + num(eps) +
                                 ": per track, mean D_b (mm), u_b and its standard error (m/s)");
      for (const analysis::BubbleTrack& t : level->tracks)
        if (std::isfinite(t.u_b)) {
          f.data.row({t.D_b * 1e3, t.u_b, t.u_b_se});
          d_max = std::max(d_max, t.D_b * 1e3);
        }
      elements.push_back(element(k, "1:2:3", "with yerrorbars " + point_style(c, m_colour(c.m)), label(sources, c, m_text(c))));
    }
    elements.push_back("davidson(x) lc rgb 'black' lw 2 title '" + num(analysis::kDavidsonHarrison) +
                       " sqrt(g D_b), Davidson & Harrison (1963)'");
    f.body += "set grid\nset key below Left reverse\nset xlabel 'mean D_b of the track (mm)'\nset ylabel 'u_b (m/s)'\nset title " +
              quote("ε_bcl = " + num(eps)) + "\nset xrange [0:" + num(1.1 * d_max) + "]\n" + plot_command(elements);
  }
  f.body += "unset multiplot\n";
  return f;
}

// A bed or voidage picture's panels: one row per source, one column per shown m.
int rows_of(const std::vector<Source>& sources, const std::vector<Curve>& cs) {
  std::set<std::size_t> present;
  for (const Curve& c : cs) present.insert(c.source);
  return static_cast<int>(std::min(present.size(), sources.size()));
}
int cols_of(const std::vector<Curve>& cs) {
  std::array<int, 2> per_source{};
  for (const Curve& c : cs) ++per_source[std::min<std::size_t>(c.source, 1)];
  return std::max(per_source[0], per_source[1]);
}

const analysis::Snapshot& nearest(const std::vector<analysis::Snapshot>& snapshots, double t) {
  return *std::min_element(snapshots.begin(), snapshots.end(), [t](const analysis::Snapshot& a, const analysis::Snapshot& b) {
    return std::abs(a.t - t) < std::abs(b.t - t);
  });
}

// gnuplot writes about 2 kB of SVG per circle, so a bed of tens of thousands of particles
// would be tens of MB; above this many circles a bed picture is PNG only.
constexpr std::size_t kMaxSvgCircles = 5000;

// A snapshot this close to the paper's instant shows that instant: half the nightly's
// particle interval (0.1 s), so a run with snapshots at that interval always has one.
constexpr double kNearPaperInstant = 0.05;  // s

// One bed picture: the snapshot of each shown run nearest to t (its last one without t). The
// title says the paper's instant only where every shown run has a snapshot near it; each
// panel's title gives the time it shows.
Figure bed_plot(const std::vector<Source>& sources, const std::vector<Curve>& cs, const std::string& scenario,
                std::size_t k, std::optional<double> t, const char* figure) {
  const bool near = t && std::all_of(cs.begin(), cs.end(), [&](const Curve& c) {
                      return std::abs(nearest(c.run->particle_snapshots, *t).t - *t) <= kNearPaperInstant;
                    });
  const std::string paper = t ? "t = " + num(*t) + " s (" + figure + " of the paper)" : "";
  const std::string when = !t    ? "last snapshot"
                           : near ? paper
                                  : "the snapshot nearest " + paper + ": none within " + num(kNearPaperInstant) +
                                        " s, each panel says its time";
  Figure f{"bed_" + scenario + "_" + std::to_string(k), scenario + ": bed at " + when + title_suffix(sources),
           scenario};
  std::vector<analysis::ParticleSnapshot> shots;
  double width = 0.0, height = 0.0;  // m
  for (const Curve& c : cs) {
    const std::vector<analysis::Snapshot>& all = c.run->particle_snapshots;
    shots.push_back(analysis::read_particles_vtk(t ? nearest(all, *t).file : all.back().file));
    width = std::max(width, c.run->bed_width);
    for (std::size_t i = 0; i < shots.back().x.size(); ++i) {
      height = std::max(height, shots.back().y[i] + shots.back().d[i] / 2);
      if (c.run->bed_width <= 0.0) width = std::max(width, shots.back().x[i] + shots.back().d[i] / 2);
    }
  }
  std::size_t circles = 0;
  for (const analysis::ParticleSnapshot& shot : shots) circles += shot.x.size();
  f.svg = circles <= kMaxSvgCircles;
  const int rows = rows_of(sources, cs), cols = cols_of(cs);
  size_for_maps(f, rows, cols, height / std::max(width, 1e-9), kBedRight);
  f.body = multiplot(rows, cols, f.title, kBedRight) + "set size ratio -1\nset xlabel 'x (mm)'\nset ylabel 'y (mm)'\nset xrange [0:" +
           num(width * 1e3) + "]\nset yrange [0:" + num(height * 1e3 * 1.02) + "]\n";
  for (std::size_t p = 0; p < cs.size(); ++p) {
    const analysis::ParticleSnapshot& s = shots[p];
    std::vector<std::string> elements;
    for (int half : {0, 1}) {
      const int b = f.data.block(label(sources, cs[p], m_text(cs[p])) + (half == 0 ? ": lower" : ": upper") +
                                 " half, x (mm), y (mm), radius (mm)");
      for (std::size_t i = 0; i < s.x.size(); ++i)
        if (s.half_set[i] == half) f.data.row({s.x[i] * 1e3, s.y[i] * 1e3, s.d[i] * 0.5e3});
      elements.push_back(element(b, "1:2:3", std::string("with circles fs solid 1.0 noborder lc rgb '") +
                                                 (half == 0 ? "#4477aa" : "#ee6677") + "'",
                                 half == 0 ? "lower half at start" : "upper half at start"));
    }
    f.body += shared_key(p == 0) + "set title " +
              quote(label(sources, cs[p], m_text(cs[p]) + ", t = " + num(s.time) + " s")) + "\n" +
              plot_command(elements);
  }
  f.body += "unset multiplot\n";
  return f;
}

std::vector<Figure> bed_plots(const std::vector<Source>& sources, const std::string& scenario) {
  const std::vector<Curve> cs =
      curves(sources, scenario, [](const analysis::RunAnalysis& r) { return !r.particle_snapshots.empty(); });
  if (cs.empty()) return {};
  const auto paper = std::find_if(paper_instants().begin(), paper_instants().end(),
                                  [&](const PaperInstants& p) { return p.scenario == scenario; });
  std::vector<Figure> out;
  if (paper == paper_instants().end()) {
    out.push_back(bed_plot(sources, cs, scenario, 0, std::nullopt, ""));
    return out;
  }
  for (std::size_t k = 0; k < paper->t.size(); ++k)
    out.push_back(bed_plot(sources, cs, scenario, k, paper->t[k], paper->figure));
  return out;
}

std::optional<Figure> voidage_plot(const std::vector<Source>& sources, const std::string& scenario) {
  const std::vector<Curve> cs = curves(sources, scenario, [](const analysis::RunAnalysis& r) { return !r.voidage.empty(); });
  if (cs.empty()) return std::nullopt;
  Figure f{"voidage_" + scenario, scenario + ": voidage of the middle snapshot, contours at ε_bcl" +
                                      title_suffix(sources),
           scenario};
  std::vector<analysis::ScalarField> fields;
  for (const Curve& c : cs) fields.push_back(analysis::read_vtk_scalar(c.run->voidage[c.run->voidage.size() / 2].file));
  // Contour lines come from gnuplot's own contouring, tabulated into datablocks ($c_<panel>_<level>)
  // before the multiplot starts, then drawn over the image.
  std::string contours = "set contour base\nunset surface\nset view map\n";
  std::vector<std::string> panels;
  constexpr double inf = std::numeric_limits<double>::infinity();
  double x_min = inf, y_min = inf, x_max = -inf, y_max = -inf;  // mm
  // One colour scale for every panel, at least [0.9, 1] so that an empty bed still has one.
  double eps_min = 0.9;
  for (std::size_t p = 0; p < cs.size(); ++p) {
    const analysis::ScalarField& e = fields[p];
    const double t = e.time.value_or(cs[p].run->voidage[cs[p].run->voidage.size() / 2].t);
    const int k = f.data.block(label(sources, cs[p], m_text(cs[p])) + ": voidage grid, x (mm), y (mm), eps (-)");
    for (int j = 0; j < e.ny; ++j) {
      for (int i = 0; i < e.nx; ++i) f.data.row({(e.x0 + i * e.dx) * 1e3, (e.y0 + j * e.dy) * 1e3, e.at(i, j)});
      f.data.scan_break();
    }
    for (double v : e.values)
      if (std::isfinite(v)) eps_min = std::min(eps_min, v);
    x_min = std::min(x_min, (e.x0 - e.dx / 2) * 1e3);
    y_min = std::min(y_min, (e.y0 - e.dy / 2) * 1e3);
    x_max = std::max(x_max, (e.x0 + (e.nx - 0.5) * e.dx) * 1e3);
    y_max = std::max(y_max, (e.y0 + (e.ny - 0.5) * e.dy) * 1e3);
    std::vector<std::string> elements = {element(k, "1:2:3", "with image", "")};
    for (std::size_t l = 0; l < cs[p].run->bubbles.size(); ++l) {
      const double level = cs[p].run->bubbles[l].eps_bcl;
      const std::string block = "$c_" + std::to_string(p) + "_" + std::to_string(l);
      contours += "set cntrparam levels discrete " + num(level) + "\nset table " + block + "\nsplot data index " +
                  std::to_string(k) + " using 1:2:3 with lines notitle\nunset table\n";
      elements.push_back(block + " with lines " + line_style(cs[p], level_colour(l)) + " title " +
                         quote("ε_bcl = " + num(level)));
    }
    panels.push_back(shared_key(p == 0) + "set title " +
                     quote(label(sources, cs[p], m_text(cs[p]) + ", t = " + num(t) + " s")) + "\n" +
                     plot_command(elements));
  }
  const int rows = rows_of(sources, cs), cols = cols_of(cs);
  size_for_maps(f, rows, cols, (y_max - y_min) / std::max(x_max - x_min, 1e-9), kVoidageRight);
  f.body = contours + "unset contour\nset surface\n" + multiplot(rows, cols, f.title, kVoidageRight) +
           "set size ratio -1\nset xlabel 'x (mm)'\nset ylabel 'y (mm)'\nset xrange [" + num(x_min) + ":" +
           num(x_max) + "]\nset yrange [" + num(y_min) + ":" + num(y_max) + "]\nset cbrange [" + num(eps_min) +
           ":1]\nset palette gray\nset cblabel 'ε (-)'\nset colorbox user origin screen " + num(kVoidageRight + 0.03) +
           "," + num(kMapBottom) + " size screen 0.015," + num(kMapTop - kMapBottom) + "\n";
  for (const std::string& panel : panels) f.body += panel;
  f.body += "unset multiplot\n";
  return f;
}

std::vector<Plot> draw(const std::vector<Source>& sources, const std::string& out_dir) {
  const fs::path dir(out_dir);
  fs::create_directories(dir);
  std::vector<Plot> plots;
  for (const std::string& scenario : scenarios_of(sources)) {
    std::vector<Figure> figures;
    for (auto kind : {defluidization_plot, mixing_plot, bubble_size_plot, bubble_cdf_plot, rise_velocity_plot})
      if (std::optional<Figure> f = kind(sources, scenario)) figures.push_back(std::move(*f));
    for (Figure& f : bed_plots(sources, scenario)) figures.push_back(std::move(f));
    if (std::optional<Figure> f = voidage_plot(sources, scenario)) figures.push_back(std::move(*f));
    for (const Figure& f : figures) plots.push_back(render(f, dir));
  }
  return plots;
}

}  // namespace

std::vector<Plot> draw_plots(const analysis::Study& study, const std::string& out_dir) {
  // The first control arm the study holds runs of, dashed beside SPA (the styles tell two
  // sources apart).
  for (const SpaModeRow& arm : kSpaModes) {
    if (arm.mode == SpaMode::spa) continue;
    const analysis::Study control = analysis::control_arm(study, arm.mode);
    if (std::any_of(control.runs.begin(), control.runs.end(), [](const auto& r) { return r.m > 1; }))
      return draw({{&study, "SPA"}, {&control, std::string(arm.name) + " control", true}}, out_dir);
  }
  return draw({{&study, ""}}, out_dir);
}

// One caption per plot kind, the kind being the id's prefix (the list in plots.hpp).
struct Caption {
  const char* prefix;
  const char* text;
};
constexpr Caption kCaptions[] = {
    {"defluidization_",
     "dP against u0 as the gas is turned down: a plateau at the bed's weight while fluidized, Ergun's line below "
     "u_mf, u_mf marked where they meet for each m (the paper's Fig 2). SPA reproduces the original when the m = 3 "
     "and 6 curves and marks lie on m = 1's."},
    {"H_L_",
     "The mean height of the particles that started in the lower half, against time: flat until bubbles mix the "
     "bed, then rising to the mixed level (Fig 4). SPA reproduces the mixing when the m = 3 and 6 curves follow "
     "m = 1's."},
    {"bubble_sizes_",
     "How many bubbles of each equivalent diameter D_b over all snapshots, a panel per contour voidage ε_bcl "
     "(Figs 6 and 7). SPA reproduces the bubbles when the m = 3 bars match m = 1's; the paper expects m = 6 to miss "
     "the small ones. A panel's bins are one width for every m, the width its pooled bubbles support "
     "(Freedman and Diaconis: twice their interquartile range over the cube root of their number)."},
    {"bubble_cdf_",
     "The share of bubbles at or below each D_b, every seed of an m pooled, a panel per ε_bcl: the KS bands test "
     "the largest vertical gap between m = 3's curve and m = 1's, the W1 bands the area between them. The legend "
     "gives each m's seeds and its number of bubbles."},
    {"rise_velocity_",
     "Each bubble track's rise velocity u_b (a least-squares fit over its snapshots; bars: its standard error) "
     "against its mean D_b, a panel per ε_bcl, with Davidson and Harrison's isolated-bubble line (Fig 8). The m = 3 "
     "cloud should overlie m = 1's."},
    {"bed_",
     "The particles to scale, coloured by the half of the bed they started in: mixing shows as the colours "
     "interleaving (Figs 3, 5 and 9). Compare m = 3 and 6 with m = 1 at the same instant."},
    {"voidage_",
     "The gas fraction ε of the middle snapshot with the contours at each ε_bcl: the regions the bubble "
     "histograms count."},
    {"history_",
     "The band's measured value in each result set, oldest first, a line per m and arm (control arms dashed); "
     "dotted: the band's edges. A regression is a step that leaves the band and stays out."},
};

std::string plot_caption(const std::string& id) {
  for (const Caption& c : kCaptions)
    if (id.rfind(c.prefix, 0) == 0) return c.text;
  return "";
}

std::vector<Plot> draw_history_plots(const std::vector<HistorySet>& sets, const std::vector<Series>& series,
                                     const std::string& out_dir) {
  fs::create_directories(out_dir);
  std::string xtics;  // "set xtics ('12-16 03:10' 0, ...)": the sets by the date they ran
  for (std::size_t k = 0; k < sets.size(); ++k) xtics += (k ? ", " : "") + quote(set_label(sets[k])) + " " + std::to_string(k);
  std::vector<std::string> bands;
  for (const Series& s : series)
    if (std::find(bands.begin(), bands.end(), s.band) == bands.end()) bands.push_back(s.band);
  std::vector<Plot> plots;
  for (const std::string& band : bands) {
    Figure f{"history_" + band, band + ": measured value per nightly", ""};
    f.svg = false;
    std::vector<std::string> elements;
    std::string edges, units;
    for (const Series& s : series) {
      if (s.band != band) continue;
      units = s.units;
      const int k = f.data.block(s.arm + " m = " + std::to_string(s.m) + ": set, value");
      int shown = 0;
      for (std::size_t p = 0; p < s.points.size(); ++p)
        if (s.points[p] && std::isfinite(s.points[p]->value)) f.data.row({static_cast<double>(p), s.points[p]->value}), ++shown;
      if (shown == 0) f.data.row({0.0, std::numeric_limits<double>::quiet_NaN()});
      const std::string style = "with linespoints lc rgb '" + m_colour(s.m) + "' lw 2 pt 7 dt " + (s.arm == "spa" ? "1" : "2");
      elements.push_back(element(k, "1:2", style, (s.arm == "spa" ? "" : s.arm + " ") + "m = " + std::to_string(s.m)));
      edges.clear();
      for (double e : {s.low, s.high})
        if (std::isfinite(e)) edges += (edges.empty() ? "" : ", ") + num(e) + " with lines lc rgb 'black' dt 3 notitle";
    }
    if (!edges.empty()) elements.push_back(edges);
    f.body = "set grid\nset key below\nset offsets 0, 0, graph 0.05, graph 0.05\nset xtics (" + xtics + ") rotate by -30\nset xrange [-0.5:" +
             num(static_cast<double>(sets.size()) - 0.5) + "]\nset xlabel 'nightly (UTC date it finished)'\nset ylabel " +
             quote("measured value" + (units == "-" || units.empty() ? std::string() : " (" + units + ")")) +
             "\nset title " + quote(f.title + "; dotted: the band") + "\n" + plot_command(elements);
    plots.push_back(render(f, out_dir));
  }
  return plots;
}

std::vector<Plot> draw_comparison_plots(const analysis::Study& a, const analysis::Study& b, const std::string& label_a,
                                        const std::string& label_b, const std::string& out_dir) {
  return draw({{&a, label_a}, {&b, label_b}}, out_dir);
}

}  // namespace spa::reports
