// `spa-validate umf`, `bubbles`, `mixing` and `metrics`: the analysis library on files from
// any solver, with a human summary, machine-readable output (--json, CSV) and clear errors.

#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <numeric>
#include <set>
#include <sstream>

#include "analysis/bubbles.hpp"
#include "analysis/csv.hpp"
#include "analysis/metrics.hpp"
#include "analysis/mixing.hpp"
#include "analysis/umf.hpp"
#include "analysis/vtk.hpp"
#include "analysis/vtk_foreign.hpp"
#include "app/cli.hpp"
#include "app/commands.hpp"
#include "solver/io/atomic_file.hpp"
#include "analysis/json.hpp"
#include "solver/params.hpp"

namespace po = boost::program_options;

namespace spa::app {

namespace {

std::vector<double> parse_levels(const std::string& text) {
  std::vector<double> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    double v = 0.0;
    std::istringstream in(item);
    if (!(in >> v)) throw ParameterError("--eps-bcl: '" + item + "' is not a number");
    require_in("--eps-bcl", v, "", Interval{0.0, 1.0, false, false});
    out.push_back(v);
  }
  if (out.empty()) throw ParameterError("--eps-bcl: give at least one level, e.g. 0.6,0.7,0.8");
  return out;
}

}  // namespace

int run_umf(const std::vector<std::string>& args) {
  std::string file;
  bool json = false;
  double weight = 0.0;
  po::options_description opts(
      "spa-validate umf FILE.csv: minimum fluidization velocity from the defluidization branch\n"
      "FILE.csv has a header naming u0 (m/s) and dP (Pa), optionally t (s); other columns are ignored");
  opts.add_options()("help,h", "show this help")("json", po::bool_switch(&json), "print the result as JSON")
      ("weight", po::value(&weight),
       "the bed's weight less buoyancy per area, Pa (a run's meta.json: dP_weight): fit the fixed bed only and "
       "meet it with this line instead of a fitted plateau (steadier on a slugging bed)");
  po::variables_map vm;
  if (!parse_command(args, opts, vm, "file", 1, po::value(&file))) return 0;
  if (file.empty()) throw ParameterError("give the CSV file (see --help)");
  if (vm.count("weight")) require_in("--weight", weight, "Pa", positive());

  const analysis::UmfFit f = analysis::fit_umf(analysis::read_umf_csv(file), {},
                                               vm.count("weight") ? std::optional<double>(weight) : std::nullopt);
  if (json) {
    std::printf("{\"u_mf\": %s, \"plateau_dP\": %s, \"a\": %s, \"b\": %s, \"rms_plateau\": %s, \"rms_fixed_bed\": %s, "
                "\"n_plateau\": %zu, \"n_fixed_bed\": %zu}\n",
                analysis::json_number(f.u_mf).c_str(), analysis::json_number(f.plateau_dP).c_str(), analysis::json_number(f.a).c_str(), analysis::json_number(f.b).c_str(),
                analysis::json_number(f.rms_plateau).c_str(), analysis::json_number(f.rms_fixed_bed).c_str(), f.n_plateau, f.n_fixed_bed);
  } else {
    std::printf("u_mf              %.5g m/s\n", f.u_mf);
    std::printf("plateau dP        %.5g Pa  (%s; rms residual %.3g Pa, %zu points)\n", f.plateau_dP,
                vm.count("weight") ? "the given weight" : "fitted", f.rms_plateau, f.n_plateau);
    std::printf("fixed bed         dP = %.5g u0 + %.5g u0^2  (rms residual %.3g Pa, %zu points)\n", f.a, f.b,
                f.rms_fixed_bed, f.n_fixed_bed);
  }
  return 0;
}

