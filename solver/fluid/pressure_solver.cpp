#include "pressure_solver.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <sstream>

#include "../params.hpp"

namespace spa {

FivePointSystem::FivePointSystem(int nx_, int ny_)
    : nx(nx_),
      ny(ny_),
      ax(static_cast<std::size_t>(nx_ + 1) * ny_, 0.0),
      ay(static_cast<std::size_t>(nx_) * (ny_ + 1), 0.0),
      b(static_cast<std::size_t>(nx_) * ny_, 0.0) {}

// One grid of the hierarchy: its links, the diagonal they imply, and the V-cycle's vectors.
struct PressureSolver::Level {
  FivePointSystem links;  // links.b unused
  std::vector<double> diag, rhs, e, res;
  Eigen::LLT<Eigen::MatrixXd> direct;  // the coarsest level only

  int nx() const { return links.nx; }
  int ny() const { return links.ny; }
};

namespace {

using Links = FivePointSystem;

std::size_t xf(const Links& s, int i, int j) { return static_cast<std::size_t>(j) * (s.nx + 1) + i; }
std::size_t yf(const Links& s, int i, int j) { return static_cast<std::size_t>(j) * s.nx + i; }
std::size_t at(const Links& s, int i, int j) { return static_cast<std::size_t>(j) * s.nx + i; }

// Grids below this many cells are swept on one thread: a sweep of them takes a few µs, as
// long as waking the threads (on the bench's 42 x 125 grid the coupled rate on 2 threads
// was the same either way, 1.80e7 particle-steps/s).
constexpr std::size_t kParallelCells = 4096;
bool in_parallel(const Links& s) { return static_cast<std::size_t>(s.nx) * s.ny >= kParallelCells; }

// Σ_nb a_nb x_nb at cell (i, j): the off-diagonal part of A x, negated.
double neighbour_sum(const Links& s, const std::vector<double>& x, int i, int j) {
  double sum = 0.0;
  if (i > 0) sum += s.ax[xf(s, i, j)] * x[at(s, i - 1, j)];
  if (i + 1 < s.nx) sum += s.ax[xf(s, i + 1, j)] * x[at(s, i + 1, j)];
  if (j > 0) sum += s.ay[yf(s, i, j)] * x[at(s, i, j - 1)];
  if (j + 1 < s.ny) sum += s.ay[yf(s, i, j + 1)] * x[at(s, i, j + 1)];
  return sum;
}

std::vector<double> diagonal(const Links& s) {
  std::vector<double> d(static_cast<std::size_t>(s.nx) * s.ny);
#pragma omp parallel for schedule(static) if (in_parallel(s))
  for (int j = 0; j < s.ny; ++j)
    for (int i = 0; i < s.nx; ++i)
      d[at(s, i, j)] = s.ax[xf(s, i, j)] + s.ax[xf(s, i + 1, j)] + s.ay[yf(s, i, j)] + s.ay[yf(s, i, j + 1)];
  return d;
}

// y = A x.
void apply(const Links& s, const std::vector<double>& diag, const std::vector<double>& x, std::vector<double>& y) {
#pragma omp parallel for schedule(static) if (in_parallel(s))
  for (int j = 0; j < s.ny; ++j)
    for (int i = 0; i < s.nx; ++i) {
      const std::size_t P = at(s, i, j);
      y[P] = diag[P] * x[P] - neighbour_sum(s, x, i, j);
    }
}

// r = b − A x.
void residual(const Links& s, const std::vector<double>& diag, const std::vector<double>& b,
              const std::vector<double>& x, std::vector<double>& r) {
  apply(s, diag, x, r);
#pragma omp parallel for schedule(static) if (in_parallel(s))
  for (std::size_t k = 0; k < r.size(); ++k) r[k] = b[k] - r[k];
}

// Gauss–Seidel on the cells of one colour, (i + j) % 2 == colour: they depend only on the
// other colour, so the sweep's result does not depend on the order or the threads.
void colour_sweep(const Links& s, const std::vector<double>& diag, const std::vector<double>& b,
                  std::vector<double>& x, int colour) {
#pragma omp parallel for schedule(static) if (in_parallel(s))
  for (int j = 0; j < s.ny; ++j)
    for (int i = (j + colour) % 2; i < s.nx; i += 2) {
      const std::size_t P = at(s, i, j);
      x[P] = (b[P] + neighbour_sum(s, x, i, j)) / diag[P];
    }
}

// Row sums in parallel, then the rows in order: the same bits for any thread count.
double dot(const Links& s, const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> rows(static_cast<std::size_t>(s.ny));
#pragma omp parallel for schedule(static) if (in_parallel(s))
  for (int j = 0; j < s.ny; ++j) {
    double sum = 0.0;
    for (int i = 0; i < s.nx; ++i) sum += a[at(s, i, j)] * b[at(s, i, j)];
    rows[static_cast<std::size_t>(j)] = sum;
  }
  double total = 0.0;
  for (double r : rows) total += r;
  return total;
}

Links coarsen(const Links& f) {
  Links c((f.nx + 1) / 2, (f.ny + 1) / 2);
  // Coarse x-face I lies on fine face 2I; coarse y-face J on fine face 2J (J = ny_c: the
  // outlet, on fine face ny whether ny is even or odd).
#pragma omp parallel for schedule(static) if (in_parallel(f))
  for (int J = 0; J < c.ny; ++J) {
    for (int I = 1; I < c.nx; ++I) {
      double sum = 0.0;
      for (int j = 2 * J; j < std::min(2 * J + 2, f.ny); ++j) sum += f.ax[xf(f, 2 * I, j)];
      c.ax[xf(c, I, J)] = 0.5 * sum;
    }
    for (int I = 0; I < c.nx; ++I) {
      double sum = 0.0;
      for (int i = 2 * I; i < std::min(2 * I + 2, f.nx); ++i) sum += f.ay[yf(f, i, 2 * J)];
      c.ay[yf(c, I, J)] = 0.5 * sum;
    }
  }
  for (int I = 0; I < c.nx; ++I) {
    double sum = 0.0;
    for (int i = 2 * I; i < std::min(2 * I + 2, f.nx); ++i) sum += f.ay[yf(f, i, f.ny)];
    c.ay[yf(c, I, c.ny)] = 0.5 * sum;
  }
  return c;
}

Eigen::MatrixXd dense(const Links& s, const std::vector<double>& diag) {
  const auto n = static_cast<Eigen::Index>(s.nx) * s.ny;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < s.ny; ++j)
    for (int i = 0; i < s.nx; ++i) {
      const auto P = static_cast<Eigen::Index>(at(s, i, j));
      A(P, P) = diag[static_cast<std::size_t>(P)];
      if (i + 1 < s.nx) A(P, P + 1) = A(P + 1, P) = -s.ax[xf(s, i + 1, j)];
      if (j + 1 < s.ny) A(P, P + s.nx) = A(P + s.nx, P) = -s.ay[yf(s, i, j + 1)];
    }
  return A;
}

[[noreturn]] void fail(double t, const std::string& why) {
  std::ostringstream s;
  s << "gas pressure equation could not be solved at t = " << t << " s: " << why
    << " (check the voidage and the time step)";
  throw SimulationError(s.str());
}

}  // namespace

