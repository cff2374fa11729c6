#pragma once
// Private to the loaders (not installed): names and messages that come from a file's bytes must be
// valid UTF-8 (Python decodes every std::string it is handed, and refuses what is not).

#include <string>

namespace directik::detail {

// The well-formed UTF-8 byte sequences (Unicode Table 3-7): per range of lead bytes, the
// sequence length and the range of the second byte (further bytes are 80..BF). This excludes
// overlong forms, surrogates and code points above U+10FFFF, as Python's decoder does.
struct Utf8Lead {
  unsigned char first_lo, first_hi;
  std::size_t length;
  unsigned char second_lo, second_hi;
};
inline constexpr Utf8Lead kUtf8Leads[] = {
    {0xC2, 0xDF, 2, 0x80, 0xBF}, {0xE0, 0xE0, 3, 0xA0, 0xBF}, {0xE1, 0xEC, 3, 0x80, 0xBF},
    {0xED, 0xED, 3, 0x80, 0x9F}, {0xEE, 0xEF, 3, 0x80, 0xBF}, {0xF0, 0xF0, 4, 0x90, 0xBF},
    {0xF1, 0xF3, 4, 0x80, 0xBF}, {0xF4, 0xF4, 4, 0x80, 0x8F},
};

// Length of the well-formed UTF-8 sequence starting at s[i], or 0 when the bytes there are not one.
inline std::size_t utf8_sequence_length(const std::string& s, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[i + k]); };
  if (byte(0) < 0x80) return 1;
  for (const Utf8Lead& lead : kUtf8Leads) {
    if (byte(0) < lead.first_lo || byte(0) > lead.first_hi) continue;
    if (i + lead.length > s.size() || byte(1) < lead.second_lo || byte(1) > lead.second_hi) return 0;
    for (std::size_t k = 2; k < lead.length; ++k) {
      if ((byte(k) & 0xC0) != 0x80) return 0;
    }
    return lead.length;
  }
  return 0;
}

// True when every byte of s belongs to a valid UTF-8 sequence.
inline bool is_valid_utf8(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t len = utf8_sequence_length(s, i);
    if (len == 0) return false;
    i += len;
  }
  return true;
}

// The message with every byte that is not part of a valid UTF-8 sequence replaced by '?' (a file's
// bytes quoted in a message must not make the message itself undecodable).
inline std::string valid_utf8(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t len = utf8_sequence_length(s, i);
    if (len > 0) {
      out.append(s, i, len);
      i += len;
    } else {
      out += '?';
      ++i;
    }
  }
  return out;
}

}  // namespace directik::detail
