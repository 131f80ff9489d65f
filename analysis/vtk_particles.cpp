#include "vtk_particles.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <utility>

#include "solver/bed.hpp"
#include "solver/io/atomic_file.hpp"
#include "solver/params.hpp"

namespace spa::analysis {

void write_particles_vtk(const std::string& path, const Particles& p, int m, double time) {
  const std::size_t n = p.size();
  std::ostringstream out;
  out.precision(std::numeric_limits<double>::max_digits10);
  out << "# vtk DataFile Version 3.0\nspa-validate particles\nASCII\nDATASET POLYDATA\n";
  out << "FIELD FieldData 2\nTIME 1 1 double\n" << time << "\nm 1 1 int\n" << m << '\n';
  out << "POINTS " << n << " double\n";
  for (std::size_t i = 0; i < n; ++i) out << p.x[i] << ' ' << p.y[i] << " 0\n";
  out << "VERTICES " << n << ' ' << 2 * n << '\n';
  for (std::size_t i = 0; i < n; ++i) out << "1 " << i << '\n';
  out << "POINT_DATA " << n << "\nVECTORS velocity double\n";
  for (std::size_t i = 0; i < n; ++i) out << p.vx[i] << ' ' << p.vy[i] << " 0\n";
  out << "SCALARS diameter double 1\nLOOKUP_TABLE default\n";
  for (std::size_t i = 0; i < n; ++i) out << 2.0 * p.radius[i] << '\n';
  out << "SCALARS half_set int 1\nLOOKUP_TABLE default\n";
  for (std::size_t i = 0; i < n; ++i) out << p.tag[i] << '\n';
  io::write_file_atomically(path, out.str());
}

double particles_vtk_time(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  for (int k = 0; k < 10 && std::getline(in, line); ++k)
    if (line.rfind("TIME ", 0) == 0 && std::getline(in, line)) return std::stod(line);
  throw ParameterError(path + ": no TIME field in the first lines");
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> radii(const ParticleSnapshot& s) {
  std::vector<double> radius(s.d.size());
  for (std::size_t i = 0; i < radius.size(); ++i) radius[i] = 0.5 * s.d[i];
  return radius;
}

double voidage_of(const BedShape& shape) {
  return shape.packing_fraction > 0.0 ? pseudo_2d_voidage(shape.packing_fraction) : kNaN;
}

// Calls f(i, j) for every particle j (anywhere) whose centre lies within reach · (r_i + r_j)
// of a particle i of `inside`, j != i.
template <class F>
void for_neighbours(const ParticleSnapshot& s, const std::vector<double>& radius, const std::vector<std::size_t>& inside,
                    double reach, F f) {
  // Cells reach · the largest d' wide: a neighbour of a particle lies in its cell or the eight around.
  const double cell = reach * *std::max_element(s.d.begin(), s.d.end());
  const auto key = [cell](double x, double y) {
    return std::pair{static_cast<long>(std::floor(x / cell)), static_cast<long>(std::floor(y / cell))};
  };
  std::map<std::pair<long, long>, std::vector<std::size_t>> grid;
  for (std::size_t i = 0; i < s.x.size(); ++i) grid[key(s.x[i], s.y[i])].push_back(i);
  for (std::size_t i : inside) {
    const auto [cx, cy] = key(s.x[i], s.y[i]);
    for (long gx = cx - 1; gx <= cx + 1; ++gx)
      for (long gy = cy - 1; gy <= cy + 1; ++gy) {
        const auto found = grid.find({gx, gy});
        if (found == grid.end()) continue;
        for (std::size_t j : found->second)
          if (j != i && std::hypot(s.x[j] - s.x[i], s.y[j] - s.y[i]) < (radius[i] + radius[j]) * reach) f(i, j);
      }
  }
}

// Contacts of the particles `inside` with partners anywhere, per particle.
double coordination(const ParticleSnapshot& s, const std::vector<double>& radius, const std::vector<std::size_t>& inside) {
  long contacts = 0;
  for_neighbours(s, radius, inside, 1.0 + 1e-6, [&](std::size_t, std::size_t) { ++contacts; });
  return static_cast<double>(contacts) / static_cast<double>(inside.size());
}

// The hexagonal order of the particles `inside` (see Bulk::psi6): the mean of |ψ6| and the
// share with six neighbours, neighbours within kOrderShell of contact.
std::pair<double, double> hexagonal_order(const ParticleSnapshot& s, const std::vector<double>& radius,
                                          const std::vector<std::size_t>& inside) {
  std::map<std::size_t, std::pair<std::complex<double>, int>> bonds;
  for_neighbours(s, radius, inside, kOrderShell, [&](std::size_t i, std::size_t j) {
    auto& [sum, n] = bonds[i];
    sum += std::polar(1.0, 6.0 * std::atan2(s.y[j] - s.y[i], s.x[j] - s.x[i]));
    ++n;
  });
  double psi = 0.0, six = 0.0;
  for (const auto& [i, b] : bonds) {
    psi += std::abs(b.first) / b.second;
    six += b.second == 6 ? 1.0 : 0.0;
  }
  const double n = static_cast<double>(inside.size());
  return {psi / n, six / n};
}

// The rms of the velocity of the particles `inside` about their mean, m/s.
double velocity_fluctuation(const ParticleSnapshot& s, const std::vector<std::size_t>& inside) {
  const double n = static_cast<double>(inside.size());
  double mean_x = 0.0, mean_y = 0.0;
  for (std::size_t i : inside) {
    mean_x += s.vx[i] / n;
    mean_y += s.vy[i] / n;
  }
  double sq = 0.0;
  for (std::size_t i : inside) sq += (s.vx[i] - mean_x) * (s.vx[i] - mean_x) + (s.vy[i] - mean_y) * (s.vy[i] - mean_y);
  return std::sqrt(sq / n);
}

// The rms of the velocity of the particles `inside` about the mean of their own square cell
// (side `cell`, cells tiling the window from its corner), m/s: the pooled within-cell
// variance Σ |v − v̄_cell|² / Σ (n_cell − 1), so a cell of a few representatives is not read
// as stiller than one of many originals, and a mean flow that changes from cell to cell (a
// compacting or circulating bed) is not counted as fluctuation.
double local_velocity_fluctuation(const ParticleSnapshot& s, const std::vector<std::size_t>& inside, const BedShape& w,
                                  double cell) {
  struct Sum {
    double vx = 0.0, vy = 0.0, v2 = 0.0;
    int n = 0;
  };
  std::map<std::pair<long, long>, Sum> cells;
  for (std::size_t i : inside) {
    Sum& c = cells[{static_cast<long>(std::floor((s.x[i] - w.x_lo) / cell)), static_cast<long>(std::floor((s.y[i] - w.y_lo) / cell))}];
    c.vx += s.vx[i];
    c.vy += s.vy[i];
    c.v2 += s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i];
    ++c.n;
  }
  double sq = 0.0;
  long dof = 0;
  for (const auto& [key, c] : cells) {
    sq += c.v2 - (c.vx * c.vx + c.vy * c.vy) / c.n;
    dof += c.n - 1;
  }
  return dof > 0 ? std::sqrt(std::max(sq, 0.0) / static_cast<double>(dof)) : kNaN;
}

}  // namespace

