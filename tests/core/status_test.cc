// Status: codes, messages, prefixes.
#include "cairn/core/status.h"

#include "gtest/gtest.h"

namespace cairn {
namespace {

Status FailsThenNeverReached(bool* reached) {
  CAIRN_RETURN_IF_ERROR(Status::NotFound("first"));
  *reached = true;
  return Status::Ok();
}

TEST(StatusTest, CodesMessagesAndPrefixes) {
  EXPECT_TRUE(Status().ok());
  EXPECT_EQ(Status::Ok().ToString(), "OK");
  const Status status = Status::InvalidArgument("bad field");
  EXPECT_FALSE(status.ok());
  EXPECT_EQ(status.code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(status.message(), "bad field");
  EXPECT_EQ(status.ToString(), "invalid argument: bad field");
  const Status located = status.WithPrefix("a.g2o:3: EDGE_SE2");
  EXPECT_EQ(located.message(), "a.g2o:3: EDGE_SE2: bad field");
  EXPECT_EQ(located.code(), Status::Code::kInvalidArgument);
  EXPECT_TRUE(Status::Ok().WithPrefix("x").ok());
  EXPECT_EQ(Status::Ok().WithPrefix("x").message(), "");
  EXPECT_EQ(Status::IoError("x").code(), Status::Code::kIoError);
  EXPECT_EQ(Status::FailedPrecondition("x").code(), Status::Code::kFailedPrecondition);
  EXPECT_EQ(Status::Internal("x").code(), Status::Code::kInternal);
  bool reached = false;
  EXPECT_EQ(FailsThenNeverReached(&reached).code(), Status::Code::kNotFound);
  EXPECT_FALSE(reached);
}

}  // namespace
}  // namespace cairn
