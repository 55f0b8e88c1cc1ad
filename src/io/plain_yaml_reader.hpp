#pragma once
// A fast reader for the plain subset of YAML that network files are written in (cedplan's own
// writer, `generate`, `import`): block mappings and sequences by indentation, one-line flow
// mappings and lists, plain scalars and quoted scalars without escapes, full-line comments.
// It emits the events yaml-cpp's parser would emit for the same text, with the same marks,
// roughly 20 times faster. Anything else (anchors, tags, escapes, multi-line scalars, trailing
// comments, tabs, non-ASCII bytes, documents markers, null scalars, any syntax error) makes it
// stop and say so: the caller then reads the text with yaml-cpp, whose diagnostics are kept.
#include <string_view>

#include <yaml-cpp/eventhandler.h>

namespace cedplan::io::detail {

// True when the whole of `text` was one document of the subset and every event was emitted
// (OnDocumentStart ... OnDocumentEnd). False as soon as the text leaves the subset: the events
// emitted so far are then to be discarded. Exceptions thrown by `handler` pass through.
[[nodiscard]] bool readPlainYaml(std::string_view text, YAML::EventHandler& handler);

}  // namespace cedplan::io::detail
