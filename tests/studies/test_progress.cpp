// The progress display: plain lines for logs, lines redrawn in place on a terminal. The
// terminal case is checked by replaying the output through a minimal screen model (the
// cursor moves and line clears the board uses), so what a user would see is asserted.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "studies/progress.hpp"

namespace spa::studies {
namespace {

// Everything written to a FILE*, as a string.
struct Capture {
  char* buf = nullptr;
  std::size_t size = 0;
  std::FILE* f = open_memstream(&buf, &size);
  std::string text() {
    std::fflush(f);
    return std::string(buf, size);
  }
  ~Capture() {
    std::fclose(f);
    std::free(buf);
  }
};

// Replays \r, \n, ESC[2K (clear line) and ESC[nA (cursor up) onto a list of screen rows.
std::vector<std::string> screen(const std::string& out) {
  std::vector<std::string> rows(1);
  std::size_t row = 0, col = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const char c = out[i];
    if (c == '\033') {
      const std::size_t end = out.find_first_of("AK", i);
      const std::string arg = out.substr(i + 2, end - i - 2);
      if (out[end] == 'A') row -= static_cast<std::size_t>(std::stoi(arg));
      else rows[row].clear();
      i = end;
    } else if (c == '\r') {
      col = 0;
    } else if (c == '\n') {
      if (++row == rows.size()) rows.emplace_back();
      col = 0;
    } else {
      if (rows[row].size() <= col) rows[row].resize(col + 1, ' ');
      rows[row][col++] = c;
    }
  }
  while (!rows.empty() && rows.back().empty()) rows.pop_back();
  return rows;
}

TEST(Progress, DurationsReadLikeAClock) {
  EXPECT_EQ(format_duration(41.2), "41s");
  EXPECT_EQ(format_duration(727), "12m07s");
  EXPECT_EQ(format_duration(7500), "2h05m");
  EXPECT_EQ(format_duration(-1.0), "?");
}

TEST(Progress, PlainLinesNameTheRunTimesAndEta) {
  Capture c;
  {
    ProgressBoard board(c.f, 2, false, 0.0);
    board.update(0, "group_d_dry m=3 seed 1", {.pouring = true, .t = 0.25});
    board.update(0, "group_d_dry m=3 seed 1", {.t = 0.5, .t_end = 2.0, .dem_steps = 100});
    board.update(1, "group_a_bubbling m=1 seed 2", {.t = 0.1, .t_end = 1.8, .dem_steps = 50});
    board.finish(0, "group_d_dry m=3 seed 1: complete");
  }
  const std::string out = c.text();
  EXPECT_EQ(out.find('\033'), std::string::npos) << "no escape codes in a log";
  EXPECT_NE(out.find("group_d_dry m=3 seed 1: pouring the bed (0.250 s settled)"), std::string::npos) << out;
  EXPECT_NE(out.find("group_d_dry m=3 seed 1: t = 0.500 / 2.000 s ( 25%)"), std::string::npos) << out;
  EXPECT_NE(out.find("steps/s, ETA"), std::string::npos) << out;
  EXPECT_NE(out.find("group_a_bubbling m=1 seed 2: t = 0.100 / 1.800 s"), std::string::npos) << out;
  EXPECT_NE(out.find("group_d_dry m=3 seed 1: complete\n"), std::string::npos) << out;
}

TEST(Progress, PlainLinesAreRateLimited) {
  Capture c;
  ProgressBoard board(c.f, 1, false, 3600.0);
  for (int k = 1; k <= 100; ++k) board.update(0, "run", {.t = 0.01 * k, .t_end = 1.0, .dem_steps = k});
  EXPECT_EQ(c.text(), "") << "nothing before the first interval has passed";
}

TEST(Progress, TerminalShowsFinishedRunsAboveOneLivePerWorker) {
  Capture c;
  {
    ProgressBoard board(c.f, 2, true);
    board.update(0, "A m=1 seed 1", {.t = 0.1, .t_end = 1.0, .dem_steps = 10});
    board.update(1, "B m=1 seed 1", {.pouring = true, .t = 0.2});
    board.finish(1, "B m=1 seed 1: complete");
    board.update(1, "C m=3 seed 1", {.t = 0.3, .t_end = 1.0, .dem_steps = 30});
    board.finish(0, "A m=1 seed 1: complete");
    // The board redraws at most every 250 ms; a finish always redraws.
    const std::vector<std::string> s = screen(c.text());
    ASSERT_EQ(s.size(), 3u) << c.text();
    EXPECT_EQ(s[0], "B m=1 seed 1: complete");
    EXPECT_EQ(s[1], "A m=1 seed 1: complete");
    EXPECT_EQ(s[2].rfind("  C m=3 seed 1: t = 0.300 / 1.000 s", 0), 0u) << s[2];
    board.finish(1, "C m=3 seed 1: complete");
  }
  const std::vector<std::string> s = screen(c.text());
  ASSERT_EQ(s.size(), 3u) << c.text();
  EXPECT_EQ(s[2], "C m=3 seed 1: complete") << "no live line left behind";
}

}  // namespace
}  // namespace spa::studies
