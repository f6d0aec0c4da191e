// Unit tests of the predicate catalog and its declaration format.
#include "spbd/program/catalog.h"

#include <gtest/gtest.h>

namespace spbd::program {
namespace {

TEST(Catalog, TheEmbeddedStandardLibraryReadsCleanly) {
  std::vector<syntax::Diagnostic> ds;
  Catalog c = Catalog::parse(standard_predicates_text(), ds);
  for (const auto& d : ds) ADD_FAILURE() << d.begin << ": " << d.message;
  EXPECT_EQ(c.all().size(), Catalog::standard().all().size());
}

TEST(Catalog, HoldsThePapersPredicates) {
  const Catalog& c = Catalog::standard();
  for (const char* name : {"at", "orientation", "movedBy", "turnedBy", "objectSpotted", "adjacent", "near",
                           "clear", "obstacle"})
    EXPECT_NE(c.find(name), nullptr) << name;
  const PredicateSignature* at = c.find("at");
  ASSERT_NE(at, nullptr);
  ASSERT_EQ(at->args.size(), 2u);
  EXPECT_EQ(at->args[0].kind, ArgKind::Coordinate);
  EXPECT_EQ(at->achieve, "goto");
  EXPECT_EQ(c.find("turnedBy")->achieve, "turn_by");
  EXPECT_EQ(c.find("clear")->achieve, "");
  EXPECT_EQ(c.find("obstacle")->args[1].kind, ArgKind::Band);
}

TEST(Catalog, ReadsADeclarationWithItsSummary) {
  std::vector<syntax::Diagnostic> ds;
  Catalog c = Catalog::parse("# mine\nholding(what: object) -- the gripper holds it\n", ds);
  EXPECT_TRUE(ds.empty());
  ASSERT_NE(c.find("holding"), nullptr);
  EXPECT_EQ(c.find("holding")->summary, "the gripper holds it");
  EXPECT_EQ(c.find("holding")->line, 2u);
}

TEST(Catalog, ReportsMistakesWithTheirPlace) {
  std::vector<syntax::Diagnostic> ds;
  Catalog c = Catalog::parse("good(a: angle)\nbad(a: colour)\nworse a\ngood(b: band)\n", ds);
  ASSERT_EQ(ds.size(), 3u);
  EXPECT_EQ(ds[0].begin, 22u);  // at 'colour'
  EXPECT_NE(ds[0].message.find("unknown kind"), std::string::npos);
  EXPECT_NE(ds[1].message.find("expected '('"), std::string::npos);
  EXPECT_NE(ds[2].message.find("declared twice"), std::string::npos);
  EXPECT_EQ(c.find("good")->args[0].kind, ArgKind::Band);  // the later one wins
}

}  // namespace
}  // namespace spbd::program
