#include "progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace spa::studies {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "?";
  const long s = std::lround(seconds);
  char buf[32];
  if (s >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  else if (s >= 60) std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  else std::snprintf(buf, sizeof buf, "%lds", s);
  return buf;
}

ProgressBoard::ProgressBoard(std::FILE* out, int slots, bool live, double plain_interval)
    : out_(out), live_(live), plain_interval_(plain_interval), lines_(static_cast<std::size_t>(slots)) {}

ProgressBoard::~ProgressBoard() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (Line& l : lines_) l.text.clear();
  redraw();
}

bool ProgressBoard::is_terminal(std::FILE* out) {
  const char* term = std::getenv("TERM");
  return ::isatty(::fileno(out)) && term && std::strcmp(term, "dumb") != 0;
}

std::string ProgressBoard::describe(Line& l, const RunState& s, std::chrono::steady_clock::time_point now) {
  char buf[256];
  if (s.pouring) {
    std::snprintf(buf, sizeof buf, "%s: pouring the bed (%.3f s settled)", l.label.c_str(), s.t);
    return buf;
  }
  // Rates since this run's first step here (a resumed run counts from the resume).
  if (!l.started || l.pouring) {
    l.started = true;
    l.t0 = now;
    l.t_first = s.t;
    l.steps_first = s.dem_steps;
  }
  const double wall = std::chrono::duration<double>(now - l.t0).count();
  const double sim_rate = wall > 0.0 ? (s.t - l.t_first) / wall : 0.0;
  const double step_rate = wall > 0.0 ? static_cast<double>(s.dem_steps - l.steps_first) / wall : 0.0;
  const std::string eta = sim_rate > 0.0 ? format_duration((s.t_end - s.t) / sim_rate) : "?";
  std::snprintf(buf, sizeof buf, "%s: t = %.3f / %.3f s (%3.0f%%), %.3g steps/s, ETA %s", l.label.c_str(), s.t,
                s.t_end, 100.0 * s.t / s.t_end, step_rate, eta.c_str());
  return buf;
}

void ProgressBoard::update(int slot, const std::string& label, const RunState& state) {
  const auto now = std::chrono::steady_clock::now();
  std::lock_guard<std::mutex> lock(mutex_);
  Line& l = lines_.at(static_cast<std::size_t>(slot));
  if (l.label != label) {
    l = Line{};
    l.label = label;
    l.last_plain = now;
  }
  l.text = describe(l, state, now);
  l.pouring = state.pouring;
  if (live_) {
    if (now - last_draw_ >= std::chrono::milliseconds(250)) redraw();
    return;
  }
  if (std::chrono::duration<double>(now - l.last_plain).count() >= plain_interval_) {
    l.last_plain = now;
    std::fprintf(out_, "  %s\n", l.text.c_str());
    std::fflush(out_);
  }
}

void ProgressBoard::finish(int slot, const std::string& line) {
  std::lock_guard<std::mutex> lock(mutex_);
  lines_.at(static_cast<std::size_t>(slot)) = Line{};
  if (!live_) {
    std::fprintf(out_, "%s\n", line.c_str());
    std::fflush(out_);
    return;
  }
  const int on_screen = drawn_;
  if (on_screen > 0) std::fprintf(out_, "\033[%dA", on_screen);
  std::fprintf(out_, "\r\033[2K%s\n", line.c_str());
  draw_block(std::max(on_screen - 1, 0));
}

void ProgressBoard::redraw() {
  if (!live_) return;
  if (drawn_ > 0) std::fprintf(out_, "\033[%dA", drawn_);
  draw_block(drawn_);
}

// With the cursor at the top of the live block, of which `on_screen` old lines are shown:
// writes the current lines, blanks what is left of the old ones, and ends below the block.
void ProgressBoard::draw_block(int on_screen) {
  int n = 0;
  for (const Line& l : lines_)
    if (!l.text.empty()) {
      std::fprintf(out_, "\r\033[2K  %s\n", l.text.c_str());
      ++n;
    }
  for (int k = n; k < on_screen; ++k) std::fprintf(out_, "\r\033[2K\n");
  if (on_screen > n) std::fprintf(out_, "\033[%dA", on_screen - n);
  drawn_ = n;
  last_draw_ = std::chrono::steady_clock::now();
  std::fflush(out_);
}

}  // namespace spa::studies
