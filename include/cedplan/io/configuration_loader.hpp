#pragma once
#include <filesystem>
#include <variant>
#include <vector>

#include "cedplan/io/diagnostic.hpp"
#include "cedplan/io/input_limits.hpp"
#include "cedplan/model/network.hpp"
#include "cedplan/model/control_configuration.hpp"

namespace cedplan {

// A deployed configuration read back from `cedplan design -o CFG.json` (or the `configuration`
// of a `cedplan run` report), resolved against the network it was designed for.
struct ConfigurationLoad {
  std::variant<ControlConfiguration, std::vector<Diagnostic>> value;
  [[nodiscard]] bool ok() const { return value.index() == 0; }
};

// The file is read up to limits.max_bytes (a FIFO or device is not read without end); a number
// beyond the range of a double (1e400) is a located problem of the file, like any invalid JSON.
[[nodiscard]] ConfigurationLoad readConfigurationFile(const std::filesystem::path& path, const Network& network,
                                                      const InputLimits& limits = {});

// Throws InputError with every problem found.
[[nodiscard]] ControlConfiguration loadConfiguration(const std::filesystem::path& path, const Network& network,
                                                     const InputLimits& limits = {});

}  // namespace cedplan