PressureSolver::PressureSolver() = default;
PressureSolver::~PressureSolver() = default;

void PressureSolver::build_levels(const FivePointSystem& s) {
  if (levels_.empty() || levels_[0].nx() != s.nx || levels_[0].ny() != s.ny) levels_.clear();
  std::size_t l = 0;
  for (Links links = s;; links = coarsen(levels_[l - 1].links)) {
    if (levels_.size() <= l) levels_.emplace_back();
    Level& L = levels_[l];
    L.links = std::move(links);
    L.links.b.clear();
    L.diag = diagonal(L.links);
    const std::size_t n = L.diag.size();
    L.rhs.resize(n);
    L.e.resize(n);
    L.res.resize(n);
    ++l;
    if (n <= static_cast<std::size_t>(kCoarsest) || (L.nx() == 1 && L.ny() == 1)) break;
  }
  levels_.resize(l);
}

// e ≈ A_l⁻¹ r, from e = 0.
void PressureSolver::v_cycle(std::size_t l, const std::vector<double>& r, std::vector<double>& e) {
  Level& L = levels_[l];
  const Links& s = L.links;
  if (l + 1 == levels_.size()) {
    const Eigen::Map<const Eigen::VectorXd> rv(r.data(), static_cast<Eigen::Index>(r.size()));
    Eigen::Map<Eigen::VectorXd>(e.data(), static_cast<Eigen::Index>(e.size())) = L.direct.solve(rv);
    return;
  }
  std::fill(e.begin(), e.end(), 0.0);
  for (int colour : {0, 1, 0, 1}) colour_sweep(s, L.diag, r, e, colour);
  residual(s, L.diag, r, e, L.res);
  Level& C = levels_[l + 1];
#pragma omp parallel for schedule(static) if (in_parallel(s))
  for (int J = 0; J < C.ny(); ++J)
    for (int I = 0; I < C.nx(); ++I) {
      double sum = 0.0;
      for (int j = 2 * J; j < std::min(2 * J + 2, s.ny); ++j)
        for (int i = 2 * I; i < std::min(2 * I + 2, s.nx); ++i) sum += L.res[at(s, i, j)];
      C.rhs[at(C.links, I, J)] = sum;
    }
  v_cycle(l + 1, C.rhs, C.e);
#pragma omp parallel for schedule(static) if (in_parallel(s))
  for (int j = 0; j < s.ny; ++j)
    for (int i = 0; i < s.nx; ++i) e[at(s, i, j)] += C.e[at(C.links, i / 2, j / 2)];
  for (int colour : {1, 0, 1, 0}) colour_sweep(s, L.diag, r, e, colour);
}

