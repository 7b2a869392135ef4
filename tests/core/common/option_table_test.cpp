#include "core/common/option_table.hpp"

#include <gtest/gtest.h>

#include <string>

namespace {

using namespace prism3d;

enum class Colour { kRed, kGreen };
PRISM3D_ENUM_NAMES(Colour, {Colour::kRed, "red"}, {Colour::kGreen, "green"}, {Colour::kRed, "rouge"})

struct Inner {
  double weight = 3;
  Colour tint = Colour::kRed;
};

struct Demo {
  Inner inner;
  int count = 3;
  double rate = 5e-3;
  bool loud = false;
  std::string name;
  std::uint64_t seed = 0;
  Colour colour = Colour::kGreen;
};

const OptionTable<Demo>& demo_options() {
  static const OptionTable<Demo> rows = {
      option("count", "count", &Demo::count, "N", "how many").at_least(1),
      option("rate", "rate", &Demo::rate, "LR", "step size").within(0, 1),
      option("loud", "loud", &Demo::loud, "", "say more"),
      option("", "name", &Demo::name, "", "saved only"),
      option("seed", "seed", &Demo::seed, "S", "RNG seed"),
      option("colour", "colour", &Demo::colour, "C", "paint").live_set([](Demo& d, double v, const LiveContext&) {
        d.colour = v > 0 ? Colour::kRed : Colour::kGreen;
      }),
      option("weight", "", &Demo::inner, &Inner::weight, "W", "nested weight").at_least(0),
      option("tint", "", &Demo::inner, &Inner::tint, "C", "nested tint"),
  };
  return rows;
}

TEST(EnumNames, RoundTripAndOneErrorListingTheChoices) {
  EXPECT_STREQ(to_string(Colour::kRed), "red");
  EXPECT_EQ(from_string<Colour>("green"), Colour::kGreen);
  EXPECT_EQ(enum_choices<Colour>(), "red | green");
  EXPECT_EQ(from_string<Colour>("rouge"), Colour::kRed) << "an alias is accepted, not shown";
  try {
    from_string<Colour>("blue");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "unknown value 'blue' (red | green)");
  }
}

TEST(OptionTable, HelpPrintsDefaultsFromTheStructAndChoices) {
  Demo d;
  d.count = 7;
  const std::string help = options_help(demo_options(), d);
  EXPECT_NE(help.find("  --count N             how many (7)\n"), std::string::npos) << help;
  EXPECT_NE(help.find("--rate LR             step size (0.005)\n"), std::string::npos) << help;
  EXPECT_NE(help.find("--loud                say more\n"), std::string::npos) << help;
  EXPECT_NE(help.find("--colour C            paint: red | green (green)\n"), std::string::npos) << help;
  EXPECT_EQ(help.find("saved only"), std::string::npos) << "a row without a flag is not on the command line";
}

TEST(OptionTable, ParsesTextAndNamesWhatWasExpected) {
  Demo d;
  const auto& rows = demo_options();
  parse_option_text(rows[0], d, "12");
  EXPECT_EQ(d.count, 12);
  parse_option_text(rows[1], d, "0.25");
  EXPECT_EQ(d.rate, 0.25);
  parse_option_text(rows[4], d, "-1");
  EXPECT_EQ(d.seed, static_cast<std::uint64_t>(-1));
  parse_option_text(rows[5], d, "red");
  EXPECT_EQ(d.colour, Colour::kRed);
  EXPECT_THROW(parse_option_text(rows[0], d, "12x"), Error);
  EXPECT_THROW(parse_option_text(rows[1], d, "fast"), Error);
  EXPECT_THROW(parse_option_text(rows[5], d, "blue"), Error);
}

TEST(OptionTable, RowsReachIntoSubOptionStructs) {
  Demo d;
  const auto& rows = demo_options();
  parse_option_text(rows[6], d, "0.5");
  parse_option_text(rows[7], d, "green");
  EXPECT_EQ(d.inner.weight, 0.5);
  EXPECT_EQ(d.inner.tint, Colour::kGreen);
  const std::string help = options_help(rows, Demo{});
  EXPECT_NE(help.find("--weight W            nested weight (3)\n"), std::string::npos) << help;
  EXPECT_NE(help.find("--tint C              nested tint: red | green (red)\n"), std::string::npos) << help;
  d.inner.weight = -1;
  EXPECT_THROW(check_options(rows, d), Error);
}

TEST(OptionTable, ChecksNameTheFlag) {
  Demo d;
  EXPECT_NO_THROW(check_options(demo_options(), d));
  d.count = 0;
  try {
    check_options(demo_options(), d);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "--count must be >= 1");
  }
  d.count = 1;
  d.rate = 2;
  EXPECT_THROW(check_options(demo_options(), d), Error);
}

TEST(OptionTable, LiveRowsAreFoundByKey) {
  EXPECT_EQ(live_option_names(demo_options()), "colour");
  const auto* o = find_live_option(demo_options(), "colour");
  ASSERT_NE(o, nullptr);
  Demo d;
  o->live(d, 1, LiveContext{});
  EXPECT_EQ(d.colour, Colour::kRed);
  EXPECT_EQ(find_live_option(demo_options(), "count"), nullptr);
}

}  // namespace
