#include "io/matpower_import_support.hpp"

#include <fstream>
#include <system_error>

#include "io/input_limits.hpp"
#include "cedplan/io/network_yaml_writer.hpp"

namespace cedplan::io::detail {

namespace {

[[noreturn]] void unreadable(const std::string& file, std::string what, std::string expected) {
  throw InputError({Diagnostic{file, 0, 0, std::move(what), "", std::move(expected)}});
}

}  // namespace

std::string readSourceFile(const std::filesystem::path& path, std::size_t max_bytes) {
  const std::string file = path.string();
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) unreadable(file, "cannot open the file: no such file", "a readable file");
  if (std::filesystem::is_directory(status)) unreadable(file, "cannot read the file: it is a directory", "a file");
  std::ifstream input(path, std::ios::binary);
  if (!input) unreadable(file, "cannot open the file", "a readable file");
  std::string text;
  std::vector<char> buffer(1 << 16);
  while (input && text.size() <= max_bytes) {
    input.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    text.append(buffer.data(), static_cast<std::size_t>(input.gcount()));
  }
  if (input.bad()) unreadable(file, "cannot read the file: I/O error", "a readable file");
  if (text.size() > max_bytes) {
    unreadable(file, "file too large",
               "at most " + std::to_string(max_bytes) + " bytes (the input size limit; raise it with --max-input-size)");
  }
  return text;
}

ImportResult finishImport(ConvertedNetwork converted, const std::vector<std::string>& source) {
  NetworkYamlAnnotations annotations;
  annotations.header = source;
  annotations.header.push_back("");
  annotations.header.push_back("Conventions and defaults applied (docs/import.md):");
  for (const std::string& c : converted.conventions) annotations.header.push_back("  - " + c);
  if (!converted.notes.empty()) {
    annotations.header.push_back("");
    annotations.header.push_back("Notes:");
    for (const ImportNote& n : converted.notes) {
      annotations.header.push_back(std::string("  - ") + (n.level == ImportNote::Level::Warning ? "warning: " : "") +
                                   n.text);
    }
  }
  annotations.bus_comments = std::move(converted.bus_comments);
  annotations.line_comments = std::move(converted.line_comments);
  ImportResult result;
  result.yaml = writeNetworkYaml(converted.network, annotations);
  result.notes = std::move(converted.notes);
  result.summary = std::move(converted.summary);
  return result;
}

ImportResult guardedImport(const std::string& display_name, const ImportOptions& options,
                           const std::function<ImportResult()>& work) {
  ImportResult result;
  result.errors = checkImportOptions(options);
  if (!result.errors.empty()) return result;
  try {
    result = work();
    // What is written must load again: the network size limits of every input.
    const ImportSummary& s = result.summary;
    if (result.ok() && (s.buses > options.limits.max_buses || s.lines > options.limits.max_lines)) {
      const bool buses = s.buses > options.limits.max_buses;
      result.errors.push_back({display_name, 0, 0,
                               "the imported network has " + std::to_string(buses ? s.buses : s.lines) +
                                   (buses ? " buses" : " lines"),
                               "", "at most " + std::to_string(buses ? options.limits.max_buses : options.limits.max_lines) +
                                       (buses ? " buses (raise it with --max-buses)" : " lines (raise it with --max-lines)")});
      result.yaml.clear();
    }
    return result;
  } catch (const InputError& e) {
    result.errors = e.diagnostics();
  } catch (const std::exception& e) {
    result.errors.push_back({display_name, 0, 0, std::string("import failed: ") + e.what(), "", "a readable source"});
  }
  return result;
}

}  // namespace cedplan::io::detail
