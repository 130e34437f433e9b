#include "storage/calibration_codec.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

namespace affordance::storage {
namespace {

constexpr const char kMagic[] = "affordance-calibration";
// id, then per probe: valid nearest top correct admit <bytes>:predicted n_depends depends...
// Version 2: held-out probes leave out the instance's whole group (core/learning/calibration.h);
// records of version 1 did not, so they are re-probed rather than restored.
// Version 3: each probe ends with its nearest surface distance and instance; records of
// version 2 have none, so they are re-probed.
constexpr int kFormatVersion = 3;
constexpr std::size_t kMaxDepends = 1 << 16;
constexpr std::size_t kMaxLabelBytes = 1 << 16;

void Write(std::ostream& out, const core::ProbeRecord& p) {
  out << ' ' << p.valid << ' ' << p.nearest << ' ' << p.top_score << ' ' << p.correct << ' '
      << p.admit_similarity << ' ' << p.predicted.size() << ':' << p.predicted << ' '
      << p.depends.size();
  for (core::InstanceId id : p.depends) out << ' ' << id;
  out << ' ' << p.surface << ' ' << p.surface_nearest;
}

// Doubles as written by operator<< (infinity included, which operator>> does not read back).
bool ReadDouble(std::istream& in, double* value) {
  std::string word;
  if (!(in >> word)) return false;
  if (word == "inf") {
    *value = std::numeric_limits<double>::infinity();
    return true;
  }
  char* end = nullptr;
  *value = std::strtod(word.c_str(), &end);
  return end && *end == 0 && !word.empty() && std::isfinite(*value);
}

bool Read(std::istream& in, core::ProbeRecord* p) {
  std::size_t depends = 0, length = 0;
  char colon = 0;
  if (!(in >> p->valid >> p->nearest >> p->top_score >> p->correct >> p->admit_similarity >>
        length >> colon) ||
      colon != ':' || length > kMaxLabelBytes)
    return false;
  p->predicted.resize(length);
  if (!in.read(p->predicted.data(), static_cast<std::streamsize>(length)) || !(in >> depends) ||
      depends > kMaxDepends)
    return false;
  p->depends.resize(depends);
  for (core::InstanceId& id : p->depends)
    if (!(in >> id)) return false;
  return ReadDouble(in, &p->surface) && static_cast<bool>(in >> p->surface_nearest);
}

}  // namespace

std::string EncodeCalibration(const StoredCalibration& calibration) {
  std::ostringstream out;
  out.precision(17);
  out << kMagic << ' ' << kFormatVersion << '\n' << calibration.fingerprint << '\n';
  for (const core::CalibrationRecord& r : calibration.records) {
    out << r.id;
    Write(out, r.held_out);
    Write(out, r.novel);
    out << '\n';
  }
  return out.str();
}

core::StatusOr<StoredCalibration> DecodeCalibration(std::string_view bytes) {
  std::istringstream in{std::string(bytes)};
  std::string magic;
  int version = 0;
  StoredCalibration out;
  if (!(in >> magic >> version) || magic != kMagic)
    return core::DataLoss("calibration state: not a calibration blob");
  if (version != kFormatVersion)
    return core::DataLoss("calibration state: unknown format version " + std::to_string(version));
  in.ignore(1);
  if (!std::getline(in, out.fingerprint))
    return core::DataLoss("calibration state: no fingerprint");
  core::CalibrationRecord r;
  while (in >> r.id) {
    if (!Read(in, &r.held_out) || !Read(in, &r.novel))
      return core::DataLoss("calibration state: malformed record of instance " +
                            std::to_string(r.id));
    out.records.push_back(r);
  }
  if (!in.eof()) return core::DataLoss("calibration state: trailing garbage");
  return out;
}

}  // namespace affordance::storage