double bulk_voidage(const ParticleSnapshot& s, double bed_width, double d_window) {
  return voidage_of(measure_bed_shape(s.x, s.y, radii(s), bed_width, d_window));
}

Bulk measure_bulk(const ParticleSnapshot& s, double bed_width, double d_window) {
  const std::vector<double> radius = radii(s);
  const BedShape shape = measure_bed_shape(s.x, s.y, radius, bed_width, d_window);
  std::vector<std::size_t> inside;
  if (shape.packing_fraction > 0.0)
    for (std::size_t i = 0; i < s.x.size(); ++i)
      if (shape.in_window(s.x[i], s.y[i])) inside.push_back(i);
  if (inside.empty()) return {kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};
  const double d = *std::max_element(s.d.begin(), s.d.end());
  const double cell = 2.0 * (d_window > 0.0 ? d_window : d);
  const auto [psi6, six] = hexagonal_order(s, radius, inside);
  return {voidage_of(shape), coordination(s, radius, inside), velocity_fluctuation(s, inside) / d,
          local_velocity_fluctuation(s, inside, shape, cell), psi6, six};
}

namespace {

// Whitespace-separated tokens of the file after its two header lines, with errors that
// name the file.
class Tokens {
 public:
  Tokens(const std::string& path, std::istream& in) : path_(path), in_(in) {}

  [[noreturn]] void fail(const std::string& what) const { throw ParameterError(path_ + ": " + what); }

  std::optional<std::string> next() {
    std::string word;
    if (in_ >> word) return word;
    return std::nullopt;
  }
  std::string word(const std::string& what) {
    std::optional<std::string> w = next();
    if (!w) fail("file ends where " + what + " was expected");
    return *w;
  }
  void expect(const std::string& keyword) {
    const std::string w = word("'" + keyword + "'");
    if (w != keyword) fail("expected '" + keyword + "', found '" + w + "'");
  }
  double real(const std::string& what) {
    const std::string w = word(what);
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(w, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != w.size() || !std::isfinite(v)) fail(what + " '" + w + "' is not a finite number");
    return v;
  }
  long integer(const std::string& what) {
    const double v = real(what);
    if (v != std::floor(v)) fail(what + " '" + std::to_string(v) + "' is not an integer");
    return static_cast<long>(v);
  }

 private:
  const std::string& path_;
  std::istream& in_;
};

// The snapshot as it is being read: which sections have been seen, and the particle count
// from POINTS that every later section must agree with.
struct Reader {
  Tokens& tok;
  ParticleSnapshot s;
  std::optional<long> n;
  bool have_time = false, have_m = false, have_d = false, have_half = false, have_v = false;

  void count(const std::string& section) {
    const long c = tok.integer(section + " count");
    if (!n) tok.fail(section + " before POINTS");
    if (c != *n) tok.fail(section + " has " + std::to_string(c) + " values, POINTS has " + std::to_string(*n));
  }

