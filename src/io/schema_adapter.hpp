#pragma once
// A valijson adapter that reads the located YAML tree directly (valijson/adapters/*.hpp are the
// models), so that the schema check needs no JSON copy of the document. The values it shows are
// those a JSON copy would hold: null, booleans, 64-bit integers, finite doubles, strings (a
// .nan/.inf scalar is shown as its text, a string, and reported by locateDocument), arrays and
// objects with the mapping's members in input order.
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/internal/adapter.hpp>
#include <valijson/internal/basic_adapter.hpp>
#include <valijson/internal/frozen_value.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <string>
#include <utility>

#include "io/located_document.hpp"
#include "io/yaml_tree.hpp"

namespace cedplan::io::detail {

class YamlTreeAdapter;
using YamlTreeObjectMember = std::pair<std::string, YamlTreeAdapter>;

// A node of the tree and the index that finds members of large mappings.
struct YamlTreeRef {
  const YamlNode* node = nullptr;
  const PathIndex* index = nullptr;
};

// The subtree as nlohmann::json, for values valijson keeps (FrozenValue).
[[nodiscard]] nlohmann::json toJson(const YamlNode& node);

class YamlTreeArrayIterator {
 public:
  using iterator_category = std::bidirectional_iterator_tag;
  using value_type = YamlTreeAdapter;
  using difference_type = YamlTreeAdapter;
  using pointer = YamlTreeAdapter*;
  using reference = YamlTreeAdapter&;

  YamlTreeArrayIterator(const YamlNode* const* item, const PathIndex* index) : item_(item), index_(index) {}
  YamlTreeAdapter operator*() const;
  valijson::adapters::DerefProxy<YamlTreeAdapter> operator->() const;
  bool operator==(const YamlTreeArrayIterator& other) const { return item_ == other.item_; }
  bool operator!=(const YamlTreeArrayIterator& other) const { return item_ != other.item_; }
  const YamlTreeArrayIterator& operator++() {
    ++item_;
    return *this;
  }
  YamlTreeArrayIterator operator++(int) {
    YamlTreeArrayIterator before = *this;
    ++item_;
    return before;
  }
  const YamlTreeArrayIterator& operator--() {
    --item_;
    return *this;
  }
  void advance(std::ptrdiff_t n) { item_ += n; }

 private:
  const YamlNode* const* item_;
  const PathIndex* index_;
};

class YamlTreeObjectIterator {
 public:
  using iterator_category = std::bidirectional_iterator_tag;
  using value_type = YamlTreeObjectMember;
  using difference_type = YamlTreeObjectMember;
  using pointer = YamlTreeObjectMember*;
  using reference = YamlTreeObjectMember&;

  YamlTreeObjectIterator(const YamlMember* member, const PathIndex* index) : member_(member), index_(index) {}
  YamlTreeObjectMember operator*() const;
  valijson::adapters::DerefProxy<YamlTreeObjectMember> operator->() const;
  bool operator==(const YamlTreeObjectIterator& other) const { return member_ == other.member_; }
  bool operator!=(const YamlTreeObjectIterator& other) const { return member_ != other.member_; }
  const YamlTreeObjectIterator& operator++() {
    ++member_;
    return *this;
  }
  YamlTreeObjectIterator operator++(int) {
    YamlTreeObjectIterator before = *this;
    ++member_;
    return before;
  }
  const YamlTreeObjectIterator& operator--() {
    --member_;
    return *this;
  }

 private:
  const YamlMember* member_;
  const PathIndex* index_;
};

class YamlTreeArray {
 public:
  using const_iterator = YamlTreeArrayIterator;
  using iterator = YamlTreeArrayIterator;
  YamlTreeArray() = default;
  explicit YamlTreeArray(YamlTreeRef ref) : ref_(ref) {}
  [[nodiscard]] YamlTreeArrayIterator begin() const { return {items().data(), ref_.index}; }
  [[nodiscard]] YamlTreeArrayIterator end() const { return {items().data() + items().size(), ref_.index}; }
  [[nodiscard]] std::size_t size() const { return items().size(); }

 private:
  [[nodiscard]] std::span<const YamlNode* const> items() const {
    return ref_.node != nullptr ? ref_.node->items : std::span<const YamlNode* const>();
  }
  YamlTreeRef ref_;
};

class YamlTreeObject {
 public:
  using const_iterator = YamlTreeObjectIterator;
  using iterator = YamlTreeObjectIterator;
  YamlTreeObject() = default;
  explicit YamlTreeObject(YamlTreeRef ref) : ref_(ref) {}
  [[nodiscard]] YamlTreeObjectIterator begin() const { return {members().data(), ref_.index}; }
  [[nodiscard]] YamlTreeObjectIterator end() const { return {members().data() + members().size(), ref_.index}; }
  [[nodiscard]] YamlTreeObjectIterator find(const std::string& property) const {
    if (ref_.node == nullptr) return end();
    const YamlMember* member = ref_.index->member(*ref_.node, property);
    return member != nullptr ? YamlTreeObjectIterator(member, ref_.index) : end();
  }
  [[nodiscard]] std::size_t size() const { return members().size(); }

