#pragma once
// PCD v0.7 writer (x y z, plus rgb and label when the cloud has them).
// rgb is written as PCL does (F 4, float-packed; in ascii as the uint32 of its bits), label as U 4.
// rgb/label are written only when they hold one entry per point. WritePcd writes a cloud whose
// width*height != size() unorganized (WIDTH = size, HEIGHT = 1); WritePcdFile rejects such a cloud
// (InvalidArgument) and writes through "<path>.tmp" renamed into place.
#include <string>

#include "core/cloud.h"
#include "core/status.h"

namespace affordance::core {

enum class PcdEncoding { kAscii, kBinary, kBinaryCompressed };

std::string WritePcd(const Cloud& cloud, PcdEncoding encoding = PcdEncoding::kBinary);
Status WritePcdFile(const std::string& path, const Cloud& cloud,
                    PcdEncoding encoding = PcdEncoding::kBinary);

}  // namespace affordance::core
