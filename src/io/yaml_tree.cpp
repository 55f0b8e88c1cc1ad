#include "io/yaml_tree.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

#include <algorithm>
#include <exception>
#include <new>
#include <map>
#include <optional>
#include <sstream>
#include <string_view>
#include <unordered_map>
#include <utility>

#include "io/huge_page_resource.hpp"
#include "io/input_limits.hpp"
#include "io/plain_yaml_reader.hpp"
#include "io/yaml_scalar.hpp"
#include "cedplan/model/printable_text.hpp"

namespace cedplan::io::detail {

namespace {

Position toPosition(const YAML::Mark& mark) {
  if (mark.is_null()) return {};
  return {mark.line + 1, mark.column + 1};  // yaml-cpp counts from 0
}

// A problem that stops reading the document (syntax, resource limits).
struct FatalTreeError {
  LocatedProblem problem;
};

// Builds a YamlNode tree from parser events. A node is kept in the storage once it is complete;
// mapping keys become member keys and are not kept as nodes.
class TreeBuilder final : public YAML::EventHandler {
 public:
  TreeBuilder(std::string_view text, const InputLimits& limits, std::vector<LocatedProblem>& problems)
      : text_(text),
        limits_(limits),
        max_nodes_(maxDocumentNodes(limits)),
        problems_(problems),
        storage_(std::make_shared<YamlStorage>(text.size())) {}

