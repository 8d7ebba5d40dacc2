// graspopt: errors that carry the field they are about as data, so that no
// caller has to parse a message to learn which field was wrong.
#pragma once

#include <stdexcept>
#include <string>

namespace graspopt {

/// 'name', as messages quote what a file calls something.
inline std::string in_quotes(const std::string& s) { return "'" + s + "'"; }

/// \brief A bad argument naming its field (a dotted path such as
/// `object.candidates[3].normal`). `what()` is "field: detail".
class FieldError : public std::invalid_argument {
 public:
  FieldError(std::string field, std::string detail)
      : FieldError(field, detail, field.empty() ? detail : field + ": " + detail) {}
  const std::string& field() const noexcept { return field_; }
  const std::string& detail() const noexcept { return detail_; }

 protected:
  FieldError(std::string field, std::string detail, const std::string& what)
      : std::invalid_argument(what), field_(std::move(field)), detail_(std::move(detail)) {}

 private:
  std::string field_, detail_;
};

/// \brief A scenario file (or description) that cannot be used. `what()` is
/// "source: field: detail" ("source: detail" when no one field is to blame).
class ScenarioError : public FieldError {
 public:
  ScenarioError(std::string source, std::string field, std::string detail)
      : FieldError(field, detail, source + ": " + (field.empty() ? detail : field + ": " + detail)),
        source_(std::move(source)) {}
  const std::string& source() const noexcept { return source_; }

 private:
  std::string source_;
};

}  // namespace graspopt
