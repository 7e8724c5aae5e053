#pragma once
/// Structure-aware random mutations of CommonRoad XML text, shared by the bounded fuzz test
/// (tests/traffic/test_commonroad_fuzz.cpp) and the time-budgeted fuzz driver
/// (bench/fuzz_commonroad.cpp): byte flips, deletions, truncation, duplicated and removed
/// elements, hostile numbers, ids and references, stray markup.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <string_view>

namespace safeset::traffic::testing {

class CommonRoadMutator {
 public:
  explicit CommonRoadMutator(std::uint64_t seed) : rng_(seed) {}

  /// `text` with 1 to `max_mutations` random mutations applied.
  std::string mutate(std::string text, int max_mutations = 4) {
    const int count = 1 + static_cast<int>(below(static_cast<std::size_t>(std::max(1, max_mutations))));
    for (int i = 0; i < count; ++i) mutateOnce(text);
    return text;
  }

 private:
  std::mt19937_64 rng_;

  std::size_t below(std::size_t n) { return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_); }
  template <std::size_t N>
  const char* pick(const std::array<const char*, N>& options) {
    return options[below(N)];
  }

  /// Start of a random element (`<name`), or npos.
  std::size_t randomTagStart(const std::string& text) {
    for (int attempt = 0; attempt < 16 && !text.empty(); ++attempt) {
      const std::size_t p = text.find('<', below(text.size()));
      if (p != std::string::npos && p + 1 < text.size() && text[p + 1] != '/' && text[p + 1] != '?' &&
          text[p + 1] != '!')
        return p;
    }
    return std::string::npos;
  }
  /// [start, end) of the element starting at `start`, approximately (first matching end tag).
  std::size_t elementEnd(const std::string& text, std::size_t start) {
    std::size_t name_end = start + 1;
    while (name_end < text.size() && text[name_end] != ' ' && text[name_end] != '>' && text[name_end] != '/' &&
           text[name_end] != '\n')
      ++name_end;
    const std::string name = text.substr(start + 1, name_end - start - 1);
    const std::size_t close = text.find('>', name_end);
    if (close == std::string::npos) return std::string::npos;
    if (text[close - 1] == '/') return close + 1;
    const std::size_t end_tag = text.find("</" + name + ">", close);
    return end_tag == std::string::npos ? std::string::npos : end_tag + name.size() + 3;
  }

  void mutateOnce(std::string& text) {
    static constexpr std::array<const char*, 14> kNumbers = {
        "nan", "inf", "-inf", "1e999", "-1e999", "1e-400", "-0", "99999999999999999999", "", "0x1p3", "+-1", "0",
        "-2147483649", "1.5.5"};
    static constexpr std::array<const char*, 12> kIds = {"0", "-1", "1", "2147483647", "2147483648", "-2147483648",
                                                         "", "x", "1.5", "534", "30622", "490"};
    static constexpr std::array<const char*, 20> kMarkup = {
        "<lanelet id=\"7\"/>", "<exact>", "</state>", "<successor ref=\"-1\"/>", "<!--", "<![CDATA[1]]>", "&amp;",
        "&#0;", "<?xml version=\"1.0\"?>", "<point><x>1</x></point>", "<intervalStart>1</intervalStart>",
        "<trajectory/>", "<shape/>", "<foo>", "\"", "<", ">", "<obstacle id=\"1\"/>", "<trafficSignRef ref=\"1\"/>",
        "<dynamicObstacle id=\"5\"><type>car</type></dynamicObstacle>"};
    if (text.empty()) {
      text = pick(kMarkup);
      return;
    }
    switch (below(11)) {
      case 0: {  // flip a bit
        text[below(text.size())] ^= static_cast<char>(1u << below(8));
        break;
      }
      case 1: {  // a random byte
        text[below(text.size())] = static_cast<char>(below(256));
        break;
      }
      case 2: {  // delete a range
        const std::size_t p = below(text.size());
        text.erase(p, 1 + below(64));
        break;
      }
      case 3: {  // truncate
        text.resize(below(text.size()));
        break;
      }
      case 4:
      case 5: {  // duplicate or remove an element
        const std::size_t start = randomTagStart(text);
        if (start == std::string::npos) break;
        const std::size_t end = elementEnd(text, start);
        if (end == std::string::npos) break;
        if (below(2) == 0)
          text.insert(end, text.substr(start, end - start));
        else
          text.erase(start, end - start);
        break;
      }
      case 6: {  // replace a number by a hostile one
        std::size_t p = below(text.size());
        while (p < text.size() && (text[p] < '0' || text[p] > '9')) ++p;
        if (p == text.size()) break;
        std::size_t q = p;
        while (q < text.size() && ((text[q] >= '0' && text[q] <= '9') || text[q] == '.' || text[q] == '-')) ++q;
        while (p > 0 && (text[p - 1] == '-' || text[p - 1] == '.')) --p;
        text.replace(p, q - p, pick(kNumbers));
        break;
      }
      case 7: {  // replace an id or a reference
        const char* key = below(2) == 0 ? "ref=\"" : "id=\"";
        const std::size_t p = text.find(key, below(text.size()));
        if (p == std::string::npos) break;
        const std::size_t v = p + std::string_view(key).size();
        const std::size_t e = text.find('"', v);
        if (e == std::string::npos) break;
        text.replace(v, e - v, pick(kIds));
        break;
      }
      case 8: {  // insert markup
        text.insert(below(text.size() + 1), pick(kMarkup));
        break;
      }
      case 9: {  // copy a chunk elsewhere
        const std::size_t p = below(text.size());
        const std::string chunk = text.substr(p, 1 + below(256));
        text.insert(below(text.size() + 1), chunk);
        break;
      }
      default: {  // swap two element names, e.g. <x> and <y>, or rename one
        const std::size_t start = randomTagStart(text);
        if (start == std::string::npos) break;
        static constexpr std::array<const char*, 10> kNames = {"x", "y", "exact", "lanelet", "state", "time",
                                                               "position", "shape", "rectangle", "successor"};
        std::size_t name_end = start + 1;
        while (name_end < text.size() && text[name_end] != ' ' && text[name_end] != '>' && text[name_end] != '/')
          ++name_end;
        text.replace(start + 1, name_end - start - 1, pick(kNames));
        break;
      }
    }
  }
};

}  // namespace safeset::traffic::testing