  [[nodiscard]] const YamlNode* root() const { return root_; }
  [[nodiscard]] std::shared_ptr<const YamlStorage> storage() const { return storage_; }
  // Where the parser was, for syntax errors: the key path of the innermost open node.
  [[nodiscard]] std::string currentPath() const {
    std::string path;
    for (const OpenNode& open : stack_) {
      if (open.node.kind == YamlNode::Kind::Sequence) {
        path += '[' + std::to_string(open.items.size()) + ']';
      } else if (open.pending_key) {
        if (!path.empty()) path += '.';
        path += open.pending_key->key;
      }
    }
    constexpr std::size_t kShown = 80;  // deep documents make long paths
    return path.size() > kShown ? path.substr(0, kShown) + "..." : path;
  }

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    YamlNode node = newNode(YamlNode::Kind::Scalar, mark);
    node.scalar_type = ScalarType::Null;
    complete(node, anchor);
  }

  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    const auto it = anchors_.find(anchor);
    if (it == anchors_.end())
      throw FatalTreeError{{toPosition(mark), "self-referential alias", currentPath(),
                            "an alias may only refer to a node that is already complete"}};
    used_aliases_ = true;
    countNodes(it->second->expanded_size, mark);
    attachAt(it->second, toPosition(mark));
  }

  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                const std::string& value) override {
    if (tag == "!" && !isTerminatedQuote(mark))
      throw FatalTreeError{{toPosition(mark), "unterminated quoted string", currentPath(),
                            "a closing quote before the end of the file"}};
    YamlNode node = newNode(YamlNode::Kind::Scalar, mark);
    node.text = value;  // a view of the event's text until complete() stores it
    // After the YAML escapes are decoded ("\e", "\u202e"): names and ids are printable text.
    std::string escaped;
    if (const auto bad = firstUnprintable(value)) {
      problems_.push_back({toPosition(mark), "control character " + codePointName(bad->code) + " in a string",
                           currentPath(),
                           "printable text: names and ids may not hold control characters, line breaks or "
                           "bidirectional overrides"});
      escaped = escapeUnprintable(value);
      node.text = escaped;
    }
    if (const auto error = resolveScalar(node, tag)) {
      problems_.push_back({toPosition(mark), *error, currentPath(),
                           "plain or quoted scalars (tags !!str, !!int, !!float, !!bool, !!null)"});
      node.scalar_type = ScalarType::String;
    }
    complete(node, anchor);
  }

  void OnSequenceStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(YamlNode::Kind::Sequence, mark, tag, anchor);
  }
  void OnSequenceEnd() override { close(); }

  void OnMapStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open(YamlNode::Kind::Mapping, mark, tag, anchor);
  }
  void OnMapEnd() override { close(); }

 private:
  struct PendingKey {
    std::string_view key;  // in the storage
    Position position;
    bool usable = true;  // false for a non-scalar key (already reported)
  };
  // A list or mapping being read: its children gather here and are copied to the storage, in
  // one array, when it closes. Closed entries are kept in spare_ to reuse their capacity.
  struct OpenNode {
    YamlNode node;
    YAML::anchor_t anchor = 0;
    std::optional<PendingKey> pending_key;  // mappings: key waiting for its value
    std::vector<const YamlNode*> items;
    std::vector<YamlMember> members;
    // Mappings of more than kLinearKeySearch keys: key -> member; smaller ones search `members`.
    std::unordered_map<std::string_view, std::size_t> keys;
  };
  static constexpr std::size_t kLinearKeySearch = 16;

  // The member of the open mapping with this key, if any.
  [[nodiscard]] static const YamlMember* findMember(const OpenNode& open, std::string_view key) {
    const std::vector<YamlMember>& members = open.members;
    if (members.size() <= kLinearKeySearch) {
      for (const YamlMember& m : members)
        if (m.key == key) return &m;
      return nullptr;
    }
    const auto it = open.keys.find(key);
    return it == open.keys.end() ? nullptr : &members[it->second];
  }

  static void addMember(OpenNode& open, const YamlMember& member) {
    std::vector<YamlMember>& members = open.members;
    members.push_back(member);
    if (members.size() == kLinearKeySearch + 1) {
      for (std::size_t i = 0; i < members.size(); ++i) open.keys.emplace(members[i].key, i);
    } else if (members.size() > kLinearKeySearch + 1) {
      open.keys.emplace(members.back().key, members.size() - 1);
    }
  }

  // yaml-cpp 0.7 accepts a quoted scalar that runs to the end of the file: check that the
  // quote opened at `mark` is closed.
  [[nodiscard]] bool isTerminatedQuote(const YAML::Mark& mark) const {
    if (mark.pos < 0 || static_cast<std::size_t>(mark.pos) >= text_.size()) return true;
    const char quote = text_[static_cast<std::size_t>(mark.pos)];
    if (quote != '"' && quote != '\'') return true;  // block scalar or an explicit tag first
    for (std::size_t i = static_cast<std::size_t>(mark.pos) + 1; i < text_.size(); ++i) {
      if (quote == '"' && text_[i] == '\\') {
        ++i;
      } else if (text_[i] == quote) {
        if (quote == '\'' && i + 1 < text_.size() && text_[i + 1] == '\'') {
          ++i;  // '' is an escaped single quote
        } else {
          return true;
        }
      }
    }
    return false;
  }

  YamlNode newNode(YamlNode::Kind kind, const YAML::Mark& mark) {
    countNodes(1, mark);
    YamlNode node;
    node.kind = kind;
    node.position = toPosition(mark);
    return node;
  }

  void countNodes(std::size_t count, const YAML::Mark& mark) {
    expanded_nodes_ += count;
    if (expanded_nodes_ <= max_nodes_) return;
    const std::string budget = "at most " + std::to_string(max_nodes_) + " YAML nodes";
    if (used_aliases_)
      throw FatalTreeError{{toPosition(mark), "document too large after alias expansion", currentPath(),
                            budget + " with aliases expanded (nested aliases multiply)"}};
    throw FatalTreeError{{toPosition(mark), "document too large", currentPath(),
                          budget + " (1e6 plus " + std::to_string(kNodesPerBus) + " per bus and " +
                              std::to_string(kNodesPerLine) + " per line allowed by --max-buses and --max-lines)"}};
  }

  // Items of the top-level 'buses' and 'lines' lists, counted as they arrive so that an
  // oversized network is refused before it is built.
  void countElement(const OpenNode& list, Position position) {
    if (stack_.size() != 2 || !stack_[0].pending_key) return;
    const std::string_view key = stack_[0].pending_key->key;
    const bool buses = key == "buses";
    if (!buses && key != "lines") return;
    const std::size_t limit = buses ? limits_.max_buses : limits_.max_lines;
    if (list.items.size() < limit) return;
    const std::string what = buses ? "buses" : "lines";
    throw FatalTreeError{{position, "too many " + what + " (more than " + std::to_string(limit) + ")", std::string(key),
                          "at most " + std::to_string(limit) + " " + what + " (the network size limit; raise it with --max-" +
                              what + ")"}};
  }

  void open(YamlNode::Kind kind, const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor) {
    if (stack_.size() >= kMaxNestingDepth)
      throw FatalTreeError{{toPosition(mark), "nesting too deep", currentPath(),
                            "at most " + std::to_string(kMaxNestingDepth) + " levels of lists and mappings"}};
    const bool standard_tag = tag == "?" || tag == "!" || tag.empty() || tag == "tag:yaml.org,2002:seq" ||
                              tag == "tag:yaml.org,2002:map";
    if (!standard_tag)
      problems_.push_back({toPosition(mark), "unsupported tag '" + tag + "'", currentPath(),
                           "untagged lists and mappings"});
    const YamlNode node = newNode(kind, mark);
    if (spare_.empty()) {
      stack_.emplace_back();
    } else {
      stack_.push_back(std::move(spare_.back()));
      spare_.pop_back();
    }
    OpenNode& entry = stack_.back();
    entry.node = node;
    entry.anchor = anchor;
    entry.pending_key.reset();
    entry.items.clear();
    entry.members.clear();
    entry.keys.clear();
  }

  void close() {
    OpenNode& done = stack_.back();
    YamlNode node = done.node;
    node.items = storage_->copyArray(done.items);
    node.members = storage_->copyArray(done.members);
    const YAML::anchor_t anchor = done.anchor;
    spare_.push_back(std::move(done));
    stack_.pop_back();
    complete(node, anchor);
  }

  // A complete node: the pending key of the open mapping (not kept as a node unless anchored),
  // or a value kept in the storage and attached to its parent.
  void complete(YamlNode& node, YAML::anchor_t anchor) {
    const bool is_key = !stack_.empty() && stack_.back().node.kind == YamlNode::Kind::Mapping &&
                        !stack_.back().pending_key;
    if (is_key && anchor == 0) {
      stack_.back().node.expanded_size += node.expanded_size;
      stack_.back().pending_key = keyOf(node, node.position);
      return;
    }
    node.text = storage_->copyText(node.text);
    const YamlNode* stored = storage_->add(node);
    if (anchor != 0) anchors_[anchor] = stored;
    attachAt(stored, node.position);
  }

  void attachAt(const YamlNode* node, Position position) {
    if (stack_.empty()) {
      if (root_ == nullptr) root_ = node;
      return;
    }
    OpenNode& parent = stack_.back();
    parent.node.expanded_size += node->expanded_size;
    if (parent.node.kind == YamlNode::Kind::Sequence) {
      countElement(parent, position);
      parent.items.push_back(node);
      return;
    }
    if (!parent.pending_key) {
      parent.pending_key = keyOf(*node, position);
      return;
    }
    const PendingKey key = *parent.pending_key;
    parent.pending_key.reset();
    if (!key.usable) return;
    if (const YamlMember* first = findMember(parent, key.key)) {
      problems_.push_back({key.position, "duplicate key '" + std::string(key.key) + "'", currentPathWith(key.key),
                           "each key once per mapping (first given at line " + std::to_string(first->key_position.line) +
                               ", column " + std::to_string(first->key_position.column) + ")"});
      return;
    }
    addMember(parent, {key.key, key.position, node});
  }

  std::string currentPathWith(std::string_view key) const {
    const std::string base = currentPath();
    return base.empty() ? std::string(key) : base + '.' + std::string(key);
  }

  PendingKey keyOf(const YamlNode& node, Position position) {
    if (node.kind != YamlNode::Kind::Scalar) {
      problems_.push_back({position, "a list or mapping used as a mapping key", currentPath(),
                           "keys are plain scalars such as 'pmax' or a bus id"});
      return {"", position, false};
    }
    if (node.scalar_type == ScalarType::Int) return {storage_->copyText(std::to_string(node.int_value)), position, true};
    return {storage_->copyText(node.text), position, true};
  }

  std::string_view text_;
  InputLimits limits_;
  std::size_t max_nodes_;
  std::vector<LocatedProblem>& problems_;
  std::shared_ptr<YamlStorage> storage_;
  std::vector<OpenNode> stack_;
  std::vector<OpenNode> spare_;
  std::map<YAML::anchor_t, const YamlNode*> anchors_;
  const YamlNode* root_ = nullptr;
  std::size_t expanded_nodes_ = 0;
  bool used_aliases_ = false;
};

