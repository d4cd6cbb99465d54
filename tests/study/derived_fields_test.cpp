// Derived fields: the paper's damping rule and the errors a spec can make.
#include <gtest/gtest.h>

#include "study/derived_fields.hpp"

namespace vivfarm::study {
namespace {

DerivedField rule(const std::string& expr) {
  DerivedField f;
  f.target = "line_type.bungee1.BA";
  f.expr = expr;
  f.loc = {"p1.toml", 40};
  return f;
}

TEST(DerivedFields, PaperDampingRuleHasItsFloorAndItsSlope) {
  // Paper section 4.2: c_j = max(EA_j / 1e6, 300) N s.
  auto eval = DerivedEvaluator::compile({rule("max(EA1/1e6, 300)")}, {"M1", "EA1"});
  ASSERT_TRUE(eval.ok()) << eval.error().message;
  auto at = [&](double ea) { return (*eval->evaluate({{"M1", 4.0}, {"EA1", ea}}))[0]; };
  EXPECT_EQ(at(1e6), 300.0);      // 1e6 / 1e6 = 1 < 300: the floor
  EXPECT_EQ(at(1e9), 1000.0);     // 1e9 / 1e6 = 1000 > 300
  EXPECT_EQ(at(3e8), 300.0);      // exactly at the knee
  EXPECT_EQ(at(3.81e9), 3810.0);  // paper Table 1, BNES 2: d = 3.81e3 for EA = 3.81e9
}

TEST(DerivedFields, SeveralFieldsEvaluateInOrder) {
  auto eval = DerivedEvaluator::compile({rule("max(EA1/1e6, 300)"), rule("2*M1 + EA1*0"), rule("M1^2")},
                                        {"M1", "EA1"});
  ASSERT_TRUE(eval.ok()) << eval.error().message;
  auto values = eval->evaluate({{"M1", 3.0}, {"EA1", 2e9}});
  ASSERT_TRUE(values.ok());
  EXPECT_EQ(*values, (std::vector<double>{2000.0, 6.0, 9.0}));
}

TEST(DerivedFields, UnknownNameIsASpecErrorWithItsLine) {
  auto eval = DerivedEvaluator::compile({rule("max(EA4/1e6, 300)")}, {"EA1"});
  ASSERT_FALSE(eval.ok());
  EXPECT_NE(eval.error().message.find("p1.toml:40"), std::string::npos) << eval.error().message;
  EXPECT_NE(eval.error().message.find("EA4"), std::string::npos) << eval.error().message;
}

TEST(DerivedFields, AnExpressionIsOneValueNeitherAnAssignmentNorAList) {
  // muParser evaluates "EA1=5" by setting EA1 (the fields after it then saw 5, not the
  // design's EA1) and "1,2" as a list whose last value it returns.
  for (const std::string expr : {"EA1=5", "EA1 += 1", "1,2"}) {
    auto eval = DerivedEvaluator::compile({rule(expr), rule("EA1")}, {"EA1"});
    ASSERT_FALSE(eval.ok()) << expr;
    EXPECT_NE(eval.error().message.find("p1.toml:40"), std::string::npos) << eval.error().message;
  }
  // Comparisons are expressions of one value.
  auto eval =
      DerivedEvaluator::compile({rule("(EA1 >= 1e8) * 2 + (EA1 == 5) + (EA1 != 5) + (EA1 <= 0)")}, {"EA1"});
  ASSERT_TRUE(eval.ok()) << eval.error().message;
  EXPECT_EQ((*eval->evaluate({{"EA1", 1e9}}))[0], 3.0);
}

TEST(DerivedFields, SyntaxErrorIsASpecError) {
  auto eval = DerivedEvaluator::compile({rule("max(EA1/1e6, ")}, {"EA1"});
  ASSERT_FALSE(eval.ok());
  EXPECT_NE(eval.error().message.find("bungee1.BA"), std::string::npos) << eval.error().message;
}

TEST(DerivedFields, NonFiniteResultIsRefusedNamingTheDesign) {
  auto eval = DerivedEvaluator::compile({rule("1/(EA1-1e6)")}, {"EA1"});
  ASSERT_TRUE(eval.ok());
  auto values = eval->evaluate({{"EA1", 1e6}});
  ASSERT_FALSE(values.ok());
  EXPECT_NE(values.error().message.find("EA1 = 1000000"), std::string::npos) << values.error().message;
}

}  // namespace
}  // namespace vivfarm::study
