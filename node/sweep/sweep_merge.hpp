#pragma once
// `disnode sweep --merge DIR... --out DIR`: the parts of a sharded sweep, each checked against its
// own sweep.json, joined in grid order into the files one unsharded run would have written.

#include <filesystem>
#include <vector>

namespace disnode::node {

// Checks every part and writes results.csv, timeline.csv, sweep.json (and live.csv) into `out`.
// A part is refused with a UsageError naming its file (and line) when its sweep.json lacks a key
// or holds one of the wrong type, is of another sweep (another scenario, hash, duration, grid...),
// when the parts do not hold every configuration once, or when one of its CSV files is not a
// regular file of bounded size or does not hold exactly its configurations' rows. Nothing is
// written under a final name until every part has been checked.
void merge_parts(const std::vector<std::filesystem::path>& parts, const std::filesystem::path& out);

}  // namespace disnode::node
