#pragma once

// Protobuf text-format configuration files, parsed with line numbers kept so
// every error names the file, the line and the field (STYLE.md habit 6).

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "wellclear/core/checks.hpp"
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

/// The problems found in one parsed file, in the order found, each
/// "FILE:LINE: FIELD: message" (TextLocations::Prefix). Every configuration
/// loader validates through one of these, so all problems come back at once.
class FileIssues {
 public:
  explicit FileIssues(TextLocations where) : where_(std::move(where)) {}

  /// `message` about the value at `field`.
  void Add(const FieldPath& field, const std::string& message);
  /// The issue of a check (wellclear/core/checks.hpp) when it failed, at
  /// `field`, or at the issue's own field when `field` is empty.
  void Add(const std::optional<Issue>& issue, const FieldPath& field = {});
  /// Each issue of a library's check at `owner` + its field.
  void AddUnder(const FieldPath& owner, const std::vector<Issue>& found);

  [[nodiscard]] bool empty() const { return text_.empty(); }
  [[nodiscard]] const TextLocations& where() const { return where_; }

  /// `value` when nothing was found, else one Error with every problem, one
  /// per line.
  template <typename T>
  [[nodiscard]] Result<T> Finish(T value) const {
    if (text_.empty()) return value;
    return Error{text_};
  }

 private:
  TextLocations where_;
  std::string text_;
};

/// ParseTextProto, then an empty FileIssues for the file's checks.
Result<FileIssues> ParseConfigText(const std::string& text, const std::string& source,
                                   google::protobuf::Message& message);

/// The same for a file on disk.
Result<FileIssues> ParseConfigFile(const std::string& path, google::protobuf::Message& message);

/// The one shape of a Parse...Config: `text` (named `source`) into a
/// `Proto`, then `read(proto, issues)` makes the options and adds what its
/// checks find to `issues`; returns the options, or every problem at once
/// (or the Error read returned itself).
template <typename Proto, typename Read>
auto ParseConfig(const std::string& text, const std::string& source, Read&& read)
    -> decltype(read(std::declval<const Proto&>(), std::declval<FileIssues&>())) {
  Proto proto;
  Result<FileIssues> parsed = ParseConfigText(text, source, proto);
  if (!parsed) return parsed.error();
  auto options = read(std::as_const(proto), parsed.value());
  if (!options) return options;
  return parsed.value().Finish(std::move(options).value());
}

/// Reads the file at `path` and returns parse(text, path): the one way a
/// Parse...Config(text, source, ...) function is applied to a file.
template <typename Parse>
auto LoadConfigFile(const std::string& path, Parse&& parse)
    -> decltype(parse(std::string(), path)) {
  Result<std::string> text = ReadTextFile(path);
  if (!text) return text.error();
  return parse(text.value(), path);
}

}  // namespace wellclear::config
