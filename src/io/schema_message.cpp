#include "io/schema_message.hpp"

#include <algorithm>
#include <string_view>
#include <utility>

namespace cedplan::io::detail {

namespace {

bool startsWithText(const std::string& text, std::string_view prefix) { return text.starts_with(prefix); }

// The quoted name in "... property name 'X'." / "... property 'X'." descriptions.
std::string quotedName(const std::string& description) {
  const auto first = description.find('\'');
  const auto last = description.rfind('\'');
  if (first == std::string::npos || last == first) return "";
  return description.substr(first + 1, last - first - 1);
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) {
    if (!text.empty()) text += ", ";
    text += name;
  }
  return text;
}

// Levenshtein distance, case-insensitive, for "did you mean" hints on short keys.
std::size_t editDistance(const std::string& a, const std::string& b) {
  const auto lower = [](char c) { return static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c); };
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string suggestion(const std::string& key, const std::vector<std::string>& allowed) {
  constexpr std::size_t kMaxKeyLength = 64;
  if (key.size() > kMaxKeyLength) return "";
  std::string best;
  std::size_t best_distance = 3;  // suggest only close matches
  for (const std::string& name : allowed) {
    const std::size_t d = editDistance(key, name);
    if (d < best_distance && d < std::max<std::size_t>(name.size(), 2)) {
      best = name;
      best_distance = d;
    }
  }
  return best.empty() ? "" : "; did you mean '" + best + "'?";
}

std::string numberText(const nlohmann::ordered_json& value) { return value.dump(); }

std::string withDescription(const std::string& key, const std::string& description) {
  return description.empty() ? key : key + ": " + description;
}

}  // namespace

const YamlNode* SchemaMessages::valueAt(const DocumentPath& path) const {
  const std::optional<PathIndex::Entry> entry = document_.index.find(path);
  return entry ? entry->node : nullptr;
}

std::string SchemaMessages::busKindAt(const DocumentPath& path) const {
  if (path.size() != 2 || path[0] != "buses") return "";
  const YamlNode* kind = memberValue(valueAt(path), "kind");
  return kind != nullptr && isJsonString(*kind) ? std::string(kind->text) : "";
}

bool SchemaMessages::underNonFinite(const DocumentPath& path) const {
  for (const DocumentPath& bad : document_.non_finite_paths)
    if (startsWith(path, bad)) return true;
  return false;
}

SchemaMessages::SchemaMessages(const nlohmann::ordered_json& schema, const LocatedDocument& document,
                               const std::vector<RawSchemaError>& all)
    : walker_(schema), document_(document) {
  for (const RawSchemaError& error : all) error_paths_.insert(error.path);
}

bool SchemaMessages::hasErrorBelow(const DocumentPath& path) const {
  if (underNonFinite(path)) return true;
  // Paths extending `path` sort right after it.
  const auto it = error_paths_.lower_bound(path);
  return it != error_paths_.end() && startsWith(*it, path);
}

SchemaProblem SchemaMessages::located(DocumentPath path, PathIndex::Anchor anchor, std::string what,
                                      std::string expected) const {
  LocatedProblem problem{document_.index.position(path, anchor), std::move(what), document_.index.keyText(path),
                         std::move(expected)};
  return {std::move(path), std::move(problem)};
}

