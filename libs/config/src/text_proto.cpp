#include "wellclear/config/text_proto.hpp"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/message.h>
#include <google/protobuf/text_format.h>

#include <fstream>
#include <sstream>

namespace wellclear::config {

namespace pb = google::protobuf;

struct TextLocations::Impl {
  std::string source;
  const pb::Descriptor* descriptor = nullptr;
  pb::TextFormat::ParseInfoTree tree;
};

TextLocations::TextLocations() : impl_(std::make_unique<Impl>()) {}
TextLocations::~TextLocations() = default;
TextLocations::TextLocations(TextLocations&&) noexcept = default;
TextLocations& TextLocations::operator=(TextLocations&&) noexcept = default;

std::string TextLocations::Prefix(const FieldPath& path) const {
  int line = -1;
  const pb::TextFormat::ParseInfoTree* tree = &impl_->tree;
  const pb::Descriptor* descriptor = impl_->descriptor;
  for (const FieldStep& step : path) {
    if (tree == nullptr || descriptor == nullptr) break;
    const pb::FieldDescriptor* field = descriptor->FindFieldByName(step.field);
    if (field == nullptr) break;
    const int index = field->is_repeated() ? std::max(step.index, 0) : -1;
    const pb::TextFormat::ParseLocation location = tree->GetLocation(field, index);
    if (location.line < 0) break;
    line = location.line;
    if (field->type() != pb::FieldDescriptor::TYPE_MESSAGE) break;
    tree = tree->GetTreeForNested(field, index);
    descriptor = field->message_type();
  }
  std::string out = impl_->source + ":";
  if (line >= 0) out += std::to_string(line + 1) + ":";
  out += " " + FieldPathString(path) + ": ";
  return out;
}

namespace {

class Collector : public pb::io::ErrorCollector {
 public:
  explicit Collector(std::string source) : source_(std::move(source)) {}
  void AddError(int line, pb::io::ColumnNumber column, const std::string& message) override {
    if (!text_.empty()) text_ += '\n';
    text_ += source_ + ":" + std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " +
             message;
  }
  [[nodiscard]] const std::string& text() const { return text_; }

 private:
  std::string source_;
  std::string text_;
};

}  // namespace

Result<TextLocations> ParseTextProto(const std::string& text, const std::string& source,
                                     pb::Message& message) {
  TextLocations locations;
  locations.impl().source = source;
  locations.impl().descriptor = message.GetDescriptor();
  Collector collector(source);
  pb::TextFormat::Parser parser;
  parser.RecordErrorsTo(&collector);
  parser.WriteLocationsTo(&locations.impl().tree);
  if (!parser.ParseFromString(text, &message)) {
    return Error{collector.text().empty() ? source + ": cannot parse" : collector.text()};
  }
  return locations;
}

Result<std::string> ReadTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open file"};
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return Error{path + ": cannot read file"};
  return text.str();
}

Result<TextLocations> ParseTextProtoFile(const std::string& path, pb::Message& message) {
  Result<std::string> text = ReadTextFile(path);
  if (!text) return text.error();
  return ParseTextProto(text.value(), path, message);
}

void FileIssues::Add(const FieldPath& field, const std::string& message) {
  if (!text_.empty()) text_ += '\n';
  text_ += where_.Prefix(field) + message;
}

void FileIssues::Add(const std::optional<Issue>& issue, const FieldPath& field) {
  if (issue) Add(field.empty() ? FieldPath{{issue->field}} : field, issue->message);
}

void FileIssues::AddUnder(const FieldPath& owner, const std::vector<Issue>& found) {
  for (const Issue& issue : found) {
    FieldPath field = owner;
    field.push_back({issue.field});
    Add(field, issue.message);
  }
}

Result<FileIssues> ParseConfigText(const std::string& text, const std::string& source,
                                   pb::Message& message) {
  Result<TextLocations> parsed = ParseTextProto(text, source, message);
  if (!parsed) return parsed.error();
  return FileIssues(std::move(parsed).value());
}

Result<FileIssues> ParseConfigFile(const std::string& path, pb::Message& message) {
  return LoadConfigFile(path, [&](const std::string& text, const std::string& source) {
    return ParseConfigText(text, source, message);
  });
}

}  // namespace wellclear::config
