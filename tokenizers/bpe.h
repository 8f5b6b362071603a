#pragma once
// Byte-level BPE text tokenizer (GPT-2 family, as Hugging Face `tokenizers` with a ByteLevel
// pre-tokenizer and a BPE model).
//
// - A token is a raw byte string. Every one of the 256 single bytes has an id, so encode/decode of any
//   byte string (UTF-8 or not) is lossless: decode(encode(s)) == s.
// - encode: split_gpt2 (tokenizers/byte_level.h) cuts the text into chunks; each chunk starts as its
//   bytes and the lowest-ranked adjacent pair present in the merge table is merged (leftmost first on a
//   tie), until no pair merges. Chunks never merge across each other.
// - Ids: after train(), ids 0..255 are the bytes 0x00..0xFF and id 256+r is the result of merge r.
//   A loaded tokenizer.json keeps its own ids.
// - File format (save/load): a Hugging Face tokenizer.json (`model.type = "BPE"`, vocab keys and merges in
//   GPT-2's byte-to-unicode alphabet, merges as [a, b] pairs), so files written here load in HF tools and
//   HF files load here. Accepted on load: merges as "a b" strings or [a, b] pairs; pre_tokenizer ByteLevel
//   (use_regex true: the GPT-2 split; false: the whole text is one chunk), or a Sequence ending in
//   ByteLevel whose Split steps are approximated by the GPT-2 split (exact_pretokenizer() is then false);
//   normalizer null or NFC (NFC is treated as the identity: exact for NFC-normal input such as ASCII).
//   Added tokens (`added_tokens`) keep their ids for decode; encode never produces them (the sequence
//   builders insert special tokens by id).
// - Errors (rynn::Error naming the file and field): another model type (WordPiece, Unigram, ...), a vocab
//   missing a byte, a merge naming an unknown token, unsupported options, an empty corpus.
#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace rynn::tok {

struct BpeTrainConfig {
  int32_t vocab_size = 1024;  // bytes (256) + merges; training stops earlier when no pair is frequent enough
  int32_t min_frequency = 2;  // a pair must occur at least this often (weighted by chunk counts) to merge
};

class Bpe {
 public:
  // Learns merges from lines of text (each line is pre-tokenised separately). Deterministic: among pairs
  // with the same count, the one whose (left bytes, right bytes) is smallest lexicographically wins.
  static Bpe train(const std::vector<std::string>& corpus, const BpeTrainConfig& cfg = {});
  static Bpe load(const std::string& path);
  // `source` names the file in error messages.
  static Bpe from_json(const nlohmann::json& j, const std::string& source);

  void save(const std::string& path) const;  // tokenizer.json
  nlohmann::json to_json() const;

  std::vector<int32_t> encode(std::string_view text) const;
  std::string decode(const std::vector<int32_t>& ids) const;  // ids outside the vocab: RYNN_CHECK

  int32_t size() const { return int32_t(id_to_bytes_.size()); }  // max id + 1 (holes allowed in loaded files)
  int32_t num_merges() const { return int32_t(merges_.size()); }
  bool has_id(int32_t id) const;
  const std::string& token_bytes(int32_t id) const;
  int32_t byte_id(uint8_t b) const { return byte_id_[b]; }
  int32_t added_token_id(const std::string& content) const;  // -1 when absent
  bool exact_pretokenizer() const { return exact_pretokenizer_; }

 private:
  struct Merge {
    int32_t left, right, merged;
  };
  struct Added {
    int32_t id;
    std::string content;
    bool special;
  };
  static uint64_t pair_key(int32_t a, int32_t b) { return (uint64_t(uint32_t(a)) << 32) | uint32_t(b); }
  static Bpe from_json_checked(const nlohmann::json& j, const std::string& source);
  void add_token(int32_t id, std::string bytes);
  void add_merge(int32_t left, int32_t right, int32_t merged);
  void encode_chunk(std::string_view chunk, std::vector<int32_t>* out) const;

  std::vector<std::string> id_to_bytes_;
  std::vector<uint8_t> present_;  // 1 where id_to_bytes_[id] is a real token
  std::unordered_map<std::string, int32_t> bytes_to_id_;
  int32_t byte_id_[256];
  std::vector<Merge> merges_;                         // in rank order
  std::unordered_map<uint64_t, int32_t> merge_rank_;  // pair_key -> rank
  std::vector<Added> added_;
  bool use_regex_ = true;
  bool add_prefix_space_ = false;
  bool ignore_merges_ = false;  // HF option: a chunk that is itself a vocab token is emitted whole
  bool exact_pretokenizer_ = true;
};

}  // namespace rynn::tok