int run_bubbles(const std::vector<std::string>& args) {
  std::vector<std::string> files;
  std::string levels = "0.6,0.7,0.8", field, out = ".";
  double dt = 0.0, bin_width = analysis::kDefaultBinWidthGroupD, cell_size = 0.0;
  analysis::BubbleOptions bopt;
  bool json = false;
  po::options_description opts(
      "spa-validate bubbles FILES...: bubble sizes and rise velocities from voidage snapshots\n"
      "in time order: VTK legacy STRUCTURED_POINTS (ASCII or BINARY, POINT_DATA or CELL_DATA), and, in a\n"
      "build with VTK (SPA_WITH_VTK), VTK XML (.vti .vtr .vts .vtu .vtp) and legacy files of any dataset;\n"
      "what is not a uniform 2D image is resampled onto a uniform grid (see --cell-size).\n"
      "u_b is a track's: the slope of a least-squares fit of its centroid height over 3 or more\n"
      "snapshots, with its standard error u_b_se; u_b_step is the velocity since the previous\n"
      "snapshot. Tracking rules: analysis/bubbles.hpp");
  opts.add_options()("help,h", "show this help")
      ("eps-bcl", po::value(&levels)->default_value(levels), "contour voidages eps_bcl, comma separated")
      ("field", po::value(&field), "scalar name (default: the first of voidage, EP_G, voidfraction)")
      ("dt", po::value(&dt), "time between snapshots, s (default: each file's TIME)")
      ("cell-size", po::value(&cell_size), "cell of the grid a non-uniform field is resampled onto, m (default: the "
                                           "finest rectilinear spacing, or sqrt(area / cells))")
      ("out", po::value(&out)->default_value(out), "folder for bubbles.csv and histogram.csv")
      ("bin-width", po::value(&bin_width)->default_value(bin_width, "0.01"), "histogram bin width of D_b, m")
      ("min-cells", po::value(&bopt.min_cells)->default_value(bopt.min_cells), "smallest bubble, cells")
      ("json", po::bool_switch(&json), "print the summary as JSON");
  po::variables_map vm;
  if (!parse_command(args, opts, vm, "files", -1, po::value(&files))) return 0;
  if (files.empty()) throw ParameterError("give at least one snapshot file (see --help)");
  if (vm.count("dt")) require_in("--dt", dt, "s", positive());
  if (vm.count("cell-size")) require_in("--cell-size", cell_size, "m", positive());
  require_in("--bin-width", bin_width, "m", positive());
  const std::vector<double> eps_bcl = parse_levels(levels);

  std::vector<analysis::ScalarField> fields;
  std::vector<double> times;
  for (std::size_t k = 0; k < files.size(); ++k) {
    fields.push_back(analysis::read_any_vtk(files[k], field, cell_size));
    if (fields.back().resampled && (k == 0 || !json))
      std::fprintf(json ? stderr : stdout, "%s: resampled onto %d x %d cells of %.4g m x %.4g m\n", files[k].c_str(),
                   fields.back().nx, fields.back().ny, fields.back().dx, fields.back().dy);
    if (vm.count("dt")) times.push_back(static_cast<double>(k) * dt);
    else if (fields.back().time) times.push_back(*fields.back().time);
    else throw ParameterError(files[k] + ": no TIME in the file; give the snapshot interval with --dt");
  }

  const std::vector<analysis::BubbleLevel> result =
      analysis::analyse_snapshots(fields, times, eps_bcl, bin_width, analysis::kDefaultHistogramMax, bopt);
  std::ostringstream summary;
  summary << "{\"snapshots\": " << fields.size() << ", \"levels\": [";
  for (std::size_t l = 0; l < result.size(); ++l) {
    double d_sum = 0.0;
    for (const auto& b : result[l].bubbles) d_sum += b.D_b;
    const std::vector<double> u = analysis::rise_velocities(result[l]);
    const std::size_t n = result[l].bubbles.size(), u_n = u.size();
    const double d_mean = n ? d_sum / static_cast<double>(n) : NAN;
    const double u_mean = u_n ? std::accumulate(u.begin(), u.end(), 0.0) / static_cast<double>(u_n) : NAN;
    summary << (l ? ", " : "") << "{\"eps_bcl\": " << analysis::json_number(eps_bcl[l]) << ", \"bubbles\": " << n
            << ", \"mean_D_b\": " << analysis::json_number(d_mean) << ", \"mean_u_b\": " << analysis::json_number(u_mean) << '}';
    if (!json)
      std::printf("eps_bcl = %.2f: %zu bubbles in %zu snapshots, mean D_b %.4g m, mean u_b %.4g m/s (%zu tracks of %zu or more snapshots)\n",
                  eps_bcl[l], n, fields.size(), d_mean, u_mean, u_n, analysis::kMinTrackSnapshots);
  }
  summary << "]}";
  std::filesystem::create_directories(out);
  io::write_file_atomically((std::filesystem::path(out) / "bubbles.csv").string(), analysis::bubbles_csv(result));
  io::write_file_atomically((std::filesystem::path(out) / "histogram.csv").string(), analysis::histogram_csv(result));
  if (json) std::cout << summary.str() << '\n';
  else std::printf("wrote %s/bubbles.csv and %s/histogram.csv\n", out.c_str(), out.c_str());
  return 0;
}

