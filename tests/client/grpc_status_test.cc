// FromGrpc against gRPC's own numbering and naming of its canonical codes (absl::StatusCode
// shares gRPC's numbers, absl::StatusCodeToString its names): every code keeps its name through
// the mapping, so the CLI prints the daemon's code as gRPC spells it.
#include "client/grpc_status.h"

#include <absl/status/status.h>
#include <gtest/gtest.h>

#include <set>
#include <string>

namespace affordance::client {
namespace {

TEST(FromGrpc, EveryCanonicalCodeKeepsItsName) {
  std::set<core::StatusCode> seen;
  for (int code = 0; code <= 16; ++code) {
    const auto grpc_code = static_cast<grpc::StatusCode>(code);
    const core::StatusCode ours = FromGrpcCode(grpc_code);
    EXPECT_EQ(core::StatusCodeName(ours),
              absl::StatusCodeToString(static_cast<absl::StatusCode>(code)))
        << "gRPC code " << code;
    seen.insert(ours);
  }
  EXPECT_EQ(seen.size(), 17u) << "two gRPC codes share a core code";
}

TEST(FromGrpc, KeepsTheMessageAndOk) {
  const core::Status st = FromGrpc(grpc::Status(grpc::StatusCode::PERMISSION_DENIED, "read-only"));
  EXPECT_EQ(st.code(), core::StatusCode::kPermissionDenied);
  EXPECT_EQ(st.message(), "read-only");
  EXPECT_EQ(st.ToString(), "PERMISSION_DENIED: read-only");
  EXPECT_TRUE(FromGrpc(grpc::Status::OK).ok());
}

TEST(FromGrpc, ACodeOutsideGrpcsIsUnknown) {
  // 20: no canonical code, yet within the enum's range of values (99 would be undefined
  // behaviour to form, and UBSan says so).
  const auto odd = static_cast<grpc::StatusCode>(20);
  EXPECT_EQ(FromGrpcCode(odd), core::StatusCode::kUnknown);
  EXPECT_EQ(FromGrpc(grpc::Status(odd, "odd")).ToString(), "UNKNOWN: odd");
}

}  // namespace
}  // namespace affordance::client
