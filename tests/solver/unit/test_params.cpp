#include <gtest/gtest.h>

#include "solver/params.hpp"

TEST(Interval, DescribesOpenAndClosedEnds) {
  EXPECT_EQ(spa::open_closed(0, 1).describe(), "(0, 1]");
  EXPECT_EQ(spa::non_negative().describe(), "[0, inf)");
}
