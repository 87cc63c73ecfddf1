#include "render/plot/rich_text.h"

#include <algorithm>

namespace hopperflow::render::plot {

std::size_t utf8_length(std::string_view s, std::size_t i) {
  auto c = static_cast<unsigned char>(s[i]);
  std::size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 1;
  return std::min(n, s.size() - i);
}

std::vector<TextRun> parse_rich_text(std::string_view s) {
  std::vector<TextRun> runs;
  auto append = [&](std::string_view piece, int level) {
    if (piece.empty()) return;
    if (!runs.empty() && runs.back().level == level)
      runs.back().text += piece;
    else
      runs.push_back({std::string(piece), level});
  };
  std::size_t i = 0;
  while (i < s.size()) {
    char c = s[i];
    if (c == '\\' && i + 1 < s.size() && (s[i + 1] == '_' || s[i + 1] == '^')) {
      append(s.substr(i + 1, 1), 0);
      i += 2;
    } else if ((c == '_' || c == '^') && i + 1 < s.size()) {
      int level = c == '^' ? 1 : -1;
      if (s[i + 1] == '{') {
        std::size_t close = s.find('}', i + 2);
        if (close == std::string_view::npos) close = s.size();
        append(s.substr(i + 2, close - i - 2), level);
        i = close + 1;
      } else {
        std::size_t n = utf8_length(s, i + 1);
        append(s.substr(i + 1, n), level);
        i += 1 + n;
      }
    } else {
      std::size_t n = utf8_length(s, i);
      append(s.substr(i, n), 0);
      i += n;
    }
  }
  return runs;
}

std::string escape_rich_text(std::string_view plain) {
  std::string out;
  for (char c : plain) {
    if (c == '_' || c == '^') out += '\\';
    out += c;
  }
  return out;
}

std::string plain_text(std::string_view markup) {
  std::string out;
  for (const auto& run : parse_rich_text(markup)) out += run.text;
  return out;
}

}  // namespace hopperflow::render::plot
