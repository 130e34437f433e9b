#pragma once
#include <cstdint>
#include <string>

namespace affordance::client {

// Unix milliseconds as ISO 8601 UTC ("2026-12-16T19:20:07.250Z").
std::string IsoTime(std::int64_t unix_ms);

}  // namespace affordance::client
