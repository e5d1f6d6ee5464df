#include "suggest.hpp"

#include <algorithm>
#include <cstddef>

namespace octometric::app {
namespace {

// Optimal-string-alignment distance: Levenshtein plus a swap of two neighbours as one edit.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::size_t> d((n + 1) * (m + 1));
  auto at = [m, &d](std::size_t i, std::size_t j) -> std::size_t& { return d[i * (m + 1) + j]; };
  for (std::size_t i = 0; i <= n; ++i) at(i, 0) = i;
  for (std::size_t j = 0; j <= m; ++j) at(0, j) = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      at(i, j) = std::min({at(i - 1, j) + 1, at(i, j - 1) + 1, at(i - 1, j - 1) + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        at(i, j) = std::min(at(i, j), at(i - 2, j - 2) + 1);
    }
  return at(n, m);
}

}  // namespace

std::string nearest_name(std::string_view word, const std::vector<std::string>& names) {
  const std::size_t allowed = std::clamp<std::size_t>(word.size() / 4, 1, 3);
  const bool staged = word.find('.') != std::string_view::npos;
  std::string best;
  std::size_t best_distance = allowed + 1;
  for (const auto& name : names) {
    std::size_t distance = edit_distance(word, name);
    if (const auto dot = name.find('.'); !staged && dot != std::string::npos)
      distance = std::min(distance, edit_distance(word, std::string_view(name).substr(dot + 1)));
    if (distance < best_distance) {
      best = name;
      best_distance = distance;
    }
  }
  return best;
}

std::string did_you_mean(std::string_view word, const std::vector<std::string>& names,
                         std::string_view prefix) {
  const std::string name = nearest_name(word, names);
  return name.empty() ? "" : " (did you mean " + std::string(prefix) + name + "?)";
}

}  // namespace octometric::app
