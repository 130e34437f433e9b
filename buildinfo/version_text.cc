#include "buildinfo/version_text.h"

#include <google/protobuf/stubs/common.h>
#include <grpcpp/grpcpp.h>
#include <pcl/pcl_config.h>

#include <Eigen/Core>

#include "git_revision.h"

namespace affordance::buildinfo {

std::string Version() { return AFFORDANCE_VERSION; }
std::string GitRevision() { return AFFORDANCE_GIT_REVISION; }
std::string BuildType() { return AFFORDANCE_BUILD_TYPE[0] ? AFFORDANCE_BUILD_TYPE : "none"; }

std::string VersionText(const std::string& program, const std::vector<std::string>& extra) {
  std::vector<std::string> libraries = {
      "gRPC " + grpc::Version(),
      "Protobuf " + google::protobuf::internal::VersionString(GOOGLE_PROTOBUF_VERSION),
      std::string("PCL ") + PCL_VERSION_PRETTY,
      "Eigen " + std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
          "." + std::to_string(EIGEN_MINOR_VERSION)};
  libraries.insert(libraries.end(), extra.begin(), extra.end());
  std::string text =
      program + " " + Version() + " (git " + GitRevision() + ", " + BuildType() + ")\n ";
  for (std::size_t i = 0; i < libraries.size(); ++i) text += (i ? ", " : " ") + libraries[i];
  return text;
}

}  // namespace affordance::buildinfo
