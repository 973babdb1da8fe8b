#include "window/listing_diff.h"

#include <gtest/gtest.h>

namespace lightlab::window {
namespace {

std::vector<std::size_t> flagged(const std::vector<std::string>& before,
                                 const std::vector<std::string>& now) {
  const std::vector<bool> changed = changedLines(before, now);
  EXPECT_EQ(changed.size(), now.size());
  std::vector<std::size_t> at;
  for (std::size_t i = 0; i < changed.size(); ++i)
    if (changed[i]) at.push_back(i);
  return at;
}

TEST(ListingDiff, SplitsLines) {
  EXPECT_EQ(splitLines("a;\nb;\n"), (std::vector<std::string>{"a;", "b;"}));
  EXPECT_EQ(splitLines("a;\n\nb;"), (std::vector<std::string>{"a;", "", "b;"}));
  EXPECT_TRUE(splitLines("").empty());
}

TEST(ListingDiff, NothingChanged) {
  const std::vector<std::string> a{"glEnable(GL_LIGHTING);", "glEnable(GL_LIGHT0);"};
  EXPECT_TRUE(flagged(a, a).empty());
}

TEST(ListingDiff, AChangedArgument) {
  const std::vector<std::string> a{"glEnable(GL_LIGHTING);",
                                   "glLightfv(GL_LIGHT0, GL_DIFFUSE, {1, 1, 1, 1});",
                                   "glEnable(GL_LIGHT0);", "glDrawElements(...);"};
  std::vector<std::string> b = a;
  b[1] = "glLightfv(GL_LIGHT0, GL_DIFFUSE, {0.5, 0.5, 0.5, 1});";
  EXPECT_EQ(flagged(a, b), (std::vector<std::size_t>{1}));
}

TEST(ListingDiff, InsertedAndRemovedCalls) {
  const std::vector<std::string> a{"x;", "y;", "z;"};
  EXPECT_EQ(flagged(a, {"x;", "new;", "y;", "z;"}), (std::vector<std::size_t>{1}));
  EXPECT_TRUE(flagged(a, {"x;", "z;"}).empty());  // a removal leaves nothing to flag
  EXPECT_EQ(flagged({}, {"x;"}), (std::vector<std::size_t>{0}));
}

TEST(ListingDiff, RepeatedLinesAreMatchedOnce) {
  // Two objects with the same material call: a third one is new.
  const std::vector<std::string> a{"head;", "m;", "draw;", "m;", "draw;", "tail;"};
  const std::vector<std::string> b{"head;", "m;", "draw;", "m;", "draw;", "m;", "draw;", "tail;"};
  const auto at = flagged(a, b);
  EXPECT_EQ(at.size(), 2u);
}

}  // namespace
}  // namespace lightlab::window
