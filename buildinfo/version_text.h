#pragma once
// The `--version` text of both programs: "<program> <version> (git <revision>, <build type>)"
// then one line of the libraries linked with their versions. `extra_libraries` adds the
// program's own ("SQLite 3.40.1").
#include <string>
#include <vector>

namespace affordance::buildinfo {

std::string Version();      // the project version, e.g. "0.1.0"
std::string GitRevision();  // `git describe --always --dirty` at build time, or "unknown"
std::string BuildType();    // CMAKE_BUILD_TYPE
std::string VersionText(const std::string& program,
                        const std::vector<std::string>& extra_libraries = {});

}  // namespace affordance::buildinfo
