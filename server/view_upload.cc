#include "server/view_upload.h"

#include <string>

#include "server/cloud_decode.h"

namespace affordance::server {

core::StatusOr<std::vector<core::Cloud>> DecodeViews(
    const google::protobuf::RepeatedPtrField<v1::Cloud>& views, std::size_t first_points,
    const Limits& limits) {
  std::vector<core::Cloud> decoded;
  decoded.reserve(static_cast<std::size_t>(views.size()));
  std::size_t points = first_points;
  for (int i = 0; i < views.size(); ++i) {
    core::StatusOr<core::Cloud> view = DecodeCloud(views[i], limits);
    const std::string name = "view " + std::to_string(i + 2) + ": ";
    if (!view.ok()) return core::Status(view.status().code(), name + view.status().message());
    points += view->size();
    if (points > limits.max_points) {
      return core::ResourceExhausted("the views hold " + std::to_string(points) +
                                     " points together, above limits.max_points (" +
                                     std::to_string(limits.max_points) + ")");
    }
    decoded.push_back(std::move(view).value());
  }
  return decoded;
}

}  // namespace affordance::server
