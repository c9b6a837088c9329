#include <gtest/gtest.h>

#include <sstream>

#include "semloc/semantic/classes.h"
#include "semloc/semantic/label_set.h"
#include "semloc/util/error.h"

namespace semloc {
namespace {

TEST(LabelSet, InlineWordAsTheOldMask) {
  const LabelSet a = 0b1011, b = 0b0100;
  EXPECT_FALSE(a.intersects(b));
  EXPECT_TRUE(a.intersects(LabelSet(0b0010)));
  EXPECT_EQ(a & LabelSet(0b0110), LabelSet(0b0010));
  EXPECT_EQ(a | b, LabelSet(0b1111));
  EXPECT_EQ(a.minus(0b0011), LabelSet(0b1000));
  EXPECT_EQ(a.ids(), (std::vector<int>{0, 1, 3}));
  EXPECT_EQ(a.count(), 3);
  EXPECT_EQ(a.maxId(), 3);
  EXPECT_TRUE(LabelSet().empty());
  EXPECT_EQ(LabelSet(), 0u);
  EXPECT_EQ(LabelSet::of(63).low(), uint64_t{1} << 63);
}

TEST(LabelSet, IdsBeyondSixtyFour) {
  LabelSet s = LabelSet::of(79);
  s.set(3);
  s.set(200);
  EXPECT_TRUE(s.has(79));
  EXPECT_TRUE(s.has(200));
  EXPECT_FALSE(s.has(78));
  EXPECT_FALSE(s.has(1000));
  EXPECT_EQ(s.ids(), (std::vector<int>{3, 79, 200}));
  EXPECT_EQ(s.maxId(), 200);
  EXPECT_TRUE(s.intersects(LabelSet::of(79)));
  EXPECT_FALSE(s.intersects(LabelSet::of(80)));
  EXPECT_FALSE(LabelSet::of(80).intersects(LabelSet::of(3)));
  // Normalised: removing the high ids gives the plain inline set, equal to the literal.
  EXPECT_EQ(s.minus(LabelSet::of(79) | LabelSet::of(200)), LabelSet(0b1000));
  EXPECT_EQ((s & LabelSet(0b1000)).words(), 1u);
  EXPECT_EQ(LabelSet::fromWords({s.word(0), s.word(1), s.word(2), s.word(3), 0}), s);
  std::ostringstream o;
  o << s;
  EXPECT_EQ(o.str(), "{3, 79, 200}");
}

TEST(ClassSet, EightyClassesAndMore) {
  std::vector<SemanticClass> c;
  for (int i = 0; i < 80; ++i)
    c.push_back({std::string(1, 'c') += std::to_string(i), i, i % 10 == 0});
  const ClassSet s(c);
  EXPECT_EQ(s.allMask().count(), 80);
  EXPECT_EQ(s.staticMask().ids(), (std::vector<int>{0, 10, 20, 30, 40, 50, 60, 70}));
  EXPECT_TRUE(s.movableMask().has(79));
  EXPECT_FALSE(s.movableMask().has(70));
  EXPECT_THROW(ClassSet({{"x", -1, false}}), InputError);
  EXPECT_THROW(ClassSet({{"x", kMaxClassId + 1, false}}), InputError);
}

}  // namespace
}  // namespace semloc
