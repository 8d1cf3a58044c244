#pragma once

// Protobuf text-format configuration files, parsed with line numbers kept so
// every error names the file, the line and the field (STYLE.md habit 6).

#include <memory>
#include <string>

#include "wellclear/core/field_path.hpp"
#include "wellclear/core/result.hpp"

namespace google::protobuf {
class Message;
}  // namespace google::protobuf

namespace wellclear::config {

/// Where the fields of a parsed file were.
class TextLocations {
 public:
  TextLocations();
  ~TextLocations();
  TextLocations(TextLocations&&) noexcept;
  TextLocations& operator=(TextLocations&&) noexcept;

  /// "FILE:LINE: FIELD: " for the deepest step of `path` that appears in the
  /// file (a value left out points at the block that should hold it).
  [[nodiscard]] std::string Prefix(const FieldPath& path) const;

  struct Impl;
  [[nodiscard]] Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

/// Parses `text` (named `source` in messages) into `message`. Syntax errors
/// and unknown fields come back as one Error, "SOURCE:LINE:COLUMN: message"
/// per problem, one per line.
Result<TextLocations> ParseTextProto(const std::string& text, const std::string& source,
                                     google::protobuf::Message& message);

/// The whole content of a file; a file that cannot be read is an Error
/// naming it.
Result<std::string> ReadTextFile(const std::string& path);

/// Reads and parses a file; a file that cannot be read is an Error naming it.
Result<TextLocations> ParseTextProtoFile(const std::string& path,
                                         google::protobuf::Message& message);

}  // namespace wellclear::config
