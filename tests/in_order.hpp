#pragma once
// Order checks on text: each part's first occurrence is found, and after the previous
// part's. EXPECT_LT(s.find(a), s.find(b)) passes when b is missing (npos is the largest
// size_t), so an order check must first find both.

#include <gtest/gtest.h>

#include <initializer_list>
#include <string>

namespace spa::testing {

inline ::testing::AssertionResult in_order(const std::string& text, std::initializer_list<std::string> parts) {
  std::size_t previous = 0;
  const std::string* previous_part = nullptr;
  for (const std::string& part : parts) {
    const std::size_t at = text.find(part);
    if (at == std::string::npos) return ::testing::AssertionFailure() << "'" << part << "' is missing";
    if (previous_part && at <= previous)
      return ::testing::AssertionFailure() << "'" << part << "' (at " << at << ") is not after '" << *previous_part
                                           << "' (at " << previous << ")";
    previous = at;
    previous_part = &part;
  }
  return ::testing::AssertionSuccess();
}

}  // namespace spa::testing
