// Malformed and hostile inputs: one case per defect, each asserting the exact StatusCode and a
// substring of the message that names the problem. Cases marked "fuzz:" were found by
// fuzz/fuzz_cloud_reader and are kept as regressions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <ostream>
#include <string>
#include <vector>

#include "core/io/cloud_reader.h"

namespace affordance::core {
namespace {

// A PCD header with every entry overridable; defaults describe 2 points of x y z floats.
struct PcdHeaderText {
  std::string version = "0.7", fields = "x y z", size = "4 4 4", type = "F F F", count = "1 1 1",
              width = "2", height = "1", points = "2", data = "ascii";
  std::string Str() const {
    return "# .PCD v0.7\nVERSION " + version + "\nFIELDS " + fields + "\nSIZE " + size + "\nTYPE " +
           type + "\nCOUNT " + count + "\nWIDTH " + width + "\nHEIGHT " + height +
           "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + points + "\nDATA " + data + "\n";
  }
};

template <typename Edit>
std::string Pcd(Edit edit, const std::string& body) {
  PcdHeaderText h;
  edit(h);
  return h.Str() + body;
}
std::string Pcd(const std::string& body) {
  return Pcd([](PcdHeaderText&) {}, body);
}

std::string U32(std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); }
std::string Floats(std::initializer_list<float> values) {
  std::string out;
  for (float f : values) out.append(reinterpret_cast<const char*>(&f), 4);
  return out;
}
std::string Binary(const std::string& body) {
  return Pcd([](PcdHeaderText& h) { h.data = "binary"; }, body);
}
std::string Compressed(std::uint32_t compressed_size, std::uint32_t uncompressed_size,
                       const std::string& lzf) {
  return Pcd([](PcdHeaderText& h) { h.data = "binary_compressed"; },
             U32(compressed_size) + U32(uncompressed_size) + lzf);
}
// A literal-only LZF stream of the given bytes (runs of at most 32).
std::string LzfLiterals(const std::string& bytes) {
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 32) {
    const std::size_t n = std::min<std::size_t>(32, bytes.size() - i);
    out += static_cast<char>(n - 1);
    out += bytes.substr(i, n);
  }
  return out;
}

const char kPlyXyz[] =
    "element vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
std::string Ply(const std::string& format, const std::string& rest) {
  return "ply\nformat " + format + " 1.0\n" + rest;
}

enum class Reader { kCloud, kPcd, kPly };

struct MalformedCase {
  std::string name;
  std::string input;
  StatusCode code;
  std::string message;
  ReadLimits limits = {};
  Reader reader = Reader::kCloud;
};

ReadLimits Limits(std::size_t max_points, std::size_t max_bytes) {
  ReadLimits l;
  l.max_points = max_points;
  l.max_bytes = max_bytes;
  return l;
}

constexpr StatusCode kInvalid = StatusCode::kInvalidArgument;
constexpr StatusCode kExhausted = StatusCode::kResourceExhausted;