PressureSolveStats PressureSolver::solve(const FivePointSystem& s, std::vector<double>& p, double t) {
  build_levels(s);
  Level& last = levels_.back();
  last.direct.compute(dense(last.links, last.diag));
  if (last.direct.info() != Eigen::Success) fail(t, "the coarsest grid's matrix is not positive definite");

  const std::vector<double>& diag = levels_[0].diag;
  const std::size_t n = s.size();
  std::vector<double> r(n), z(n), d(n), q(n);
  residual(s, diag, s.b, p, r);
  const double b_norm = std::sqrt(dot(s, s.b, s.b));
  PressureSolveStats stats;
  if (b_norm == 0.0) {  // nothing to remove: p = 0 exactly
    std::fill(p.begin(), p.end(), 0.0);
    return stats;
  }
  auto done = [&](double r_norm) {
    stats.relative_residual = b_norm > 0.0 ? r_norm / b_norm : 0.0;
    return r_norm <= kRelativeTolerance * b_norm;
  };
  if (done(std::sqrt(dot(s, r, r)))) return stats;
  v_cycle(0, r, z);
  d = z;
  double rz = dot(s, r, z);
  for (stats.iterations = 1; stats.iterations <= kMaxIterations; ++stats.iterations) {
    apply(s, diag, d, q);
    const double dq = dot(s, d, q);
    if (!(dq > 0.0 && rz > 0.0)) fail(t, "conjugate gradients broke down (matrix not positive definite)");
    const double alpha = rz / dq;
#pragma omp parallel for schedule(static) if (in_parallel(s))
    for (std::size_t k = 0; k < n; ++k) {
      p[k] += alpha * d[k];
      r[k] -= alpha * q[k];
    }
    if (done(std::sqrt(dot(s, r, r)))) return stats;
    v_cycle(0, r, z);
    const double rz_new = dot(s, r, z);
    const double beta = rz_new / rz;
    rz = rz_new;
#pragma omp parallel for schedule(static) if (in_parallel(s))
    for (std::size_t k = 0; k < n; ++k) d[k] = z[k] + beta * d[k];
  }
  fail(t, "conjugate gradients did not converge in " + std::to_string(kMaxIterations) + " iterations");
}

}  // namespace spa
