#pragma once
// PCD v0.7 writer (x y z, plus rgb and label when the cloud has them).
#include <string>

#include "core/cloud.h"
#include "core/status.h"

namespace affordance::core {

enum class PcdEncoding { kAscii, kBinary, kBinaryCompressed };

std::string WritePcd(const Cloud& cloud, PcdEncoding encoding = PcdEncoding::kBinary);
Status WritePcdFile(const std::string& path, const Cloud& cloud,
                    PcdEncoding encoding = PcdEncoding::kBinary);

}  // namespace affordance::core
