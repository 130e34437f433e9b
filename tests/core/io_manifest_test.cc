// The one manifest reader (core/io/manifest.h) and the CSV and label rules under it: each rule
// against the entries it must give, each bad input against its error and line number.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/io/csv_table.h"
#include "core/io/manifest.h"
#include "core/learning/label_rule.h"

namespace affordance::core {
namespace {

using Labels = std::vector<std::string>;

std::vector<ManifestEntry> Parse(const std::string& text, const std::string& folder = "/data") {
  auto entries = ParseManifest(text, folder, "m.csv");
  EXPECT_TRUE(entries.ok()) << entries.status().ToString();
  return entries.ok() ? *entries : std::vector<ManifestEntry>{};
}

// The error of a manifest that must be refused.
Status Refusal(const std::string& text) {
  auto entries = ParseManifest(text, "/data", "m.csv");
  EXPECT_FALSE(entries.ok()) << "accepted: " << text;
  return entries.ok() ? Status::Ok() : entries.status();
}

TEST(Manifest, HeaderColumnsInAnyOrderAndCaseWithAliases) {
  const auto entries = Parse("Label,frame,PATH\nbox,f0,a.pcd\n");
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].file, "/data/a.pcd");
  EXPECT_EQ(entries[0].labels, Labels{"box"});
  EXPECT_EQ(entries[0].line, 2);
  EXPECT_EQ(Parse("file,affordances\nb.pcd,grab_pull\n")[0].labels, Labels{"grab_pull"});
}

TEST(Manifest, WithoutAHeaderTheFirstLineIsAnEntry) {
  const auto entries = Parse("a.pcd,box\nb.pcd,cylinder\n");
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[0].file, "/data/a.pcd");
  EXPECT_EQ(entries[0].line, 1);
  EXPECT_EQ(entries[1].labels, Labels{"cylinder"});
}

TEST(Manifest, CommentsBlankLinesAndLineNumbers) {
  const auto entries = Parse("# taught first\nfile,label\n\n  # a note\na.pcd,box\r\n");
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].line, 5);
  EXPECT_EQ(entries[0].file, "/data/a.pcd");
}

TEST(Manifest, QuotedFieldsKeepCommasQuotesAndSpaces) {
  const auto entries = Parse("file,label\n\"my, \"\"odd\"\" cloud.pcd\" , \"box;rigid\"\n");
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].file, "/data/my, \"odd\" cloud.pcd");
  EXPECT_EQ(entries[0].labels, (Labels{"box", "rigid"}));
}

TEST(Manifest, RelativePathsResolveAgainstTheFolderAbsoluteOnesStay) {
  const auto entries = Parse("file,label\nobjects/../a.pcd,box\n/abs/b.pcd,box\n", "/data/learn");
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[0].file, "/data/learn/a.pcd");
  EXPECT_EQ(entries[1].file, "/abs/b.pcd");
  EXPECT_EQ(Parse("file,label\na.pcd,box\n", "")[0].file, "a.pcd");
}

TEST(Manifest, LabelListsAreSortedUniqueAndUnlabelledRowsSkipped) {
  const auto entries = Parse("file,label\na.pcd, rigid ;box;rigid\nb.pcd,\nc.pcd,  \nd.pcd,x:1\n");
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[0].labels, (Labels{"box", "rigid"}));
  EXPECT_EQ(entries[1].file, "/data/d.pcd");
  EXPECT_EQ(entries[1].labels, Labels{"x:1"});
}

TEST(Manifest, BadRowsAreRefusedNamingTheLine) {
  struct Case {
    const char* text;
    const char* message;
  };
  for (const Case& c : {
           Case{"file,label\na.pcd,box\nb.pcd\n", "m.csv line 3: expected file,label"},
           Case{"file,label\n,box\n", "m.csv line 2: no file"},
           Case{"file,label\na.pcd,box\nb.pcd,big box\n", "m.csv line 3: label 'big box'"},
           Case{"file,label\nc.pcd, ;\n", "m.csv line 2: no label"},
           Case{"file,frame\na.pcd,f0\n", "m.csv line 1: the header names no label column"},
           Case{"file,label\n\"a.pcd,box\n", "m.csv line 2: unterminated quote"},
           Case{"file,label\na.pcd,\n", "m.csv: no entries"},
           Case{"# only a comment\n", "m.csv is empty"},
       }) {
    const Status st = Refusal(c.text);
    EXPECT_EQ(st.code(), StatusCode::kInvalidArgument) << c.text;
    EXPECT_EQ(st.message().rfind(c.message, 0), 0u) << st.message();
  }
}

TEST(Manifest, FilesResolveAgainstTheManifestsFolder) {
  const std::string sample = std::string(TEST_DATA_DIR) + "/osd_sample/manifest.csv";
  auto entries = ReadManifest(sample);
  ASSERT_TRUE(entries.ok()) << entries.status().ToString();
  ASSERT_FALSE(entries->empty());
  for (const ManifestEntry& e : *entries) {
    EXPECT_EQ(std::filesystem::path(e.file).parent_path(),
              std::filesystem::path(sample).parent_path());
    EXPECT_TRUE(std::filesystem::is_regular_file(e.file)) << e.file;
  }
}

TEST(Manifest, UnreadableOrADirectoryIsAnError) {
  EXPECT_EQ(ReadManifest("/nonexistent/m.csv").status().code(), StatusCode::kNotFound);
  const Status dir = ReadManifest(TEST_DATA_DIR).status();
  EXPECT_EQ(dir.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(dir.message().find("is a directory"), std::string::npos) << dir.message();
}

TEST(CsvTable, ColumnsRowsAndLines) {
  auto table = ParseCsvTable("file,group\n\n\"a b\",x\nc,\n", "t.csv");
  ASSERT_TRUE(table.ok()) << table.status().ToString();
  EXPECT_EQ(table->header.line, 1);
  EXPECT_EQ(table->Column({"GROUP"}), 1);
  EXPECT_EQ(table->Column({"label"}), -1);
  ASSERT_EQ(table->rows.size(), 2u);
  EXPECT_EQ(table->rows[0].line, 3);
  EXPECT_EQ(table->rows[0].fields, (std::vector<std::string>{"a b", "x"}));
  EXPECT_EQ(table->rows[1].fields, (std::vector<std::string>{"c", ""}));
  EXPECT_EQ(table->Error(4, "bad").message(), "t.csv line 4: bad");
}

TEST(LabelRule, TheDaemonsSyntax) {
  for (const char* ok : {"box", "grab_pull", "A-1.b:c"})
    EXPECT_TRUE(CheckLabelSyntax(ok).ok()) << ok;
  for (const char* bad : {"", "big box", "caf\xc3\xa9", "a;b", "a\nb"}) {
    EXPECT_EQ(CheckLabelSyntax(bad).code(), StatusCode::kInvalidArgument) << bad;
  }
  EXPECT_EQ(*ParseLabelList(" b ;a;b"), (Labels{"a", "b"}));
  EXPECT_TRUE(ParseLabelList(" \t")->empty());
  EXPECT_FALSE(ParseLabelList(";;").ok());
}

}  // namespace
}  // namespace affordance::core
