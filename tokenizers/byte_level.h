#pragma once
// Byte-level text handling shared by the BPE tokenizer.
//
// Byte <-> unicode: GPT-2's reversible table, as in Hugging Face `ByteLevel`. Printable bytes
// ('!'..'~', 0xA1..0xAC, 0xAE..0xFF) map to the code point of the same value; the other 68 bytes
// map to U+0100, U+0101, ... in byte order (so ' ' -> 'Ġ' U+0120, '\n' -> 'Ċ' U+010A). The table only
// serves to store byte strings as JSON keys (tokenizer.json vocab and merges); inside rynn a token is
// its raw byte string, so any byte sequence (including invalid UTF-8) is representable.
//
// Pre-tokenisation: splits a byte string into chunks the way GPT-2's pattern
//   's|'t|'re|'ve|'m|'ll|'d| ?\p{L}+| ?\p{N}+| ?[^\s\p{L}\p{N}]+|\s+(?!\S)|\s+
// does, with ASCII classes: letters are A-Za-z plus every byte >= 0x80 (so all non-ASCII text,
// valid or not, counts as letters), digits are 0-9, whitespace is " \t\n\v\f\r". For ASCII text this
// equals the Hugging Face ByteLevel(use_regex=true) split; for non-ASCII punctuation or digits
// (e.g. emoji, '€', '٣') it can differ. Chunks concatenate back to the input exactly.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace rynn::tok {

// UTF-8 of the code point that byte b maps to (1 or 2 bytes).
const std::string& byte_to_unicode(uint8_t b);

// Inverse over a whole string: a UTF-8 string of mapped code points -> raw bytes.
// Returns false (and leaves out partially filled) when a code point is not in the table.
bool unicode_to_bytes(std::string_view mapped, std::string* out);

// Raw bytes -> mapped UTF-8 string (byte_to_unicode of each byte, concatenated).
std::string bytes_to_unicode(std::string_view raw);

// GPT-2 style split (see the header comment). Views point into `text`.
std::vector<std::string_view> split_gpt2(std::string_view text);

}  // namespace rynn::tok
