// The error every shared field helper throws: what is wrong (one list), where (a JSON pointer
// or a dotted field name) and a message that states the allowed values. Each part converts it at
// its boundary into its own error type (the runtime into a status code and entrain_error).
#pragma once

#include <stdexcept>
#include <string>

namespace entrain::common {

enum class FieldProblem { unknown_field, missing_field, wrong_type, not_finite, out_of_range, unknown_value };

class FieldError : public std::invalid_argument {
 public:
  FieldError(FieldProblem problem, const std::string& where, const std::string& message)
      : std::invalid_argument((where.empty() ? std::string("/") : where) + ": " + message),
        problem_(problem), where_(where.empty() ? "/" : where), message_(message) {}
  FieldProblem problem() const { return problem_; }
  /// The JSON pointer or field name.
  const std::string& where() const { return where_; }
  /// The message without the location.
  const std::string& message() const { return message_; }

 private:
  FieldProblem problem_;
  std::string where_, message_;
};

}  // namespace entrain::common