std::vector<SchemaProblem> SchemaMessages::rewrite(const RawSchemaError& error) const {
  const std::string& text = error.description;
  const DocumentPath& path = error.path;
  if (underNonFinite(path)) return {};  // already reported as "not a finite number"

  if (startsWithText(text, "Object contains a property that could not be validated")) return unknownKeys(path);
  if (startsWithText(text, "Failed to validate against schema associated with property name")) {
    // A summary, unless nothing below explains it: then the property's schema is `false`
    // (a key this kind of element must not have).
    DocumentPath key_path = path;
    key_path.push_back(quotedName(text));
    if (valueAt(key_path) == nullptr) return {};
    const nlohmann::ordered_json* subschema = walker_.at(path);
    const std::string kind = busKindAt(path);
    if (subschema != nullptr && !kind.empty()) {
      const std::vector<std::string> forbidden = walker_.forbiddenFor(*subschema, kind);
      if (std::find(forbidden.begin(), forbidden.end(), key_path.back()) != forbidden.end())
        return {forbiddenKey(path, key_path.back())};
    }
    if (hasErrorBelow(key_path)) return {};
    return {forbiddenKey(path, key_path.back())};
  }
  if (startsWithText(text, "Missing required property")) return {missingKey(path, quotedName(text))};
  if (startsWithText(text, "Value type not permitted")) return {wrongType(path)};
  if (startsWithText(text, "Expected number")) return {outOfRange(path)};
  if (startsWithText(text, "Failed to match against any enum values")) return {notInEnum(path)};
  if (startsWithText(text, "Failed to match expected value set by 'const'")) return {notConst(path)};
  if (startsWithText(text, "Array should contain no fewer than")) return {tooFewItems(path)};
  if (startsWithText(text, "Failed to validate") || startsWithText(text, "Cannot validate")) return {};  // summaries
  return {located(path, PathIndex::Anchor::Value, "invalid value: " + text, "see docs/file-format.md")};
}

std::vector<SchemaProblem> SchemaMessages::unknownKeys(const DocumentPath& object_path) const {
  std::vector<SchemaProblem> problems;
  const nlohmann::ordered_json* subschema = walker_.at(object_path);
  const std::optional<PathIndex::Entry> entry = document_.index.find(object_path);
  if (subschema == nullptr || !entry) return problems;
  const std::vector<std::string> allowed = walker_.propertyNames(*subschema);
  for (const YamlMember& member : entry->node->members) {
    const std::string key(member.key);
    if (walker_.isProperty(*subschema, key)) continue;
    DocumentPath key_path = object_path;
    key_path.push_back(key);
    problems.push_back(located(std::move(key_path), PathIndex::Anchor::Key, "unknown key '" + key + "'",
                               "expected one of " + joinNames(allowed) + " (keys are case-sensitive)" +
                                   suggestion(key, allowed)));
  }
  return problems;
}

SchemaProblem SchemaMessages::forbiddenKey(const DocumentPath& object_path, const std::string& key) const {
  DocumentPath key_path = object_path;
  key_path.push_back(key);
  const std::string kind = busKindAt(object_path);
  const nlohmann::ordered_json* subschema = walker_.at(object_path);
  if (kind.empty() || subschema == nullptr)
    return located(std::move(key_path), PathIndex::Anchor::Key, "key '" + key + "' is not allowed here", "remove it");
  const std::vector<std::string> forbidden = walker_.forbiddenFor(*subschema, kind);
  std::vector<std::string> allowed;
  for (const std::string& name : walker_.propertyNames(*subschema))
    if (std::find(forbidden.begin(), forbidden.end(), name) == forbidden.end()) allowed.push_back(name);
  return located(std::move(key_path), PathIndex::Anchor::Key,
                 "key '" + key + "' is not allowed at a bus of kind '" + kind + "'",
                 "a bus of kind '" + kind + "' takes only " + joinNames(allowed));
}

SchemaProblem SchemaMessages::missingKey(const DocumentPath& object_path, const std::string& key) const {
  DocumentPath key_path = object_path;
  key_path.push_back(key);
  const nlohmann::ordered_json* subschema = walker_.at(object_path);
  const std::string description = subschema != nullptr ? walker_.describe(*subschema, key) : "";
  const std::string kind = busKindAt(object_path);
  const bool conditional = subschema != nullptr && !walker_.isRequired(*subschema, key) && !kind.empty();
  const std::string what =
      "missing required key '" + key + "'" + (conditional ? " for a bus of kind '" + kind + "'" : "");
  return located(std::move(key_path), PathIndex::Anchor::Element, what, "expected " + withDescription(key, description));
}