int run_mixing(const std::vector<std::string>& args) {
  std::string file;
  double bed_height = 0.0;
  bool json = false;
  po::options_description opts(
      "spa-validate mixing FILE.csv: H_L(t) mixing breakthrough and fully mixed times, as the report reads them\n"
      "(analysis/mixing.hpp, bed_mixing_times): on H_L / H_bed, breakthrough when it departs from its first value by\n"
      "0.02, fully mixed when it reaches 1/2. FILE.csv has a header naming t (s) and H_L (m, mean height of the\n"
      "lower-half particles), and H_bed from its bed_height column (m) when it has one (a run's timeseries.csv)");
  opts.add_options()("help,h", "show this help")
      ("bed-height", po::value(&bed_height),
       "a constant bed height H_bed, m, instead of the file's bed_height column (without either: 4 H_L(0), a uniform "
       "static bed's)")
      ("json", po::bool_switch(&json), "print the result as JSON");
  po::variables_map vm;
  if (!parse_command(args, opts, vm, "file", 1, po::value(&file))) return 0;
  if (file.empty()) throw ParameterError("give the CSV file (see --help)");

  const analysis::CsvColumns c = analysis::read_csv_columns(file, {"t", "H_L"}, {"bed_height"});
  if (c.rows == 0) throw ParameterError(file + ": no data rows");
  const std::vector<double>& H_L = c.values.at("H_L");
  std::string source = "the file's bed_height column";
  std::vector<double> H_bed;
  if (vm.count("bed-height")) {
    require_in("--bed-height", bed_height, "m", positive());
    H_bed.assign(c.rows, bed_height);
    source = "--bed-height";
  } else if (c.has("bed_height")) {
    H_bed = c.values.at("bed_height");
  } else {
    H_bed.assign(c.rows, 4.0 * H_L.front());
    source = "4 H_L(0): the file has no bed_height column";
  }
  const analysis::MixingTimes m = analysis::bed_mixing_times(c.values.at("t"), H_L, H_bed);
  auto show = [](const std::optional<double>& t) { return t ? analysis::json_number(*t) : std::string("null"); };
  if (json) {
    std::printf("{\"H_L0\": %s, \"H_bed0\": %s, \"t_breakthrough\": %s, \"t_mixed\": %s}\n", analysis::json_number(H_L.front()).c_str(),
                analysis::json_number(H_bed.front()).c_str(), show(m.t_breakthrough).c_str(), show(m.t_mixed).c_str());
  } else {
    std::printf("static H_L        %.5g m, %.4g of the bed height %.5g m (H_bed: %s)\n", H_L.front(), m.H_L0, H_bed.front(),
                source.c_str());
    std::printf("breakthrough      %s\n", m.t_breakthrough ? (analysis::json_number(*m.t_breakthrough) + " s").c_str() : "not reached");
    std::printf("fully mixed       %s (H_L at half the bed height)\n", m.t_mixed ? (analysis::json_number(*m.t_mixed) + " s").c_str() : "not reached");
  }
  return 0;
}

