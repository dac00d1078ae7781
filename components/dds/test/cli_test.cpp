// The nodes' numeric options read as typed (quell/cli.hpp): decimal digits within the type's
// range, so that no octal, hex or saturated value runs in place of the one typed.
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "command_line.hpp"
#include "quell/node.hpp"

namespace quell {
namespace {

// The error CLI11 raises for these node arguments, or "" when they parse.
std::string parse(NodeOptions& options, std::vector<std::string> args) {
  CLI::App app;
  add_node_options(app, options);
  return test::parse_command_line(app, std::move(args));
}

TEST(NodeOptions, NumbersAreDecimalAsTyped) {
  NodeOptions o;
  EXPECT_EQ(parse(o, {"--domain", "010", "--robot", "007", "--stall-timeout-ms", "01500"}), "");
  EXPECT_EQ(o.domain, 10u) << "not octal 8";
  EXPECT_EQ(o.robot, 7u);
  EXPECT_EQ(o.stall_timeout_ms, 1500);
}

TEST(NodeOptions, WhatIsNoDecimalNumberInRangeIsRefusedByName) {
  NodeOptions o;
  EXPECT_EQ(parse(o, {"--stall-timeout-ms", "0x400"}), "--stall-timeout-ms: '0x400' is not a decimal integer");
  EXPECT_EQ(parse(o, {"--robot", "-1"}), "--robot: '-1' must not be negative");
  EXPECT_EQ(parse(o, {"--robot", "0x10"}), "--robot: '0x10' is not a decimal integer") << "CLI11 alone reads 16";
  EXPECT_EQ(parse(o, {"--domain", "+5"}), "--domain: '+5' is not a decimal integer");
  EXPECT_EQ(parse(o, {"--domain", "-0"}), "--domain: '-0' must not be negative");
  EXPECT_EQ(parse(o, {"--robot", "4294967296"}), "--robot: '4294967296' is out of range");
  EXPECT_EQ(parse(o, {"--domain", " 1"}), "--domain: ' 1' is not a decimal integer");
  EXPECT_NE(parse(o, {"--domain", "231"}), "") << "and the range check still applies";
  EXPECT_EQ(o.robot, 0u) << "nothing refused was taken";
}

}  // namespace
}  // namespace quell
