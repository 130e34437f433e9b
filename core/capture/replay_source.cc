#include "core/capture/replay_source.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/capture/pnm.h"

namespace affordance::core {
namespace {

struct IndexLine {
  char type = 0;
  double seconds = 0;
  std::uint32_t device_timestamp = 0;
  std::string file;
};

// "<type>-<seconds>-<device timestamp>.<ext>" (or "...-<ts>-<anything>").
bool ParseIndexLine(const std::string& line, IndexLine* out) {
  if (line.size() < 5 || line[1] != '-') return false;
  if (line.find('/') != std::string::npos) return false;  // stay inside the directory
  const std::size_t second_dash = line.find('-', 2);
  if (second_dash == std::string::npos) return false;
  try {
    std::size_t used = 0;
    out->seconds = std::stod(line.substr(2, second_dash - 2), &used);
    if (used != second_dash - 2 || !std::isfinite(out->seconds)) return false;
    const std::string rest = line.substr(second_dash + 1);
    const unsigned long ts = std::stoul(rest, &used);
    if (used == 0 || ts > 0xffffffffUL) return false;
    out->device_timestamp = static_cast<std::uint32_t>(ts);
  } catch (const std::exception&) {
    return false;
  }
  out->type = line[0];
  out->file = line;
  return true;
}

}  // namespace

StatusOr<DepthFrame> ReadDepthPgmFile(const std::string& path) {
  AFF_ASSIGN_OR_RETURN(std::string bytes, ReadFileBytes(path));
  StatusOr<GrayImage16> image = ParsePgm16(bytes);
  if (!image.ok()) return Status(image.status().code(), path + ": " + image.status().message());
  DepthFrame frame;
  frame.width = image->width;
  frame.height = image->height;
  frame.encoding = DepthEncoding::kKinectDisparity11Bit;
  frame.depth = std::move(image->pixels);
  return frame;
}

StatusOr<std::unique_ptr<ReplaySource>> ReplaySource::Open(const std::string& directory,
                                                           const ReplayOptions& options) {
  AFF_ASSIGN_OR_RETURN(std::string index, ReadFileBytes(directory + "/INDEX.txt", 16u << 20));
  std::vector<IndexLine> depth, rgb;
  std::istringstream lines(index);
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    IndexLine parsed;
    if (!ParseIndexLine(line, &parsed)) {
      return InvalidArgument(directory + "/INDEX.txt line " + std::to_string(number) +
                             ": malformed entry '" + line + "'");
    }
    if (parsed.type == 'd') depth.push_back(parsed);
    if (parsed.type == 'r') rgb.push_back(parsed);
  }
  if (depth.empty()) return InvalidArgument(directory + "/INDEX.txt lists no depth frame");
  std::vector<Entry> frames;
  for (const IndexLine& d : depth) {
    Entry entry{d.file, "", d.seconds, d.device_timestamp};
    double best = INFINITY;
    for (const IndexLine& r : rgb) {
      if (std::abs(r.seconds - d.seconds) < best) {
        best = std::abs(r.seconds - d.seconds);
        entry.rgb_file = r.file;
      }
    }
    frames.push_back(std::move(entry));
  }
  return std::unique_ptr<ReplaySource>(new ReplaySource(directory, std::move(frames), options));
}

StatusOr<DepthFrame> ReplaySource::Next(std::chrono::milliseconds /*timeout*/) {
  if (next_ >= frames_.size()) {
    if (!options_.loop) return Unavailable("end of recording " + directory_);
    next_ = 0;
  }
  const Entry& entry = frames_[next_++];  // a bad file is skipped on the next call
  AFF_ASSIGN_OR_RETURN(DepthFrame frame, ReadDepthPgmFile(directory_ + "/" + entry.depth_file));
  if (options_.with_rgb && !entry.rgb_file.empty()) {
    const std::string path = directory_ + "/" + entry.rgb_file;
    AFF_ASSIGN_OR_RETURN(std::string bytes, ReadFileBytes(path));
    StatusOr<RgbImage8> rgb = ParsePpm8(bytes);
    if (!rgb.ok()) return Status(rgb.status().code(), path + ": " + rgb.status().message());
    if (rgb->width != frame.width || rgb->height != frame.height) {
      return InvalidArgument(path + ": colour size differs from the depth frame");
    }
    frame.rgb = std::move(rgb->pixels);
  }
  frame.intrinsics = options_.intrinsics;
  frame.timestamp_us = static_cast<std::int64_t>(std::llround(entry.seconds * 1e6));
  frame.device_timestamp = entry.device_timestamp;
  return frame;
}

}  // namespace affordance::core