 private:
  [[nodiscard]] std::span<const YamlMember> members() const {
    return ref_.node != nullptr ? ref_.node->members : std::span<const YamlMember>();
  }
  YamlTreeRef ref_;
};

class YamlTreeValue {
 public:
  YamlTreeValue() = default;
  explicit YamlTreeValue(YamlTreeRef ref) : ref_(ref) {}

  [[nodiscard]] valijson::adapters::FrozenValue* freeze() const {
    return new valijson::adapters::NlohmannJsonFrozenValue(ref_.node != nullptr ? toJson(*ref_.node)
                                                                                : nlohmann::json::object());
  }
  [[nodiscard]] ::opt::optional<YamlTreeArray> getArrayOptional() const {
    if (isArray()) return ::opt::make_optional(YamlTreeArray(ref_));
    return {};
  }
  bool getArraySize(std::size_t& result) const {
    if (!isArray()) return false;
    result = ref_.node->items.size();
    return true;
  }
  bool getBool(bool& result) const {
    if (!isBool()) return false;
    result = ref_.node->bool_value;
    return true;
  }
  bool getDouble(double& result) const {
    if (!isDouble()) return false;
    result = ref_.node->float_value;
    return true;
  }
  bool getInteger(std::int64_t& result) const {
    if (!isInteger()) return false;
    result = ref_.node->int_value;
    return true;
  }
  [[nodiscard]] ::opt::optional<YamlTreeObject> getObjectOptional() const {
    if (isObject()) return ::opt::make_optional(YamlTreeObject(ref_));
    return {};
  }
  bool getObjectSize(std::size_t& result) const {
    if (!isObject()) return false;
    result = ref_.node->members.size();
    return true;
  }
  bool getString(std::string& result) const {
    if (!isString()) return false;
    result = std::string(ref_.node->text);
    return true;
  }
  static bool hasStrictTypes() { return true; }
  [[nodiscard]] bool isArray() const { return ref_.node != nullptr && ref_.node->kind == YamlNode::Kind::Sequence; }
  [[nodiscard]] bool isBool() const { return ref_.node != nullptr && isScalarOf(*ref_.node, ScalarType::Bool); }
  [[nodiscard]] bool isDouble() const { return ref_.node != nullptr && isFiniteFloat(*ref_.node); }
  [[nodiscard]] bool isInteger() const { return ref_.node != nullptr && isScalarOf(*ref_.node, ScalarType::Int); }
  [[nodiscard]] bool isNull() const { return ref_.node != nullptr && isScalarOf(*ref_.node, ScalarType::Null); }
  [[nodiscard]] bool isNumber() const { return isInteger() || isDouble(); }
  // A default-constructed value is an empty object, as in valijson's own adapters.
  [[nodiscard]] bool isObject() const { return ref_.node == nullptr || ref_.node->kind == YamlNode::Kind::Mapping; }
  [[nodiscard]] bool isString() const { return ref_.node != nullptr && isJsonString(*ref_.node); }

 private:
  YamlTreeRef ref_;
};

class YamlTreeAdapter
    : public valijson::adapters::BasicAdapter<YamlTreeAdapter, YamlTreeArray, YamlTreeObjectMember, YamlTreeObject,
                                              YamlTreeValue> {
 public:
  YamlTreeAdapter() = default;
  explicit YamlTreeAdapter(YamlTreeRef ref) : BasicAdapter(YamlTreeValue(ref)) {}
};

inline YamlTreeAdapter YamlTreeArrayIterator::operator*() const { return YamlTreeAdapter({*item_, index_}); }
inline valijson::adapters::DerefProxy<YamlTreeAdapter> YamlTreeArrayIterator::operator->() const {
  return valijson::adapters::DerefProxy<YamlTreeAdapter>(**this);
}
inline YamlTreeObjectMember YamlTreeObjectIterator::operator*() const {
  return {std::string(member_->key), YamlTreeAdapter({member_->value, index_})};
}
inline valijson::adapters::DerefProxy<YamlTreeObjectMember> YamlTreeObjectIterator::operator->() const {
  return valijson::adapters::DerefProxy<YamlTreeObjectMember>(**this);
}

}  // namespace cedplan::io::detail

template <>
struct valijson::adapters::AdapterTraits<cedplan::io::detail::YamlTreeAdapter> {
  using DocumentType = cedplan::io::detail::YamlNode;
  static std::string adapterName() { return "YamlTreeAdapter"; }
};
