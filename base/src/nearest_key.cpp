// NearestKey (archive.hpp): the "did you mean" of an unknown key.
#include <algorithm>
#include <cctype>
#include <string>
#include <vector>

#include "isim/base/archive.hpp"

namespace isim {

namespace {

// Optimal string alignment distance (Damerau-Levenshtein without repeated edits of a substring).
std::size_t EditDistance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[n][m];
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

std::string NearestKey(const std::string& key, const std::vector<std::string>& known) {
  const std::size_t allowed = std::max<std::size_t>(1, key.size() / 3);
  std::string best;
  std::size_t best_d = allowed + 1;
  for (const std::string& k : known) {
    const std::size_t d = EditDistance(Lower(key), Lower(k));
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  return best_d <= allowed ? best : "";
}

}  // namespace isim