  void field() {
    tok.word("FIELD name");
    const long arrays = tok.integer("FIELD array count");
    for (long a = 0; a < arrays; ++a) {
      const std::string name = tok.word("FIELD array name");
      const long comps = tok.integer(name + " components"), tuples = tok.integer(name + " tuples");
      tok.word(name + " type");
      if (comps * tuples != 1) tok.fail("FIELD array " + name + " must hold one value");
      const double v = tok.real(name);
      if (name == "TIME") {
        s.time = v;
        have_time = true;
      } else if (name == "m") {
        if (v != std::floor(v) || v < 1) tok.fail("m = " + std::to_string(v) + " is not a positive integer");
        s.m = static_cast<int>(v);
        have_m = true;
      }
    }
  }

  void points() {
    if (n) tok.fail("two POINTS sections");
    n = tok.integer("POINTS count");
    if (*n < 0) tok.fail("POINTS count is negative");
    tok.word("POINTS type");
    for (long i = 0; i < *n; ++i) {
      s.x.push_back(tok.real("x of point " + std::to_string(i)));
      s.y.push_back(tok.real("y of point " + std::to_string(i)));
      tok.real("z of point " + std::to_string(i));
    }
  }

  void vertices() {
    count("VERTICES");
    const long size = tok.integer("VERTICES size");
    for (long i = 0; i < size; ++i) tok.word("VERTICES entry");
  }

  void vectors() {
    const std::string name = tok.word("VECTORS name");
    tok.word(name + " type");
    if (!n) tok.fail("VECTORS " + name + " before POINTS");
    if (name != "velocity") {
      for (long i = 0; i < 3 * *n; ++i) tok.real(name + " component");
      return;
    }
    if (have_v) tok.fail("two VECTORS velocity");
    have_v = true;
    for (long i = 0; i < *n; ++i) {
      const std::string of = " of point " + std::to_string(i);
      s.vx.push_back(tok.real("velocity x" + of));
      s.vy.push_back(tok.real("velocity y" + of));
      tok.real("velocity z" + of);
    }
  }

  void scalar_value(const std::string& name, long i) {
    const std::string what = name + " of point " + std::to_string(i);
    if (name == "diameter") {
      const double d = tok.real(what);
      if (d <= 0.0) tok.fail(what + " = " + std::to_string(d) + " m is not positive");
      s.d.push_back(d);
    } else if (name == "half_set") {
      const long h = tok.integer(what);
      if (h != 0 && h != 1) tok.fail(what + " = " + std::to_string(h) + " is neither 0 (lower) nor 1 (upper)");
      s.half_set.push_back(static_cast<int>(h));
    } else {
      tok.real(what);
    }
  }

  void scalars() {
    const std::string name = tok.word("SCALARS name");
    tok.word(name + " type");
    if (tok.integer(name + " components") != 1) tok.fail("SCALARS " + name + " must have one component");
    tok.expect("LOOKUP_TABLE");
    tok.word("LOOKUP_TABLE name");
    if (!n) tok.fail("SCALARS " + name + " before POINTS");
    if ((name == "diameter" && have_d) || (name == "half_set" && have_half)) tok.fail("two SCALARS " + name);
    for (long i = 0; i < *n; ++i) scalar_value(name, i);
    have_d = have_d || name == "diameter";
    have_half = have_half || name == "half_set";
  }

  void section(const std::string& key) {
    if (key == "FIELD") field();
    else if (key == "POINTS") points();
    else if (key == "VERTICES") vertices();
    else if (key == "POINT_DATA") count("POINT_DATA");
    else if (key == "VECTORS") vectors();
    else if (key == "SCALARS") scalars();
    else tok.fail("unexpected '" + key + "' (not a section of a particle snapshot)");
  }

  void require_complete() const {
    if (!n) tok.fail("no POINTS section");
    if (!have_time) tok.fail("no FIELD array TIME");
    if (!have_m) tok.fail("no FIELD array m");
    if (!have_d) tok.fail("no SCALARS diameter");
    if (!have_half) tok.fail("no SCALARS half_set");
    if (!have_v) tok.fail("no VECTORS velocity");
  }
};

}  // namespace

ParticleSnapshot read_particles_vtk(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ParameterError(path + ": cannot open the particle snapshot");
  std::string line;
  if (!std::getline(in, line) || line.rfind("# vtk DataFile", 0) != 0)
    throw ParameterError(path + ": not a VTK legacy file (first line '" + line + "')");
  std::getline(in, line);  // title, free text
  Tokens tok(path, in);
  if (const std::string format = tok.word("ASCII"); format != "ASCII")
    tok.fail("only ASCII particle snapshots are read, found '" + format + "'");
  tok.expect("DATASET");
  if (const std::string type = tok.word("POLYDATA"); type != "POLYDATA")
    tok.fail("expected DATASET POLYDATA, found '" + type + "'");
  Reader r{tok, {}, std::nullopt};
  while (std::optional<std::string> key = tok.next()) r.section(*key);
  r.require_complete();
  return r.s;
}

}  // namespace spa::analysis
