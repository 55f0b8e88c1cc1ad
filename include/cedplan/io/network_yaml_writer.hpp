#pragma once
// Network -> network file text, format version 1 (SPEC §10, docs/file-format.md), one flow
// mapping per bus and line, optional comments. Reading the text back with parseNetwork gives
// the same network: numbers are written in their shortest round-trip form, ids that would not
// read back as the same text are quoted, keys equal to the loader's default are omitted
// (V = 1, G = 0, line id "<from>-<to>").
// Precondition: every number except an infinite bus's generation range is finite.
#include <string>
#include <vector>

#include "cedplan/model/network.hpp"

namespace cedplan::io {

struct NetworkYamlAnnotations {
  std::vector<std::string> header;         // comment lines before `cedplan: 1` ("# " is added)
  std::vector<std::string> bus_comments;   // per bus, "" for none; may be shorter than the buses
  std::vector<std::string> line_comments;  // per line, likewise
};

[[nodiscard]] std::string writeNetworkYaml(const Network& network, const NetworkYamlAnnotations& annotations = {});

}  // namespace cedplan::io
