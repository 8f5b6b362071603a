// Writes the BPE fixtures of tests/tokenizers/bpe_test.cpp into tests/fixtures/tokenizers/:
//   tok_bpe_tokenizer.json        a small handwritten Hugging Face byte-level BPE tokenizer.json ("a b" merges)
//   tok_bpe_tokenizer_pairs.json  the same tokenizer with merges as [a, b] pairs
//   tok_bpe_expected.json         texts and the ids Hugging Face's tokenizers.js gives for them
//   tok_wordpiece.json            a WordPiece tokenizer.json (must be rejected)
//   tok_unigram.json              a Unigram tokenizer.json (must be rejected)
// Run: (cd $(mktemp -d) && npm install @huggingface/tokenizers@0.2.0) and then
//   NODE_PATH=<that dir>/node_modules node tests/reference/tok_bpe_fixture.mjs
// (or put node_modules beside this file); the generated files are committed, the tests need no node.
import { createRequire } from "module";
import fs from "fs";
import path from "path";
import { fileURLToPath } from "url";

const here = path.dirname(fileURLToPath(import.meta.url));
const out = path.join(here, "..", "fixtures", "tokenizers");
const require = createRequire(path.join(process.env.NODE_PATH || here, "x.js"));
const mod = await import(require.resolve("@huggingface/tokenizers"));
const Tokenizer = mod.Tokenizer ?? mod.default.Tokenizer;

// GPT-2 byte -> unicode table.
const byteToUni = [];
{
  let extra = 0;
  for (let b = 0; b < 256; ++b) {
    const printable = (b >= 33 && b <= 126) || (b >= 0xa1 && b <= 0xac) || (b >= 0xae && b <= 0xff);
    byteToUni.push(String.fromCodePoint(printable ? b : 256 + extra++));
  }
}
const specials = ["<s>", "</s>"];
const vocab = {};
specials.forEach((s, i) => (vocab[s] = i));
// Byte tokens in sorted code-point order (as HF's trainer does), after the specials.
[...byteToUni].sort((a, b) => a.codePointAt(0) - b.codePointAt(0)).forEach((u) => {
  if (!(u in vocab)) vocab[u] = Object.keys(vocab).length;
});
// Merges in rank order; "e r" comes after "h e" so "her" is h+e first. "Ġ t" before "Ġt he".
const merges = [
  ["Ġ", "t"], ["h", "e"], ["Ġt", "he"], ["Ġ", "b"], ["o", "w"], ["Ġb", "ow"], ["l", "e"], ["Ġbow", "l"],
  ["i", "c"], ["Ġ", "p"], ["Ġp", "ic"], ["Ġpic", "k"], ["u", "p"], ["Ġ", "up"], ["Ġ", "o"], ["Ġo", "n"],
  ["e", "r"], ["he", "r"], ["Ġ", "s"], ["a", "c"], ["t", "o"], ["Ġ", "to"], ["r", "o"], ["ro", "b"],
  ["rob", "o"], ["robo", "t"], ["Ġ", "robot"], ["'", "s"], ["1", "2"], ["Ġ", "Ġ"], ["ĠĠ", "Ġ"], ["Ċ", "Ċ"],
  ["Ã", "©"], ["p", "l"], ["a", "t"], ["Ġp", "l"], ["Ġpl", "at"], ["Ġplat", "e"], ["W", "h"], ["Wh", "at"],
];
for (const [a, b] of merges) {
  for (const t of [a, b]) if (!(t in vocab)) throw new Error("merge part not in vocab: " + t);
  if (!(a + b in vocab)) vocab[a + b] = Object.keys(vocab).length;
}
const byteLevel = { type: "ByteLevel", add_prefix_space: false, trim_offsets: true, use_regex: true };
function tokenizerJson(mergeForm) {
  return {
    version: "1.0",
    truncation: null,
    padding: null,
    added_tokens: specials.map((s, i) => ({
      id: i, content: s, single_word: false, lstrip: false, rstrip: false, normalized: false, special: true,
    })),
    normalizer: null,
    pre_tokenizer: byteLevel,
    post_processor: null,
    decoder: byteLevel,
    model: {
      type: "BPE", dropout: null, unk_token: null, continuing_subword_prefix: null, end_of_word_suffix: null,
      fuse_unk: false, byte_fallback: false, ignore_merges: false, vocab,
      merges: mergeForm === "string" ? merges.map(([a, b]) => a + " " + b) : merges,
    },
  };
}
const texts = [
  "What action should the robot take to pick up the black bowl on the plate?",
  "the robot's 12 bowls  on   the\n\nplate\there",
  "Generate the next frame based on the current image and the action.",
  "café über 123456 !!?  ",
  "put both the alphabet soup and the tomato sauce in the basket",
  "",
  "   leading spaces and trailing   ",
  "x's 're 've 'll 'd 'm 't",
];
const tok = new Tokenizer(tokenizerJson("string"), {});
const expected = texts.map((text) => {
  const ids = tok.encode(text, { add_special_tokens: false }).ids;
  return { text, ids: Array.from(ids) };
});
const tok2 = new Tokenizer(tokenizerJson("pairs"), {});
for (const e of expected) {
  const ids2 = Array.from(tok2.encode(e.text, { add_special_tokens: false }).ids);
  if (JSON.stringify(ids2) !== JSON.stringify(e.ids)) throw new Error("pair merges disagree on " + e.text);
  const dec = e.ids.length ? tok.decode(e.ids, { clean_up_tokenization_spaces: false }) : "";
  if (dec !== e.text) console.log("note: tokenizers.js decode differs:", JSON.stringify(e.text), "->", JSON.stringify(dec));
}
fs.mkdirSync(out, { recursive: true });
const write = (name, obj) => fs.writeFileSync(path.join(out, name), JSON.stringify(obj, null, 1) + "\n");
write("tok_bpe_tokenizer.json", tokenizerJson("string"));
write("tok_bpe_tokenizer_pairs.json", tokenizerJson("pairs"));
write("tok_bpe_expected.json", { generator: "@huggingface/tokenizers 0.2.0", vocab_size: Object.keys(vocab).length, cases: expected });
write("tok_wordpiece.json", {
  version: "1.0", added_tokens: [], normalizer: null, pre_tokenizer: { type: "BertPreTokenizer" },
  model: { type: "WordPiece", unk_token: "[UNK]", continuing_subword_prefix: "##", max_input_chars_per_word: 100,
           vocab: { "[UNK]": 0, "the": 1, "robot": 2, "##s": 3 } },
});
write("tok_unigram.json", {
  version: "1.0", added_tokens: [], normalizer: null, pre_tokenizer: { type: "Metaspace", replacement: "▁" },
  model: { type: "Unigram", unk_id: 0, vocab: [["<unk>", 0.0], ["▁the", -1.5], ["▁robot", -3.2]] },
});
console.log("wrote", expected.length, "cases; vocab", Object.keys(vocab).length);
for (const e of expected) console.log(JSON.stringify(e.text), e.ids.length, "ids");