std::vector<MalformedCase> Cases() {
  const std::string ok_body = "1 2 3\n4 5 6\n";
  const std::string xyz2 = Floats({1, 2, 3, 4, 5, 6});
  std::vector<MalformedCase> c = {
      // --- PCD: framing
      {"empty_file", "", kInvalid, "PCD: empty input"},
      {"header_without_data_line", "VERSION 0.7\nFIELDS x y z\n", kInvalid,
       "header has no DATA line"},
      {"header_only_binary", Binary(""), kInvalid, "truncated binary data: need 24 bytes, have 0"},
      {"header_only_ascii", Pcd(""), kInvalid, "truncated ascii data"},
      {"unknown_keyword", Pcd([](auto& h) { h.version = "0.7\nCOLOR red"; }, ok_body), kInvalid,
       "unknown header keyword 'COLOR'"},
      {"random_text", "hello world\n", kInvalid, "unknown header keyword 'hello'"},
      {"unsupported_version", Pcd([](auto& h) { h.version = "0.9"; }, ok_body), kInvalid,
       "unsupported VERSION '0.9'"},
      {"duplicate_width", Pcd([](auto& h) { h.width = "2\nWIDTH 2"; }, ok_body), kInvalid,
       "duplicate WIDTH"},
      {"bad_viewpoint", Pcd([](auto& h) { h.height = "1\nVIEWPOINT 0 0 x 1 0 0 0"; }, ok_body),
       kInvalid, "VIEWPOINT value 'x' is not a number"},
      {"unknown_data", Pcd([](auto& h) { h.data = "binary_lzma"; }, ok_body), kInvalid,
       "unknown DATA encoding 'binary_lzma'"},
      // --- PCD: dimensions
      {"negative_width", Pcd([](auto& h) { h.width = "-5"; }, ok_body), kInvalid,
       "WIDTH '-5' is not a non-negative integer"},
      {"garbage_width", Pcd([](auto& h) { h.width = "2x"; }, ok_body), kInvalid,
       "WIDTH '2x' is not a non-negative integer"},
      {"width_above_uint32", Pcd([](auto& h) { h.width = "4294967296"; }, ok_body), kInvalid,
       "WIDTH (4294967296) exceeds 2^32-1"},
      {"huge_width",
       Pcd(
           [](auto& h) {
             h.width = "4000000000";
             h.points = "4000000000";
           },
           ok_body),
       kExhausted, "4000000000 points exceed the limit of 5000000"},
      {"huge_width_times_height",
       Pcd(
           [](auto& h) {
             h.width = "4294967295";
             h.height = "4294967295";
             h.points = "18446744065119617025";
           },
           ok_body),
       kExhausted, "points exceed the limit"},
      {"points_mismatch", Pcd([](auto& h) { h.points = "3"; }, ok_body), kInvalid,
       "WIDTH*HEIGHT (2*1 = 2) != POINTS (3)"},
      {"zero_height", Pcd([](auto& h) { h.height = "0"; }, ok_body), kInvalid,
       "HEIGHT must be at least 1"},
      {"max_points_limit", Pcd(ok_body), kExhausted, "2 points exceed the limit of 1",
       Limits(1, 1 << 20)},
      {"max_bytes_limit_input", Pcd(ok_body), kExhausted, "exceeds the limit of 64",
       Limits(100, 64)},
      // --- PCD: field table
      {"size_length_mismatch", Pcd([](auto& h) { h.size = "4 4"; }, ok_body), kInvalid,
       "SIZE has 2 entries but FIELDS has 3"},
      {"type_length_mismatch", Pcd([](auto& h) { h.type = "F F F F"; }, ok_body), kInvalid,
       "TYPE has 4 entries but FIELDS has 3"},
      {"count_length_mismatch", Pcd([](auto& h) { h.count = "1"; }, ok_body), kInvalid,
       "COUNT has 1 entries but FIELDS has 3"},
      {"zero_size_field", Pcd([](auto& h) { h.size = "4 0 4"; }, ok_body), kInvalid,
       "field 'y' has zero size"},
      {"unknown_field_type", Pcd([](auto& h) { h.type = "F Q F"; }, ok_body), kInvalid,
       "unknown field TYPE 'Q' of field 'y'"},
      {"float_of_size_2", Pcd([](auto& h) { h.size = "4 2 4"; }, ok_body), kInvalid,
       "unsupported SIZE 2 for TYPE F of field 'y'"},
      {"zero_count", Pcd([](auto& h) { h.count = "1 1 0"; }, ok_body), kInvalid,
       "COUNT 0 of field 'z' is out of range"},
      {"missing_x", Pcd([](auto& h) { h.fields = "a y z"; }, ok_body), kInvalid,
       "missing field 'x'"},
      {"missing_z", Pcd([](auto& h) { h.fields = "x y w"; }, ok_body), kInvalid,
       "missing field 'z'"},
      {"missing_fields_line", "VERSION 0.7\nSIZE 4\nTYPE F\nWIDTH 1\nDATA ascii\n1\n", kInvalid,
       "missing FIELDS"},
      {"integer_x", Pcd([](auto& h) { h.type = "U F F"; }, ok_body), kInvalid,
       "field 'x' must be F 4 or F 8 with COUNT 1"},
      {"duplicate_field", Pcd([](auto& h) { h.fields = "x y x"; }, ok_body), kInvalid,
       "duplicate field 'x'"},
      {"rgb_with_count_2",
       Pcd(
           [](auto& h) {
             h.fields = "x y z rgb";
             h.size = "4 4 4 4";
             h.type = "F F F F";
             h.count = "1 1 1 2";
           },
           "1 2 3 4 5\n1 2 3 4 5\n"),
       kInvalid, "field 'rgb' must have SIZE 4 and COUNT 1"},
      {"float_label",
       Pcd(
           [](auto& h) {
             h.fields = "x y z label";
             h.size = "4 4 4 4";
             h.type = "F F F F";
             h.count = "1 1 1 1";
           },
           "1 2 3 4\n1 2 3 4\n"),
       kInvalid, "field 'label' must be U or I"},
      // --- PCD: ascii body
      {"garbage_ascii_token", Pcd("1 2 3\n4 5 abc\n"), kInvalid,
       "ascii point 1: invalid value 'abc' for field 'z'"},
      {"trailing_junk_in_number", Pcd("1 2 3\n4 5.0x 6\n"), kInvalid,
       "invalid value '5.0x' for field 'y'"},
      {"plus_sign_number", Pcd("1 2 3\n+4 5 6\n"), kInvalid, "invalid value '+4' for field 'x'"},
      {"missing_ascii_column", Pcd("1 2 3\n4.5 5.5\n"), kInvalid,
       "ascii point 1 has 2 values, expected 3"},
      {"extra_ascii_column", Pcd("1 2 3 4\n4 5 6\n"), kInvalid,
       "ascii point 0 has 4 values, expected 3"},
      {"too_few_ascii_lines", Pcd("1 2 3\n\n\n\n\n\n"), kInvalid,
       "truncated ascii data: 1 of 2 points"},
      {"too_many_ascii_lines", Pcd("1 2 3\n4 5 6\n7 8 9\n"), kInvalid,
       "ascii data has more lines than POINTS (2)"},
      {"absurd_points_for_ascii_payload",
       Pcd(
           [](auto& h) {
             h.width = "1000000";
             h.points = "1000000";
           },
           ok_body),
       kInvalid, "truncated ascii data: 1000000 points need at least"},
      {"ascii_integer_out_of_range",
       Pcd(
           [](auto& h) {
             h.fields = "x y z _";
             h.size = "4 4 4 1";
             h.type = "F F F U";
             h.count = "1 1 1 1";
           },
           "1 2 3 255\n4 5 6 256\n"),
       kInvalid, "invalid value '256' for field '_'"},
      {"ascii_float_out_of_range", Pcd("1 2 3\n4 5 1e39\n"), kInvalid,
       "invalid value '1e39' for field 'z'"},
      // --- PCD: binary bodies
      {"truncated_binary", Binary(xyz2.substr(0, 20)), kInvalid,
       "truncated binary data: need 24 bytes, have 20"},
      {"truncated_compressed_sizes", Pcd([](auto& h) { h.data = "binary_compressed"; }, "abc"),
       kInvalid, "truncated binary_compressed data: 3 bytes"},
      {"truncated_compressed_payload", Compressed(100, 24, LzfLiterals(xyz2)), kInvalid,
       "truncated binary_compressed data: compressed_size 100 but only 25 bytes follow"},
      {"uncompressed_size_too_small", Compressed(25, 12, LzfLiterals(xyz2)), kInvalid,
       "uncompressed_size (12) != WIDTH*HEIGHT*point_step (24)"},
      {"uncompressed_size_too_large", Compressed(25, 48, LzfLiterals(xyz2)), kInvalid,
       "uncompressed_size (48) != WIDTH*HEIGHT*point_step (24)"},
      {"uncompressed_size_above_limit", Compressed(25, 0xffffffffu, LzfLiterals(xyz2)), kExhausted,
       "uncompressed_size (4294967295) exceeds the byte limit"},
      {"lzf_decodes_short", Compressed(4, 24, LzfLiterals("abc")), kInvalid,
       "decompressed to 3 bytes, expected 24"},
      {"lzf_overflows_output", Compressed(33, 24, LzfLiterals(std::string(32, 'a'))), kInvalid,
       "LZF: output exceeds the expected size"},
      {"lzf_reference_before_start", Compressed(2, 24, std::string("\x20\x00", 2)), kInvalid,
       "LZF: back-reference before the start"},
      {"zero_compressed_size", Compressed(0, 24, ""), kInvalid, "compressed_size is 0"},
      // 174 bytes declaring 5 M points: refused before the 60 MB buffer is allocated.
      {"compressed_bomb",
       Pcd(
           [](auto& h) {
             h.data = "binary_compressed";
             h.width = h.points = "5000000";
           },
           U32(1) + U32(60000000) + std::string(1, '\0')),
       kInvalid, "more than 88 times compressed_size (1), beyond what LZF can expand to"},
      // --- PLY
      {"ply_missing_magic",
       "format ascii 1.0\n",
       kInvalid,
       "PLY: missing 'ply' magic line",
       {},
       Reader::kPly},
      {"ply_unknown_format", Ply("binary_middle_endian", kPlyXyz), kInvalid,
       "PLY: unknown format 'binary_middle_endian'"},
      {"ply_unsupported_version", "ply\nformat ascii 2.0\n" + std::string(kPlyXyz), kInvalid,
       "unsupported version '2.0'"},
      {"ply_missing_format", "ply\n" + std::string(kPlyXyz) + "1 2 3\n4 5 6\n", kInvalid,
       "missing format line"},
      {"ply_no_end_header", Ply("ascii", "element vertex 2\nproperty float x\n"), kInvalid,
       "header has no end_header line"},
      {"ply_unknown_header_line", Ply("ascii", "elephant vertex 2\n"), kInvalid,
       "unknown header line 'elephant'"},
      {"ply_property_before_element", Ply("ascii", "property float x\nend_header\n"), kInvalid,
       "property before any element"},
      {"ply_unknown_property_type", Ply("ascii", "element vertex 1\nproperty int128 x\n"), kInvalid,
       "unknown property type 'int128'"},
      {"ply_float_list_count",
       Ply("ascii", "element face 1\nproperty list float int idx\nend_header\n"), kInvalid,
       "list count type 'float' is not an integer"},
      {"ply_no_vertex_element", Ply("ascii", "element face 0\nproperty float q\nend_header\n"),
       kInvalid, "no element 'vertex'"},
      {"ply_negative_count", Ply("ascii", "element vertex -1\n"), kInvalid,
       "element 'vertex' count '-1' is not a non-negative integer"},
      {"ply_huge_count",
       Ply("binary_little_endian",
           "element vertex 99999999999\nproperty float x\nproperty float y\nproperty float z\n"
           "end_header\n"),
       kExhausted, "99999999999 vertices exceed the limit"},
      {"ply_count_beyond_payload",
       Ply("binary_little_endian",
           "element vertex 1000\nproperty float x\nproperty float y\nproperty float z\n"
           "end_header\n" +
               xyz2),
       kInvalid, "truncated data: element 'vertex' count 1000 does not fit"},
      {"ply_missing_x", Ply("ascii", "element vertex 1\nproperty float y\nend_header\n"), kInvalid,
       "vertex has no property 'x'"},
      {"ply_integer_x",
       Ply("ascii",
           "element vertex 1\nproperty int x\nproperty float y\nproperty float z\nend_header\n"),
       kInvalid, "vertex property 'x' must be float or double"},
      {"ply_partial_colour",
       Ply("ascii",
           "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
           "property uchar red\nend_header\n1 2 3 4\n"),
       kInvalid, "vertex colour needs all of red, green and blue"},
      {"ply_float_colour",
       Ply("ascii",
           "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
           "property float red\nproperty uchar green\nproperty uchar blue\nend_header\n"
           "1 2 3 4 5 6\n"),
       kInvalid, "vertex property 'red' must be uchar"},
      {"ply_duplicate_property",
       Ply("ascii", "element vertex 1\nproperty float x\nproperty float x\n"), kInvalid,
       "duplicate property 'x'"},
      {"ply_truncated_list",
       Ply("binary_little_endian", std::string(kPlyXyz).substr(0, std::strlen(kPlyXyz) - 11) +
                                       "element face 1\nproperty list uchar int idx\nend_header\n" +
                                       xyz2 + "\x03" + "abcd"),
       kInvalid, "truncated list 'idx' in element 'face' 0"},
      {"ply_negative_list_length",
       Ply("binary_little_endian", std::string(kPlyXyz).substr(0, std::strlen(kPlyXyz) - 11) +
                                       "element face 1\nproperty list char int idx\nend_header\n" +
                                       xyz2 + "\xff"),
       kInvalid, "negative list length in element 'face' 0"},
      {"ply_ascii_garbage", Ply("ascii", std::string(kPlyXyz) + "1 2 3\n4 abc 6\n"), kInvalid,
       "invalid value 'abc' for property 'y' in element 'vertex' 1"},
      {"ply_ascii_missing_value", Ply("ascii", std::string(kPlyXyz) + "1 2 3\n4.5 5.5\n"), kInvalid,
       "missing values in element 'vertex' 1"},
      {"ply_ascii_extra_value", Ply("ascii", std::string(kPlyXyz) + "1 2 3 9\n4 5 6\n"), kInvalid,
       "element 'vertex' 0 has 4 values, expected 3"},
      {"ply_ascii_missing_line", Ply("ascii", std::string(kPlyXyz) + "1 2 3\n\n\n\n\n\n\n"),
       kInvalid, "truncated data: missing element 'vertex' 1"},
      {"ply_ascii_extra_line", Ply("ascii", std::string(kPlyXyz) + "1 2 3\n4 5 6\n7 8 9\n"),
       kInvalid, "more lines than its elements declare"},
      {"ply_ascii_bad_list_length",
       Ply("ascii", std::string(kPlyXyz).substr(0, std::strlen(kPlyXyz) - 11) +
                        "element face 1\nproperty list uchar int idx\nend_header\n1 2 3\n4 5 6\n"
                        "-1 7\n"),
       kInvalid, "invalid list length '-1' in element 'face' 0"},
      {"ply_input_above_byte_limit", Ply("ascii", std::string(kPlyXyz) + "1 2 3\n4 5 6\n"),
       kExhausted, "PLY: input of", Limits(100, 32)},
  };
  return c;
}

