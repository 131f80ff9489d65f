#pragma once
// Progress of the runs in flight, one line per worker: scenario, m, seed, simulated time
// over total, DEM steps per second and ETA. On a terminal the lines are redrawn in place
// (ANSI cursor moves) with finished runs scrolling above them; otherwise (a log file, a
// pipe, CI) each worker prints a plain line every `plain_interval` seconds of wall time.
// Thread-safe: workers call update() and finish() concurrently.

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>
#include <vector>

namespace spa::studies {

// What a run is doing, reported as it goes.
struct RunState {
  bool pouring = false;          // settling the initial bed; t is the pour's simulated time
  double t = 0.0, t_end = 0.0;   // simulated time and end time, s
  std::int64_t dem_steps = 0;    // DEM steps taken so far in this phase
};

// "2h05m", "12m07s", "41s".
std::string format_duration(double seconds);

class ProgressBoard {
 public:
  // live: redraw in place (a terminal); otherwise plain lines every plain_interval s.
  ProgressBoard(std::FILE* out, int slots, bool live, double plain_interval = 10.0);
  ~ProgressBoard();
  ProgressBoard(const ProgressBoard&) = delete;
  ProgressBoard& operator=(const ProgressBoard&) = delete;

  // Whether `out` is a terminal that understands cursor moves.
  static bool is_terminal(std::FILE* out);

  void update(int slot, const std::string& label, const RunState& state);
  // A permanent line (a run ended, a message); the slot's live line is cleared.
  void finish(int slot, const std::string& line);

 private:
  struct Line {
    std::string label, text;
    bool pouring = false;
    std::chrono::steady_clock::time_point t0, last_plain;
    double t_first = 0.0;
    std::int64_t steps_first = 0;
    bool started = false;
  };
  std::string describe(Line& l, const RunState& s, std::chrono::steady_clock::time_point now);
  void redraw();
  void draw_block(int on_screen);

  std::FILE* out_;
  bool live_;
  double plain_interval_;
  std::vector<Line> lines_;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point last_draw_{};
  int drawn_ = 0;  // live lines on screen below the permanent output
};

}  // namespace spa::studies
