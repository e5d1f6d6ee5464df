#pragma once
// "did you mean ...?" for a misspelt command, option or INI key.
#include <string>
#include <string_view>
#include <vector>

namespace octometric::app {

/// Of `names`, the one nearest to `word` by edit distance (insertions, deletions,
/// substitutions and swaps of neighbours), compared whole and, for a word without a
/// stage (`h-min`), with the part after each name's dot (`octree.h-min`); the first of
/// equals wins. Empty when none is within about a quarter of the word's length.
std::string nearest_name(std::string_view word, const std::vector<std::string>& names);

/// " (did you mean PREFIX<nearest>?)", or empty when no name is near.
std::string did_you_mean(std::string_view word, const std::vector<std::string>& names,
                         std::string_view prefix = "");

}  // namespace octometric::app