void PrintTo(const MalformedCase& c, std::ostream* os) { *os << c.name; }

class MalformedInput : public ::testing::TestWithParam<MalformedCase> {};

TEST_P(MalformedInput, IsRejectedWithANamedReason) {
  const MalformedCase& c = GetParam();
  StatusOr<Cloud> result = c.reader == Reader::kPly   ? ReadPly(c.input, c.limits)
                           : c.reader == Reader::kPcd ? ReadPcd(c.input, c.limits)
                                                      : ReadCloud(c.input, c.limits);
  ASSERT_FALSE(result.ok()) << "accepted: " << c.name;
  EXPECT_EQ(result.status().code(), c.code) << result.status().ToString();
  EXPECT_NE(result.status().message().find(c.message), std::string::npos)
      << "message: " << result.status().message() << "\nexpected to contain: " << c.message;
}

INSTANTIATE_TEST_SUITE_P(Corpus, MalformedInput, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<MalformedCase>& info) {
                           return info.param.name;
                         });

// The well-formed twins of the cases above are accepted, so the rejections are specific.
TEST(MalformedInputControl, WellFormedTwinsAreAccepted) {
  const std::string xyz2 = Floats({1, 2, 3, 4, 5, 6});
  const std::string ok[] = {
      Pcd("1 2 3\n4 5 6\n"),
      Pcd("1 2 3\r\n\r\n4 5 6\r\n\r\n"),
      Binary(xyz2),
      Compressed(25, 24, LzfLiterals(Floats({1, 4, 2, 5, 3, 6}))),  // column-wise
      Ply("ascii", std::string(kPlyXyz) + "1 2 3\n4 5 6\n"),
      Ply("binary_little_endian", std::string(kPlyXyz) + xyz2),
  };
  for (const std::string& input : ok) {
    StatusOr<Cloud> cloud = ReadCloud(input);
    ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
    ASSERT_EQ(cloud->size(), 2u);
    EXPECT_EQ(cloud->points[1], Point(4, 5, 6));
  }
}

}  // namespace
}  // namespace affordance::core
