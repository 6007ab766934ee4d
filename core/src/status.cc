#include "cairn/core/status.h"

#include "cairn/core/enum_names.h"

namespace cairn {
namespace {

constexpr internal::EnumName<Status::Code> kCodeNames[] = {
    {Status::Code::kOk, "OK"},
    {Status::Code::kInvalidArgument, "invalid argument"},
    {Status::Code::kNotFound, "not found"},
    {Status::Code::kIoError, "I/O error"},
    {Status::Code::kFailedPrecondition, "failed precondition"},
    {Status::Code::kInternal, "internal error"}};

const char* CodeName(Status::Code code) { return internal::EnumNameOf(code, kCodeNames); }

}  // namespace

Status Status::WithPrefix(const std::string& prefix) const {
  if (ok()) return *this;
  return Status(code_, prefix + ": " + message_);
}

std::string Status::ToString() const {
  if (ok()) return "OK";
  return std::string(CodeName(code_)) + ": " + message_;
}

}  // namespace cairn
