// The one table writer and the one output-format rule of the tools (lib/table).
#include <gtest/gtest.h>

#include "errors.hpp"
#include "table.hpp"

using namespace sj;
using json = nlohmann::json;

TEST(Table, CsvHasCommentsHeaderAndRoundTripNumbers) {
  Table t({"kind", "n", "x"});
  t.comment("cmd line").comment("two\nlines");
  t.row({"linear", 1000000L, 0.1}).row({"log", 3, 1.0 / 3});
  EXPECT_EQ(t.csv(), "# cmd line\n# two\n# lines\nkind,n,x\nlinear,1000000,0.1\nlog,3,0.3333333333333333\n");
  EXPECT_THROW(t.row({1.0}), InternalError);
  EXPECT_EQ(table_text(Format::json_doc, t, json{{"a", 1}}), "{\n \"a\": 1\n}\n");
  EXPECT_THROW(table_text(Format::h5md, t, json{}), InternalError);
}

TEST(Table, OneFormatRuleForEveryTool) {
  const auto tables = {Format::csv, Format::json_doc};
  const auto particles = {Format::h5md, Format::extxyz};
  const auto all = {Format::csv, Format::json_doc, Format::h5md, Format::extxyz};
  EXPECT_EQ(choose_output_format("auto", "x.json", all, Format::csv), Format::json_doc);
  EXPECT_EQ(choose_output_format("auto", "x.h5md", all, Format::csv), Format::h5md);
  EXPECT_EQ(choose_output_format("auto", "x.extxyz", all, Format::csv), Format::extxyz);
  EXPECT_EQ(choose_output_format("auto", "-", all, Format::csv), Format::csv);
  // A name that says a format the tool cannot write is refused (issue 30: a CSV table went
  // into g.h5 without a word); a name that says none gets the tool's default.
  EXPECT_THROW(choose_output_format("auto", "x.json", particles, Format::h5md), UsageError);
  EXPECT_THROW(choose_output_format("auto", "g.h5", tables, Format::csv), UsageError);
  EXPECT_EQ(choose_output_format("auto", "x.out", particles, Format::h5md), Format::h5md);
  EXPECT_EQ(choose_output_format("auto", "x.xyz", particles, Format::h5md), Format::extxyz);
  // --format given: the user's word, whatever the name.
  EXPECT_EQ(choose_output_format("csv", "g.h5", tables, Format::csv), Format::csv);
  EXPECT_EQ(choose_output_format("h5", "x", particles, Format::h5md), Format::h5md);
  EXPECT_EQ(choose_output_format("extxyz", "x", particles, Format::h5md), Format::extxyz);
  EXPECT_EQ(choose_output_format("json", "x.csv", tables, Format::csv), Format::json_doc);
  try {
    choose_output_format("h5md", "x", tables, Format::csv);
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "--format must be csv, json, or auto, not 'h5md'");
  }
}
