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
  EXPECT_EQ(table_text(OutputFormat::json_doc, t, json{{"a", 1}}), "{\n \"a\": 1\n}\n");
  EXPECT_THROW(table_text(OutputFormat::h5md, t, json{}), InternalError);
}

TEST(Table, OneFormatRuleForEveryTool) {
  const auto tables = {OutputFormat::csv, OutputFormat::json_doc};
  const auto particles = {OutputFormat::h5md, OutputFormat::xyz};
  const auto all = {OutputFormat::csv, OutputFormat::json_doc, OutputFormat::h5md, OutputFormat::xyz};
  EXPECT_EQ(choose_output_format("auto", "x.json", all, OutputFormat::csv), OutputFormat::json_doc);
  EXPECT_EQ(choose_output_format("auto", "x.h5md", all, OutputFormat::csv), OutputFormat::h5md);
  EXPECT_EQ(choose_output_format("auto", "x.extxyz", all, OutputFormat::csv), OutputFormat::xyz);
  EXPECT_EQ(choose_output_format("auto", "-", all, OutputFormat::csv), OutputFormat::csv);
  // A name that says a format the tool cannot write is refused (issue 30: a CSV table went
  // into g.h5 without a word); a name that says none gets the tool's default.
  EXPECT_THROW(choose_output_format("auto", "x.json", particles, OutputFormat::h5md), UsageError);
  EXPECT_THROW(choose_output_format("auto", "g.h5", tables, OutputFormat::csv), UsageError);
  EXPECT_EQ(choose_output_format("auto", "x.out", particles, OutputFormat::h5md), OutputFormat::h5md);
  EXPECT_EQ(choose_output_format("auto", "x.xyz", particles, OutputFormat::h5md), OutputFormat::xyz);
  // --format given: the user's word, whatever the name.
  EXPECT_EQ(choose_output_format("csv", "g.h5", tables, OutputFormat::csv), OutputFormat::csv);
  EXPECT_EQ(choose_output_format("h5", "x", particles, OutputFormat::h5md), OutputFormat::h5md);
  EXPECT_EQ(choose_output_format("extxyz", "x", particles, OutputFormat::h5md), OutputFormat::xyz);
  EXPECT_EQ(choose_output_format("json", "x.csv", tables, OutputFormat::csv), OutputFormat::json_doc);
  try {
    choose_output_format("h5md", "x", tables, OutputFormat::csv);
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "--format must be csv, json, or auto, not 'h5md'");
  }
}
