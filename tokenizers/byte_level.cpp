#include "tokenizers/byte_level.h"

#include <array>

namespace rynn::tok {
namespace {

void append_utf8(uint32_t cp, std::string* s) {
  if (cp < 0x80) {
    s->push_back(char(cp));
  } else if (cp < 0x800) {
    s->push_back(char(0xC0 | (cp >> 6)));
    s->push_back(char(0x80 | (cp & 0x3F)));
  } else {
    s->push_back(char(0xE0 | (cp >> 12)));
    s->push_back(char(0x80 | ((cp >> 6) & 0x3F)));
    s->push_back(char(0x80 | (cp & 0x3F)));
  }
}

struct Table {
  std::array<std::string, 256> to_uni;
  std::array<int, 0x200> from_uni;  // code point -> byte, -1 if unmapped (all mapped points < 0x200)
  Table() {
    from_uni.fill(-1);
    int extra = 0;
    for (int b = 0; b < 256; ++b) {
      bool printable = (b >= '!' && b <= '~') || (b >= 0xA1 && b <= 0xAC) || (b >= 0xAE && b <= 0xFF);
      uint32_t cp = printable ? uint32_t(b) : uint32_t(256 + extra++);
      append_utf8(cp, &to_uni[b]);
      from_uni[cp] = b;
    }
  }
};

const Table& table() {
  static const Table t;
  return t;
}

bool is_space(uint8_t c) { return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r'; }
bool is_letter(uint8_t c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c >= 0x80; }
bool is_digit(uint8_t c) { return c >= '0' && c <= '9'; }
bool is_other(uint8_t c) { return !is_space(c) && !is_letter(c) && !is_digit(c); }

}  // namespace

const std::string& byte_to_unicode(uint8_t b) { return table().to_uni[b]; }

std::string bytes_to_unicode(std::string_view raw) {
  std::string out;
  out.reserve(raw.size() * 2);
  for (char c : raw) out += table().to_uni[uint8_t(c)];
  return out;
}

bool unicode_to_bytes(std::string_view s, std::string* out) {
  out->clear();
  size_t i = 0;
  while (i < s.size()) {
    uint8_t c = uint8_t(s[i]);
    uint32_t cp;
    if (c < 0x80) {
      cp = c;
      i += 1;
    } else if ((c & 0xE0) == 0xC0 && i + 1 < s.size() && (uint8_t(s[i + 1]) & 0xC0) == 0x80) {
      cp = (uint32_t(c & 0x1F) << 6) | (uint8_t(s[i + 1]) & 0x3F);
      i += 2;
    } else {
      return false;  // 3/4-byte sequences are outside the table
    }
    if (cp >= table().from_uni.size() || table().from_uni[cp] < 0) return false;
    out->push_back(char(table().from_uni[cp]));
  }
  return true;
}

std::vector<std::string_view> split_gpt2(std::string_view text) {
  std::vector<std::string_view> out;
  const size_t n = text.size();
  auto at = [&](size_t i) { return uint8_t(text[i]); };
  size_t i = 0;
  while (i < n) {
    size_t start = i;
    // Contractions: 's 't 're 've 'm 'll 'd (case-sensitive, as GPT-2).
    if (at(i) == '\'' && i + 1 < n) {
      char a = text[i + 1];
      size_t len = 0;
      if (a == 's' || a == 't' || a == 'm' || a == 'd') len = 2;
      else if (i + 2 < n && ((a == 'r' && text[i + 2] == 'e') || (a == 'v' && text[i + 2] == 'e') ||
                             (a == 'l' && text[i + 2] == 'l')))
        len = 3;
      if (len) {
        out.push_back(text.substr(i, len));
        i += len;
        continue;
      }
    }
    // ` ?X+` for X in letters, digits, other.
    size_t j = i + ((at(i) == ' ' && i + 1 < n) ? 1 : 0);
    bool (*cls)(uint8_t) = nullptr;
    if (j < n) {
      if (is_letter(at(j))) cls = is_letter;
      else if (is_digit(at(j))) cls = is_digit;
      else if (is_other(at(j))) cls = is_other;
    }
    if (cls) {
      while (j < n && cls(at(j))) ++j;
      out.push_back(text.substr(start, j - start));
      i = j;
      continue;
    }
    // Whitespace run: `\s+(?!\S)` keeps the last space for the next word when one follows; else `\s+`.
    size_t k = i;
    while (k < n && is_space(at(k))) ++k;
    size_t len = k - i;
    if (k < n && len > 1) len -= 1;  // leave one whitespace char before the following non-space
    out.push_back(text.substr(i, len));
    i += len;
  }
  return out;
}

}  // namespace rynn::tok
