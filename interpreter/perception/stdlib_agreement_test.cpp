// The standard models agree with stdlib/predicates.txt, which `spbd check` reads: the
// same predicates, arguments, kinds and achieving commands.
#include <gtest/gtest.h>

#include "perception/signature.h"
#include "spbd/perception/perception.h"
#include "spbd/program/catalog.h"

namespace spbd::perception {
namespace {

TEST(StandardModels, MatchTheDeclaredPredicates) {
  auto created = Perception::create();
  ASSERT_TRUE(created.perception) << created.errors.at(0).text();
  const Perception& p = *created.perception;
  const auto& declared = program::Catalog::standard().all();
  ASSERT_EQ(p.models().size(), declared.size());
  for (const program::PredicateSignature& d : declared) {
    const ModelInfo* m = p.find(d.name);
    ASSERT_TRUE(m) << "no model of " << d.name;
    std::string error;
    auto sig = parse_signature(m->signature, error);
    ASSERT_TRUE(sig) << error;
    ASSERT_EQ(sig->kinds.size(), d.args.size()) << d.name;
    for (size_t k = 0; k < d.args.size(); ++k) {
      EXPECT_EQ(sig->arg_names[k], d.args[k].name) << d.name;
      EXPECT_EQ(kind_name(sig->kinds[k]), program::arg_kind_name(d.args[k].kind)) << d.name;
    }
    EXPECT_EQ(m->achieve.value_or(""), d.achieve) << d.name;
    EXPECT_EQ(m->file, "stdlib/models/" + d.name + ".lua");
  }
}

TEST(StandardModels, TheirCatalogTextReadsAsPredicatesTxt) {
  auto created = Perception::create();
  ASSERT_TRUE(created.perception);
  std::vector<syntax::Diagnostic> ds;
  program::Catalog c = program::Catalog::parse(created.perception->catalog_text(), ds);
  EXPECT_TRUE(ds.empty());
  EXPECT_EQ(c.all().size(), program::Catalog::standard().all().size());
  EXPECT_EQ(c.find("at")->achieve, "goto");
}

}  // namespace
}  // namespace spbd::perception