SchemaProblem SchemaMessages::wrongType(const DocumentPath& path) const {
  const nlohmann::ordered_json* subschema = walker_.at(path);
  const std::optional<PathIndex::Entry> entry = document_.index.find(path);
  const std::string expected = subschema != nullptr ? describeTypes(*subschema) : "another type";
  const std::string got = entry.has_value() ? describeValue(*entry->node) : "something else";
  return located(path, PathIndex::Anchor::Value, "wrong type", "expected " + expected + ", got " + got);
}

SchemaProblem SchemaMessages::outOfRange(const DocumentPath& path) const {
  const nlohmann::ordered_json* subschema = walker_.at(path);
  const std::optional<PathIndex::Entry> entry = document_.index.find(path);
  const std::string value = entry.has_value() ? std::string(entry->node->text) : "?";
  const std::string key = path.empty() ? "value" : path.back();
  std::string rule = "a value within range";
  if (subschema != nullptr) {
    if (subschema->contains("exclusiveMinimum")) rule = key + " > " + numberText(subschema->at("exclusiveMinimum"));
    else if (subschema->contains("minimum")) rule = key + " >= " + numberText(subschema->at("minimum"));
    else if (subschema->contains("exclusiveMaximum")) rule = key + " < " + numberText(subschema->at("exclusiveMaximum"));
    else if (subschema->contains("maximum")) rule = key + " <= " + numberText(subschema->at("maximum"));
    const std::string description = subschema->value("description", std::string());
    if (!description.empty()) rule += " (" + description + ")";
  }
  return located(path, PathIndex::Anchor::Value, "value " + value + " is out of range", "expected " + rule);
}

SchemaProblem SchemaMessages::notInEnum(const DocumentPath& path) const {
  const nlohmann::ordered_json* subschema = walker_.at(path);
  const std::optional<PathIndex::Entry> entry = document_.index.find(path);
  std::vector<std::string> options;
  if (subschema != nullptr && subschema->contains("enum"))
    for (const auto& option : subschema->at("enum")) options.push_back(option.is_string() ? option.get<std::string>() : option.dump());
  const std::string got = entry.has_value() ? describeValue(*entry->node) : "this value";
  const std::string key = path.empty() ? "value" : path.back();
  return located(path, PathIndex::Anchor::Value, "invalid " + key + " " + got, "expected one of " + joinNames(options));
}

SchemaProblem SchemaMessages::notConst(const DocumentPath& path) const {
  const nlohmann::ordered_json* subschema = walker_.at(path);
  const std::optional<PathIndex::Entry> entry = document_.index.find(path);
  const std::string got = entry.has_value() ? describeValue(*entry->node) : "this value";
  const std::string wanted = subschema != nullptr && subschema->contains("const") ? subschema->at("const").dump() : "?";
  const std::string key = path.empty() ? "value" : path.back();
  if (path == DocumentPath{"cedplan"})
    return located(path, PathIndex::Anchor::Value, "unsupported format version (" + got + ")",
                   "expected cedplan: " + wanted + " (this tool reads YAML format version " + wanted + ")");
  return located(path, PathIndex::Anchor::Value, "invalid " + key + " " + got, "expected " + wanted);
}

SchemaProblem SchemaMessages::tooFewItems(const DocumentPath& path) const {
  const nlohmann::ordered_json* subschema = walker_.at(path);
  const std::string minimum =
      subschema != nullptr && subschema->contains("minItems") ? subschema->at("minItems").dump() : "1";
  const std::string description = subschema != nullptr ? subschema->value("description", std::string()) : "";
  return located(path, PathIndex::Anchor::Element, "empty list",
                 "at least " + minimum + " entry" + (description.empty() ? "" : " (" + description + ")"));
}

}  // namespace cedplan::io::detail
