#pragma once
// An exercise file written again for another process to load from anywhere, as `disnode sweep
// --live` hands each configuration to the `disnode run` child it starts. The file is rewritten
// rather than made from a loaded Exercise, which holds the parsed aircraft data (not the files
// they came from) and SI units (not the file's degrees), so that every number the file gives
// reaches the child bit for bit.

#include <filesystem>
#include <optional>
#include <string>

#include "config/exercise.hpp"
#include "dynamics/dead_reckoning.hpp"

namespace disnode::config {

// The exercise file `source` as TOML text: every path it names absolute, its [sweep] table left
// out, its [network] table `network` (every key), and, when dr_algorithm is given, every
// aircraft's own dr_algorithm replaced by it. load_exercise of the text gives the exercise of
// `source` with those changes. Throws ParseError when `source` does not parse.
std::string rewritten_exercise(const std::filesystem::path& source, const NetworkSettings& network,
                               std::optional<dyn::DrAlgorithm> dr_algorithm);

}  // namespace disnode::config