// Detects a second document without building it.
class DocumentProbe final : public YAML::EventHandler {
 public:
  struct Found {
    YAML::Mark mark;
  };
  void OnDocumentStart(const YAML::Mark& mark) override { throw Found{mark}; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

// yaml-cpp's messages are terse; say what usually causes them.
std::string syntaxHint(const std::string& message) {
  static constexpr std::pair<std::string_view, std::string_view> kHints[] = {
      {"illegal map value", "well-formed YAML: a ':' is not allowed here (check this line's indentation)"},
      {"illegal block entry", "well-formed YAML: a '- ' entry is not allowed here (an unclosed '{' or '[' above, or wrong indentation)"},
      {"end of map flow not found", "a '}' closing the '{' mapping"},
      {"end of sequence flow not found", "a ']' closing the '[' list"},
      {"end of map not found", "a complete mapping (check the indentation)"},
      {"end of sequence not found", "a complete list (check the indentation)"},
      {"illegal tab when looking for indentation", "indentation with spaces only (YAML forbids tabs)"},
      {"illegal EOF in scalar", "a closing quote"},
      {"the referenced anchor is not defined", "an alias '*name' refers to an anchor '&name' defined before it"},
      {"illegal flow end", "a ']' or '}' only where a list or mapping is open"},
      {"unknown escape character", "a valid escape in double quotes (\\n, \\t, \\\\, \\\" ...) or single quotes"},
  };
  for (const auto& [prefix, hint] : kHints)
    if (message.starts_with(prefix)) return std::string(hint);
  return "well-formed YAML";
}

LocatedProblem syntaxProblem(const YAML::Exception& e, const std::string& path) {
  return {toPosition(e.mark), "YAML syntax error: " + e.msg, path, syntaxHint(e.msg)};
}

// The tree from the plain reader, when the text is in its subset and the tree has no problem
// at all: every diagnostic (and every limit) is then yaml-cpp's path's own.
std::optional<YamlTree> readPlainTree(std::string_view text, const InputLimits& limits) {
  YamlTree tree;
  TreeBuilder builder(text, limits, tree.problems);
  try {
    if (!readPlainYaml(text, builder)) return std::nullopt;
  } catch (const FatalTreeError&) {
    return std::nullopt;
  }
  if (!tree.problems.empty() || builder.root() == nullptr) return std::nullopt;
  tree.root = builder.root();
  tree.storage = builder.storage();
  return tree;
}

}  // namespace

YamlStorage::YamlStorage(std::size_t text_size)
    // About 12 bytes of nodes, arrays and text per byte of input; the arena grows from there.
    : arena_(std::max<std::size_t>(4096, text_size * 4), &hugePageResource()) {}

std::string_view YamlStorage::copyText(std::string_view text) {
  if (text.empty()) return {};
  char* copy = static_cast<char*>(arena_.allocate(text.size(), 1));
  std::copy(text.begin(), text.end(), copy);
  return {copy, text.size()};
}

const YamlNode* YamlStorage::add(const YamlNode& node) {
  void* place = arena_.allocate(sizeof(YamlNode), alignof(YamlNode));
  return new (place) YamlNode(node);
}

YamlTree parseYamlTree(std::string_view text, const InputLimits& limits, YamlReading reading) {
  if (reading == YamlReading::PlainFirst)
    if (std::optional<YamlTree> plain = readPlainTree(text, limits)) return std::move(*plain);
  YamlTree tree;
  std::istringstream input{std::string(text)};
  try {
    YAML::Parser parser(input);
    TreeBuilder builder(text, limits, tree.problems);
    bool has_document = false;
    try {
      has_document = parser.HandleNextDocument(builder);
    } catch (const YAML::Exception& e) {
      tree.problems.push_back(syntaxProblem(e, builder.currentPath()));
      return tree;
    } catch (const FatalTreeError& e) {
      tree.problems.push_back(e.problem);
      return tree;
    }
    if (!has_document || builder.root() == nullptr) {
      tree.problems.push_back({{1, 1}, "the file holds no YAML document", "", "a network description (SPEC §10)"});
      return tree;
    }
    tree.root = builder.root();
    tree.storage = builder.storage();
    DocumentProbe probe;
    try {
      (void)parser.HandleNextDocument(probe);
    } catch (const DocumentProbe::Found& found) {
      tree.problems.push_back({toPosition(found.mark), "a second YAML document", "",
                               "one document per file: remove the '---' and what follows"});
    } catch (const YAML::Exception& e) {
      tree.problems.push_back(syntaxProblem(e, ""));
    }
  } catch (const std::exception& e) {
    tree.problems.push_back({{1, 1}, std::string("cannot read the YAML text: ") + e.what(), "", "well-formed YAML"});
    tree.root = nullptr;
  }
  return tree;
}

std::string describeValue(const YamlNode& node) {
  switch (node.kind) {
    case YamlNode::Kind::Sequence: return "a list";
    case YamlNode::Kind::Mapping: return "a mapping";
    case YamlNode::Kind::Scalar: break;
  }
  constexpr std::size_t kShown = 40;
  const std::string shown =
      node.text.size() > kShown ? std::string(node.text.substr(0, kShown)) + "..." : std::string(node.text);
  switch (node.scalar_type) {
    case ScalarType::Null: return "nothing (null)";
    case ScalarType::Bool: return "boolean " + shown;
    case ScalarType::Int: return "integer " + shown;
    case ScalarType::Float: return "number " + shown;
    case ScalarType::String: return "string \"" + shown + "\"";
  }
  return shown;
}

}  // namespace cedplan::io::detail
