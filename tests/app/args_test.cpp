#include "app/args.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

using prism3d::app::Args;
using prism3d::app::UsageError;

TEST(Args, ValuesFlagsAndPositionals) {
  Args a({"scene", "--iters", "12", "--rate=0.5", "--recentre", "--name", "x"});
  EXPECT_EQ(a.get_int("iters", 0), 12);
  EXPECT_EQ(a.get_double("rate", 0), 0.5);
  EXPECT_TRUE(a.flag("recentre"));
  EXPECT_FALSE(a.flag("absent"));
  EXPECT_EQ(a.get_or("name", ""), "x");
  EXPECT_EQ(a.positional(0, "SCENE"), "scene");
  EXPECT_NO_THROW(a.finish());
}

TEST(Args, AFlagBeforeAPositionalGivesItBack) {
  Args a({"--quiet", "scene"});
  EXPECT_TRUE(a.flag("quiet"));
  ASSERT_EQ(a.positionals().size(), 1u);
  EXPECT_EQ(a.positionals()[0], "scene");
}

TEST(Args, ListsSkipEmptyItems) {
  Args a({"--methods", "builtin,,colmap"});
  EXPECT_EQ(a.get_list("methods", ""), (std::vector<std::string>{"builtin", "colmap"}));
  EXPECT_EQ(a.get_list("other", "a,b"), (std::vector<std::string>{"a", "b"}));
}

TEST(Args, BadValuesAndUnknownOptionsAreUsageErrors) {
  Args a({"--iters", "many", "--rate", "fast", "--typo", "1", "--empty"});
  EXPECT_THROW(a.get_int("iters", 0), UsageError);
  EXPECT_THROW(a.get_double("rate", 0), UsageError);
  EXPECT_THROW(a.get("empty"), UsageError);
  EXPECT_THROW(a.finish(), UsageError);
  EXPECT_THROW(Args({}).positional(0, "SCENE"), UsageError);
}

struct Flow {
  int grid = 10;
  bool features = true;
};
struct Init {
  Flow flow;
  bool quiet = false;
};

// A table with a nested member and a negated switch, read from the command line.
TEST(ReadOptions, NestedRowsAndNegatedSwitches) {
  const prism3d::OptionTable<Init> rows = {
      prism3d::option("grid", "", &Init::flow, &Flow::grid, "PX", "query grid spacing").at_least(1),
      prism3d::option("no-features", "", &Init::flow, &Flow::features, "", "flow tracks only").negate(),
      prism3d::option("quiet", "", &Init::quiet, "", "no progress lines"),
  };
  Init o;
  Args a({"--grid", "4", "--no-features"});
  prism3d::app::read_options(a, rows, o);
  EXPECT_EQ(o.flow.grid, 4);
  EXPECT_FALSE(o.flow.features);
  EXPECT_FALSE(o.quiet);
  Args bad({"--grid", "0"});
  EXPECT_THROW(prism3d::app::read_options(bad, rows, o), UsageError);
}

TEST(Args, Help) {
  EXPECT_TRUE(Args({"--help"}).wants_help());
  EXPECT_TRUE(Args({"x", "-h"}).wants_help());
  EXPECT_FALSE(Args({"x"}).wants_help());
}

}  // namespace

TEST(ParseIntList, ListsBoundsAndSuffixes) {
  using prism3d::app::parse_int_list;
  EXPECT_EQ(parse_int_list("levels", "1,3,11", 1), (std::vector<int>{1, 3, 11}));
  EXPECT_EQ(parse_int_list("counts", "5k,50000,1M", 1, true), (std::vector<int>{5000, 50000, 1000000}));
  EXPECT_THROW(parse_int_list("counts", "5k", 1), prism3d::app::UsageError);  // no suffixes asked for
  EXPECT_THROW(parse_int_list("levels", "1,0", 1), prism3d::app::UsageError);
  EXPECT_THROW(parse_int_list("levels", "1,x", 1), prism3d::app::UsageError);
  EXPECT_THROW(parse_int_list("levels", "", 1), prism3d::app::UsageError);
  try {
    parse_int_list("offsets", "2,-1", 1);
    FAIL();
  } catch (const prism3d::app::UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--offsets"), std::string::npos);
  }
}
