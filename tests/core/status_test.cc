// The Status toolkit: StatusOr's checked access and the AFF_RETURN_IF_ERROR /
// AFF_ASSIGN_OR_RETURN propagation macros.
#include "core/status.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

namespace affordance::core {
namespace {

StatusOr<int> Half(int n) {
  if (n % 2 != 0) return InvalidArgument(std::to_string(n) + " is odd");
  return n / 2;
}

// Halves twice through the macro; the first failure is returned unchanged.
StatusOr<int> Quarter(int n) {
  AFF_ASSIGN_OR_RETURN(const int half, Half(n));
  AFF_ASSIGN_OR_RETURN(int quarter, Half(half));
  return quarter;
}

Status CheckEven(int n, int* calls) {
  ++*calls;
  return n % 2 == 0 ? Status::Ok() : InvalidArgument("odd");
}

Status BothEven(int a, int b, int* calls) {
  AFF_RETURN_IF_ERROR(CheckEven(a, calls));
  AFF_RETURN_IF_ERROR(CheckEven(b, calls));
  return Status::Ok();
}

TEST(StatusTest, AssignOrReturnPassesValuesAndTheFirstError) {
  ASSERT_TRUE(Quarter(12).ok());
  EXPECT_EQ(Quarter(12).value(), 3);
  const StatusOr<int> first = Quarter(5);  // 5 is odd: the first Half fails
  ASSERT_FALSE(first.ok());
  EXPECT_EQ(first.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(first.status().message(), "5 is odd");
  const StatusOr<int> second = Quarter(6);  // 6 / 2 = 3 is odd: the second fails
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.status().message(), "3 is odd");
}

TEST(StatusTest, AssignOrReturnMovesMoveOnlyValues) {
  auto make = []() -> StatusOr<std::unique_ptr<int>> { return std::make_unique<int>(7); };
  auto use = [&]() -> StatusOr<int> {
    AFF_ASSIGN_OR_RETURN(std::unique_ptr<int> p, make());
    return *p;
  };
  EXPECT_EQ(use().value(), 7);
}

TEST(StatusTest, ReturnIfErrorStopsAtTheFirstError) {
  int calls = 0;
  EXPECT_TRUE(BothEven(2, 4, &calls).ok());
  EXPECT_EQ(calls, 2);
  calls = 0;
  EXPECT_EQ(BothEven(1, 4, &calls).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(calls, 1);  // the second check never ran
}

TEST(StatusTest, OkStatusWithoutAValueIsInternal) {
  const StatusOr<int> bad{Status::Ok()};
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kInternal);
}

TEST(StatusDeathTest, ValueOfAnErrorAbortsWithTheStatus) {
  const StatusOr<int> error = NotFound("no instance 9");
  EXPECT_DEATH((void)error.value(), "StatusOr::value\\(\\) on an error: NOT_FOUND: no instance 9");
  EXPECT_DEATH((void)*error, "NOT_FOUND");
  const StatusOr<std::string> text = Unavailable("down");
  EXPECT_DEATH((void)text->size(), "UNAVAILABLE: down");
}

TEST(StatusTest, NamesEveryCode) {
  EXPECT_STREQ(StatusCodeName(StatusCode::kDataLoss), "DATA_LOSS");
  EXPECT_EQ(DeadlineExceeded("late").ToString(), "DEADLINE_EXCEEDED: late");
  EXPECT_EQ(Status::Ok().ToString(), "OK");
}

}  // namespace
}  // namespace affordance::core
