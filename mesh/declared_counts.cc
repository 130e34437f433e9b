#include "mesh/declared_counts.h"

#include <cctype>
#include <cstdint>
#include <limits>

#include "core/io/ply_header.h"

namespace affordance::mesh {
namespace {

bool StartsWithNoCase(const std::string& bytes, const std::string& prefix) {
  if (bytes.size() < prefix.size()) return false;
  for (std::size_t i = 0; i < prefix.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(bytes[i])) != prefix[i]) return false;
  return true;
}

// A cursor over an OFF file that moves the way assimp's OFF reader does.
class OffCursor {
 public:
  explicit OffCursor(const std::string& bytes) : bytes_(bytes) {}

  // Skips blanks, line ends (NUL and form feed count as line ends) and '#' comment lines.
  void NextToken() {
    SkipBlanks();
    while (pos_ < bytes_.size() && (bytes_[pos_] == '#' || IsLineEnd(bytes_[pos_]))) {
      while (pos_ < bytes_.size() && bytes_[pos_] != '\n' && bytes_[pos_] != '\r') ++pos_;
      SkipBlanks();
    }
  }

  bool Consume(const char* literal) {
    const std::string text(literal);
    if (bytes_.compare(pos_, text.size(), text) != 0) return false;
    pos_ += text.size();
    return true;
  }

  bool AtDigit() const {
    return pos_ < bytes_.size() && std::isdigit(static_cast<unsigned char>(bytes_[pos_]));
  }

  // The decimal digits at the cursor, saturating instead of wrapping; 0 when there are none.
  std::uint64_t Unsigned() {
    std::uint64_t value = 0;
    for (; AtDigit(); ++pos_) {
      const std::uint64_t digit = static_cast<std::uint64_t>(bytes_[pos_] - '0');
      value = value > (std::numeric_limits<std::uint64_t>::max() - digit) / 10
                  ? std::numeric_limits<std::uint64_t>::max()
                  : value * 10 + digit;
    }
    return value;
  }

  std::size_t remaining() const { return bytes_.size() - pos_; }

 private:
  static bool IsLineEnd(char c) { return c == '\n' || c == '\r' || c == '\0' || c == '\f'; }
  void SkipBlanks() {
    while (pos_ < bytes_.size() &&
           (bytes_[pos_] == ' ' || bytes_[pos_] == '\t' || IsLineEnd(bytes_[pos_])))
      ++pos_;
  }

  const std::string& bytes_;
  std::size_t pos_ = 0;
};

// "[ST][C][N][4][n]OFF [dimension] vertices faces edges"; the magic is optional in a .off file.
core::Status CheckOffCounts(const std::string& bytes, bool off_extension,
                            const MeshLoadOptions& options) {
  OffCursor cursor(bytes);
  cursor.NextToken();
  cursor.Consume("ST");
  cursor.Consume("C");
  cursor.Consume("N");
  cursor.Consume("4");
  const bool has_dimension = cursor.Consume("n");
  if (!cursor.Consume("OFF") && !off_extension) return core::Status::Ok();  // not OFF at all
  cursor.NextToken();
  if (has_dimension) {
    cursor.Unsigned();
    cursor.NextToken();
  }
  if (!cursor.AtDigit()) return core::InvalidArgument("OFF header has no vertex and face counts");
  const std::uint64_t vertices = cursor.Unsigned();
  cursor.NextToken();
  const std::uint64_t faces = cursor.Unsigned();
  if (vertices > options.limits.max_vertices || faces > options.limits.max_triangles)
    return core::ResourceExhausted("OFF declares " + std::to_string(vertices) + " vertices and " +
                                   std::to_string(faces) + " faces, more than the limits of " +
                                   std::to_string(options.limits.max_vertices) + " and " +
                                   std::to_string(options.limits.max_triangles));
  // Every vertex and every face takes a line of at least two bytes ("0\n").
  if (vertices + faces > cursor.remaining() / 2)
    return core::InvalidArgument("OFF declares " + std::to_string(vertices) + " vertices and " +
                                 std::to_string(faces) + " faces, more than its " +
                                 std::to_string(bytes.size()) + " bytes can hold");
  return core::Status::Ok();
}

}  // namespace

core::Status CheckDeclaredCounts(const std::string& bytes, const std::string& extension,
                                 const MeshLoadOptions& options) {
  if (extension == ".ply" || StartsWithNoCase(bytes, "ply")) {
    core::ReadLimits limits;
    limits.max_points = options.limits.max_vertices;
    limits.max_bytes = options.max_file_bytes;
    auto header = core::io::ParsePlyHeader(bytes, limits);
    return header.ok() ? core::Status::Ok() : header.status();
  }
  return CheckOffCounts(bytes, extension == ".off", options);
}

}  // namespace affordance::mesh
