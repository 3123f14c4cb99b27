// Tiny status-propagation macros: Debian's Abseil 20220623 does not ship the
// ones Google uses internally.
#ifndef SAMP_CORE_BASE_STATUS_MACROS_H_
#define SAMP_CORE_BASE_STATUS_MACROS_H_

#include "absl/status/status.h"
#include "absl/status/statusor.h"

// Returns from the enclosing function if `expr` (an absl::Status) is not OK.
#define SAMP_RETURN_IF_ERROR(expr)                  \
  do {                                              \
    ::absl::Status samp_status_ = (expr);           \
    if (!samp_status_.ok()) return samp_status_;    \
  } while (false)

#define SAMP_STATUS_CONCAT_INNER_(a, b) a##b
#define SAMP_STATUS_CONCAT_(a, b) SAMP_STATUS_CONCAT_INNER_(a, b)

// `lhs = value of expr` (an absl::StatusOr<T>), or returns its error.
#define SAMP_ASSIGN_OR_RETURN(lhs, expr) \
  SAMP_ASSIGN_OR_RETURN_IMPL_(SAMP_STATUS_CONCAT_(samp_statusor_, __LINE__), lhs, expr)
#define SAMP_ASSIGN_OR_RETURN_IMPL_(statusor, lhs, expr) \
  auto statusor = (expr);                                \
  if (!statusor.ok()) return statusor.status();          \
  lhs = std::move(statusor).value()

#endif  // SAMP_CORE_BASE_STATUS_MACROS_H_