int run_metrics(const std::vector<std::string>& args) {
  std::vector<std::string> files;
  bool json = false;
  po::options_description opts(
      "spa-validate metrics TEST.csv REFERENCE.csv: how far a result (an SPA bed) is from a reference\n"
      "(the original bed). bubbles.csv files: per eps_bcl, bubble count ratio and the Wasserstein-1 and\n"
      "Kolmogorov-Smirnov distances of D_b (per bubble) and u_b (per track); H_L(t) files (columns t, H_L): the mean relative\n"
      "error of H_L over the common time range");
  opts.add_options()("help,h", "show this help")("json", po::bool_switch(&json), "print the result as JSON");
  po::variables_map vm;
  if (!parse_command(args, opts, vm, "files", 2, po::value(&files))) return 0;
  if (files.size() != 2) throw ParameterError("give two files, the result and its reference");

  // Which kind of file: a bubble table has eps_bcl and D_b columns.
  std::ifstream probe(files[0]);
  std::string header;
  while (std::getline(probe, header) && (header.empty() || header[0] == '#')) {
  }
  if (header.find("D_b") == std::string::npos) {
    const auto a = analysis::read_csv_columns(files[0], {"t", "H_L"});
    const auto r = analysis::read_csv_columns(files[1], {"t", "H_L"});
    const double e = analysis::mean_relative_error(a.values.at("t"), a.values.at("H_L"), r.values.at("t"), r.values.at("H_L"));
    if (json) std::printf("{\"H_L_mean_relative_error\": %s}\n", analysis::json_number(e).c_str());
    else std::printf("H_L mean relative error  %.4g\n", e);
    return 0;
  }
  const auto a = analysis::read_csv_columns(files[0], {"eps_bcl", "D_b"}, {"u_b", "track"});
  const auto r = analysis::read_csv_columns(files[1], {"eps_bcl", "D_b"}, {"u_b", "track"});
  // Values of one column per eps_bcl (rows without a value are skipped). u_b is a track's
  // and repeats on its rows: once per track (a file without track ids counts every row).
  auto by_level = [](const analysis::CsvColumns& c, const std::string& column) {
    std::map<double, std::vector<double>> out;
    if (!c.has(column)) return out;
    const bool per_track = column == "u_b" && c.has("track");
    std::set<std::pair<double, double>> seen;  // (eps_bcl, track)
    for (std::size_t k = 0; k < c.rows; ++k) {
      const double level = c.values.at("eps_bcl")[k], v = c.values.at(column)[k];
      if (!std::isfinite(v) || (per_track && !seen.insert({level, c.values.at("track")[k]}).second)) continue;
      out[level].push_back(v);
    }
    return out;
  };
  const auto d_a = by_level(a, "D_b"), d_r = by_level(r, "D_b"), u_a = by_level(a, "u_b"), u_r = by_level(r, "u_b");
  std::set<double> levels;  // a level with bubbles on either side
  for (const auto* side : {&d_a, &d_r})
    for (const auto& [level, d] : *side) levels.insert(level);
  if (levels.empty()) throw ParameterError("no bubbles in " + files[0] + " nor in " + files[1] + ": nothing to compare");
  const auto at = [](const std::map<double, std::vector<double>>& m, double level) {
    const auto it = m.find(level);
    return it == m.end() ? std::vector<double>{} : it->second;
  };
  std::ostringstream js;
  js << "{\"levels\": [";
  bool first = true;
  for (const double level : levels) {
    const std::vector<double> test = at(d_a, level), ref = at(d_r, level);
    const analysis::SampleComparison d = analysis::compare_samples(test, ref);
    const double ratio = d.count_ratio, w1 = d.wasserstein1, ks = d.ks;
    double w1_u = NAN, ks_u = NAN;
    if (u_a.count(level) && u_r.count(level)) {
      const analysis::SampleComparison u = analysis::compare_samples(u_a.at(level), u_r.at(level));
      w1_u = u.wasserstein1;
      ks_u = u.ks;
    }
    js << (first ? "" : ", ") << "{\"eps_bcl\": " << analysis::json_number(level) << ", \"count_ratio\": " << analysis::json_number(ratio)
       << ", \"D_b_wasserstein1\": " << analysis::json_number(w1) << ", \"D_b_ks\": " << analysis::json_number(ks) << ", \"u_b_wasserstein1\": " << analysis::json_number(w1_u)
       << ", \"u_b_ks\": " << analysis::json_number(ks_u) << '}';
    first = false;
    if (!json)
      std::printf("eps_bcl = %.2f: count ratio %.3g, D_b W1 %.4g m KS %.3g, u_b W1 %.4g m/s KS %.3g\n", level, ratio, w1, ks,
                  w1_u, ks_u);
  }
  js << "]}";
  if (json) std::cout << js.str() << '\n';
  return 0;
}

}  // namespace spa::app
