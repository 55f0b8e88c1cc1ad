#include "batch_file.hpp"

#include <array>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <type_traits>

#include "cedplan/model/enum_names.hpp"
#include "cedplan/model/options.hpp"
#include "cli_support.hpp"

namespace cedplan::cli {

namespace {

using json = nlohmann::ordered_json;

// Option values as JSON, in forEachOption order.
struct OptionsToJson {
  json* out;
  template <typename T>
  void operator()(const OptionInfo& info, const T& value) const {
    if (std::string(info.name) == "threads") return;  // the work is split, the result is the same
    (*out)[info.name] = valueJson(value);
  }
  template <typename T>
  static json valueJson(const T& value) {
    if constexpr (option_detail::IsOptional<T>::value) {
      return value ? valueJson(*value) : json(nullptr);
    } else if constexpr (NamedEnum<T>) {
      return toString(value);
    } else if constexpr (std::is_floating_point_v<T>) {
      return optionValueText(value);  // shortest round-trip text, also for inf
    } else {
      return value;
    }
  }
};

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

std::string contentHash(const std::string& bytes) {
  std::uint64_t hash = 14695981039346656037ULL;  // FNV-1a offset basis and prime (64 bit)
  for (const unsigned char byte : bytes) {
    hash ^= byte;
    hash *= 1099511628211ULL;
  }
  std::array<char, 17> hex{};
  for (int i = 15; i >= 0; --i, hash >>= 4) hex[static_cast<std::size_t>(i)] = "0123456789abcdef"[hash & 0xF];
  return "fnv1a64:" + std::string(hex.data(), 16);
}

std::string fileContentHash(const std::string& path, const InputLimits& limits) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  std::string bytes;
  std::array<char, 65536> buffer{};
  while (bytes.size() <= limits.max_bytes && in.read(buffer.data(), buffer.size()).gcount() > 0)
    bytes.append(buffer.data(), static_cast<std::size_t>(in.gcount()));
  if (bytes.size() > limits.max_bytes + 1) bytes.resize(limits.max_bytes + 1);
  return contentHash(bytes);
}

std::string batchHeaderLine(const DesignOptions& design, const InputLimits& limits,
                            bool allow_outside_range) {
  json options = json::object();
  DesignOptions::forEachOption(design, OptionsToJson{&options});
  options["max_input_size"] = limits.max_bytes;
  options["max_buses"] = limits.max_buses;
  options["max_lines"] = limits.max_lines;
  if (allow_outside_range) options["allow_outside_range"] = true;
  json header;
  header["cedplan_batch"] = kBatchFormatVersion;
  header["options_digest"] = contentHash(options.dump());
  header["options"] = std::move(options);
  return header.dump() + "\n";
}

BatchOutputFile readBatchOutput(const std::string& path) {
  BatchOutputFile file;
  const std::string text = readAll(path);
  if (text.empty()) return file;
  const std::size_t first_end = text.find('\n');
  const json header =
      first_end == std::string::npos ? json() : json::parse(text.substr(0, first_end), nullptr, false);
  if (!header.is_object() || !header.contains("cedplan_batch"))
    throw UsageError("-o " + path +
                     ": exists and is not the output of `cedplan batch` (its first line is not a "
                     "{\"cedplan_batch\": ...} header); nothing was changed: give a new file, or remove this one");
  if (header["cedplan_batch"] != kBatchFormatVersion || !header.contains("options_digest"))
    throw UsageError("-o " + path + ": a batch output of another format (" + header["cedplan_batch"].dump() +
                     ", this cedplan writes " + std::to_string(kBatchFormatVersion) + "); give a new file");
  file.exists = true;
  file.header = header;
  file.header_line = text.substr(0, first_end + 1);
  std::size_t start = first_end + 1;
  for (std::size_t end; (end = text.find('\n', start)) != std::string::npos; start = end + 1)
    file.rows.push_back(text.substr(start, end + 1 - start));
  file.partial_last_line = start != text.size();
  return file;
}

}  // namespace cedplan::cli
