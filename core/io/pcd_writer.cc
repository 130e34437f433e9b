// WritePcd: fields x y z (F 4) [rgb (F 4, float-packed as PCL writes it)] [label (U 4)].
// rgb/label are written only when they have one entry per point; a cloud whose width*height does
// not match its size is written unorganized (WIDTH = size, HEIGHT = 1). WritePcdFile rejects such
// inconsistent clouds instead, and writes through a temporary file renamed into place.
#include "core/io/pcd_writer.h"

#include <charconv>
#include <cstdio>
#include <cstring>

#include "core/io/lzf.h"

namespace affordance::core {
namespace {

struct Layout {
  bool rgb = false;
  bool label = false;
  std::uint32_t width = 0, height = 1;
  std::size_t point_step() const { return 12 + (rgb ? 4 : 0) + (label ? 4 : 0); }
};

bool Consistent(const Cloud& c) {
  return static_cast<std::uint64_t>(c.width) * c.height == c.points.size();
}

Layout LayoutOf(const Cloud& c) {
  Layout l;
  l.rgb = !c.rgb.empty() && c.rgb.size() == c.points.size();
  l.label = !c.label.empty() && c.label.size() == c.points.size();
  if (Consistent(c) && c.height >= 1) {
    l.width = c.width;
    l.height = c.height;
  } else {
    l.width = static_cast<std::uint32_t>(c.points.size());
  }
  return l;
}

std::string Header(const Layout& l, std::size_t points, const char* data) {
  std::string fields = "x y z", size = "4 4 4", type = "F F F", count = "1 1 1";
  if (l.rgb) fields += " rgb", size += " 4", type += " F", count += " 1";
  if (l.label) fields += " label", size += " 4", type += " U", count += " 1";
  return "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS " + fields + "\nSIZE " +
         size + "\nTYPE " + type + "\nCOUNT " + count + "\nWIDTH " + std::to_string(l.width) +
         "\nHEIGHT " + std::to_string(l.height) + "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
         std::to_string(points) + "\nDATA " + data + "\n";
}

// Shortest text that reads back to the same float (std::to_chars); "nan" for NaN.
void AppendFloat(float v, std::string* out) {
  char buf[32];
  const auto result = std::to_chars(buf, buf + sizeof buf, v);
  out->append(buf, result.ptr);
}

void AppendUint(std::uint32_t v, std::string* out) {
  char buf[16];
  const auto result = std::to_chars(buf, buf + sizeof buf, v);
  out->append(buf, result.ptr);
}

std::string Ascii(const Cloud& c, const Layout& l) {
  std::string out;
  out.reserve(c.size() * 32);
  for (std::size_t i = 0; i < c.size(); ++i) {
    for (int axis = 0; axis < 3; ++axis) {
      if (axis) out += ' ';
      AppendFloat(c.points[i][axis], &out);
    }
    // PCL's convention: a float-packed rgb is printed as the uint32 of its bits.
    if (l.rgb) out += ' ', AppendUint(c.rgb[i], &out);
    if (l.label) out += ' ', AppendUint(c.label[i], &out);
    out += '\n';
  }
  return out;
}

void Put(std::string* out, std::size_t at, const void* src, std::size_t n) {
  std::memcpy(out->data() + at, src, n);
}

// Row-wise (binary) when columns is false, else column-wise as binary_compressed expects.
std::string Packed(const Cloud& c, const Layout& l, bool columns) {
  const std::size_t n = c.size();
  std::string out(n * l.point_step(), '\0');
  const std::size_t rgb_offset = 12, label_offset = 12 + (l.rgb ? 4 : 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (int axis = 0; axis < 3; ++axis) {
      const float v = c.points[i][axis];
      Put(&out, columns ? (axis * 4) * n + i * 4 : i * l.point_step() + axis * 4, &v, 4);
    }
    if (l.rgb)
      Put(&out, columns ? rgb_offset * n + i * 4 : i * l.point_step() + rgb_offset, &c.rgb[i], 4);
    if (l.label)
      Put(&out, columns ? label_offset * n + i * 4 : i * l.point_step() + label_offset, &c.label[i],
          4);
  }
  return out;
}

}  // namespace

std::string WritePcd(const Cloud& cloud, PcdEncoding encoding) {
  const Layout l = LayoutOf(cloud);
  switch (encoding) {
    case PcdEncoding::kAscii:
      return Header(l, cloud.size(), "ascii") + Ascii(cloud, l);
    case PcdEncoding::kBinary:
      return Header(l, cloud.size(), "binary") + Packed(cloud, l, false);
    case PcdEncoding::kBinaryCompressed: {
      const std::string columns = Packed(cloud, l, true);
      const std::string compressed = io::LzfCompress(columns);
      const auto sizes = {static_cast<std::uint32_t>(compressed.size()),
                          static_cast<std::uint32_t>(columns.size())};
      std::string out = Header(l, cloud.size(), "binary_compressed");
      for (std::uint32_t s : sizes) out.append(reinterpret_cast<const char*>(&s), 4);
      return out + compressed;
    }
  }
  return {};
}

Status WritePcdFile(const std::string& path, const Cloud& cloud, PcdEncoding encoding) {
  if (!Consistent(cloud)) {
    return InvalidArgument("WritePcd: width*height (" + std::to_string(cloud.width) + "*" +
                           std::to_string(cloud.height) + ") != number of points (" +
                           std::to_string(cloud.size()) + ")");
  }
  if ((!cloud.rgb.empty() && cloud.rgb.size() != cloud.size()) ||
      (!cloud.label.empty() && cloud.label.size() != cloud.size())) {
    return InvalidArgument("WritePcd: rgb/label must be empty or have one entry per point");
  }
  const std::string bytes = WritePcd(cloud, encoding);
  const std::string tmp = path + ".tmp";
  std::FILE* file = std::fopen(tmp.c_str(), "wb");
  if (!file) return NotFound("cannot create '" + tmp + "'");
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size();
  if (std::fclose(file) != 0 || !written) {
    std::remove(tmp.c_str());
    return Unavailable("cannot write '" + tmp + "'");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return Unavailable("cannot rename '" + tmp + "' to '" + path + "'");
  }
  return Status::Ok();
}

}  // namespace affordance::core
