#pragma once
// Resource limits of the network loader, so that a hostile or broken file fails fast with a
// clear message instead of exhausting time or memory. The CLI sets them from --max-input-size,
// --max-buses and --max-lines (docs/reliability.md).
#include <cstddef>

namespace cedplan {

struct InputLimits {
  // Largest file accepted; network files are kilobytes, 64 MiB leaves room for generated ones.
  std::size_t max_bytes = std::size_t{64} << 20;
  // Buses and lines per file: the loader needs about 2.8 KB of memory per bus or line (YAML
  // tree, JSON copy, path index), so 1e5 buses and 2e5 lines stay below 1 GB.
  std::size_t max_buses = 100'000;
  std::size_t max_lines = 200'000;
};

}  // namespace cedplan
