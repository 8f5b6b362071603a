// `rynn data tokens` on configs/tiny.yaml (the real executable, RYNN_BIN): the printed layout covers the sample
// exactly, VLA action blocks follow the images with the tiny config's sizes, the supervision counts match the
// sequence rules, the PNG has the stated side and shows the Fig. 5b mask cell by cell, and bad arguments fail
// with one clear line. tiny makes its demos and VQ in a temp dir on first use (about a minute).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string bin() { return std::getenv("RYNN_BIN") ? std::getenv("RYNN_BIN") : "rynn"; }
fs::path work() {
  static fs::path d = fs::temp_directory_path() / ("rynn_tokens_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}
struct Cleanup : ::testing::Environment {
  void TearDown() override { fs::remove_all(work()); }
};
[[maybe_unused]] auto* const cleanup = ::testing::AddGlobalTestEnvironment(new Cleanup);

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

struct Result {
  int rc;
  std::string out, err;
};
Result tokens(const std::string& args) {
  const fs::path o = work() / "out.txt", e = work() / "err.txt";
  std::string cmd = bin() + " data tokens " + std::string(RYNN_SOURCE_DIR) + "/configs/tiny.yaml " + args +
                    " out_dir=" + (work() / "runs").string() + " data.path=" + (work() / "data").string() + " > " +
                    o.string() + " 2> " + e.string();
  int rc = std::system(cmd.c_str());
  return {rc, slurp(o), slurp(e)};
}

json range_of(const json& vocab, const std::string& name) {
  for (const auto& r : vocab["ranges"])
    if (r["name"] == name) return r;
  ADD_FAILURE() << "no vocab range " << name;
  return {};
}

// Common checks: segments tile [0, length) in order and their lengths sum to the total.
void expect_tiling(const json& j) {
  int64_t pos = 0, sum = 0;
  for (const auto& s : j["segments"]) {
    EXPECT_EQ(s["start"].get<int64_t>(), pos) << s.dump();
    EXPECT_EQ(s["end"].get<int64_t>() - s["start"].get<int64_t>(), s["length"].get<int64_t>());
    pos = s["end"];
    sum += s["length"].get<int64_t>();
  }
  EXPECT_EQ(sum, j["length"].get<int64_t>());
  EXPECT_EQ((int64_t)j["loss_per_position"].size(), j["length"].get<int64_t>());
}

// tiny.yaml: 4x4 codes with row breaks -> image block = img_start + 4 x (4 codes + row_break) + img_end.
constexpr int64_t kImageBlock = 1 + 4 * 5 + 1;
constexpr int64_t kChunk = 2, kActionDim = 7, kActionBlock = kActionDim + 2;

}  // namespace

TEST(DataTokens, VlaLayoutSupervisionAndMaskPicture) {
  const fs::path png = work() / "vla.png";
  Result r = tokens("--episode 1 --t 3 --out " + png.string());
  ASSERT_EQ(r.rc, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_EQ(j["kind"], "vla");
  EXPECT_EQ(j["episode"], 1);
  EXPECT_EQ(j["t"], 3);
  expect_tiling(j);

  // Order: bos, text, state, front t, wrist t (history 1), action 0, action 1, eos.
  std::vector<std::string> kinds;
  for (const auto& s : j["segments"]) kinds.push_back(s["kind"]);
  std::vector<std::string> want{"bos", "text", "state", "image", "image", "action", "action", "eos"};
  ASSERT_EQ(kinds, want) << j["segments"].dump();
  const json& segs = j["segments"];
  EXPECT_EQ(segs[3]["name"], "front t");
  EXPECT_EQ(segs[4]["name"], "wrist t");
  EXPECT_EQ(segs[3]["length"], kImageBlock);
  EXPECT_EQ(segs[5]["length"], kActionBlock);
  EXPECT_EQ(segs[6]["length"], kActionBlock);
  EXPECT_GT(segs[5]["start"].get<int64_t>(), segs[4]["start"].get<int64_t>());  // actions after the images
  EXPECT_EQ(j["prefix_len"], segs[5]["start"]);

  // Id ranges: image blocks hold codes (top id in image_code), action blocks bins (top id in action_bin), their
  // lowest ids are the special start/end tokens; text ids lie in the text range.
  const json& v = j["vocab"];
  auto in = [](const json& range, int64_t id) { return id >= range["begin"].get<int64_t>() && id < range["end"].get<int64_t>(); };
  EXPECT_TRUE(in(range_of(v, "image_code"), segs[3]["id_range"][1])) << segs[3].dump();
  EXPECT_TRUE(in(range_of(v, "special"), segs[3]["id_range"][0])) << segs[3].dump();
  EXPECT_TRUE(in(range_of(v, "action_bin"), segs[5]["id_range"][1])) << segs[5].dump();
  EXPECT_TRUE(in(range_of(v, "special"), segs[5]["id_range"][0])) << segs[5].dump();
  EXPECT_TRUE(in(range_of(v, "text"), segs[1]["id_range"][0]) && in(range_of(v, "text"), segs[1]["id_range"][1]));
  EXPECT_TRUE(in(range_of(v, "state_bin"), segs[2]["id_range"][1])) << segs[2].dump();

  // Supervision: every action-block token and eos by the action CE, nothing else.
  const json& sup = j["supervision"];
  EXPECT_EQ(sup["action_ce"]["count"], kChunk * kActionBlock + 1);
  EXPECT_EQ(sup["image_ce"]["count"], 0);
  ASSERT_EQ(sup["action_ce"]["positions"].size(), 1u);  // one run: action 0, action 1, eos
  EXPECT_EQ(sup["action_ce"]["positions"][0][0], segs[5]["start"]);
  EXPECT_EQ(sup["action_ce"]["positions"][0][1], j["length"].get<int64_t>() - 1);
  EXPECT_EQ(segs[3]["loss"], "none");
  EXPECT_EQ(segs[5]["loss"], "action_ce");
  EXPECT_EQ(sup["l1"]["target_shape"], json({kChunk, kActionDim}));

  // Mask: Fig. 5b blocks action 1 from action 0, so allowed = causal - |action 1| x |action 0|.
  const int64_t T = j["length"];
  EXPECT_EQ(j["mask"]["kind"], "action");
  EXPECT_EQ(j["mask"]["allowed"], T * (T + 1) / 2 - kActionBlock * kActionBlock);

  // The PNG: side = margin + T * scale; cells white where attending.
  const int scale = j["mask"]["scale"], margin = j["mask"]["margin"];
  ASSERT_TRUE(fs::exists(png));
  cv::Mat img = cv::imread(png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, margin + T * scale);
  EXPECT_EQ(img.rows, margin + T * scale);
  EXPECT_EQ(j["mask"]["side"], img.cols);
  auto cell = [&](int64_t q, int64_t k) {  // centre pixel of (query q, key k), grey value
    return (int)img.at<cv::Vec3b>(margin + q * scale + scale / 2, margin + k * scale + scale / 2)[1];
  };
  const int64_t a0 = segs[5]["start"], a1 = segs[6]["start"], img0 = segs[3]["start"];
  EXPECT_EQ(cell(a1 + 2, a0 + 2), 0);      // action 1 cannot see action 0
  EXPECT_EQ(cell(a1 + 2, img0 + 5), 255);  // ... but sees the front image
  EXPECT_EQ(cell(a1 + 2, a1 + 1), 255);    // ... and earlier tokens of its own block
  EXPECT_EQ(cell(T - 1, a0 + 2), 255);     // eos stays causal
  EXPECT_EQ(cell(3, 10), 0);               // no look-ahead
  // Segment strips: the action segments' strip is red-ish (BGR: red channel dominant).
  cv::Vec3b strip = img.at<cv::Vec3b>(2, margin + (int)a0 * scale);
  EXPECT_GT(strip[2], strip[0]);
  EXPECT_GT(strip[2], strip[1]);
}

TEST(DataTokens, WmSampleSupervisesTheNextFrame) {
  const fs::path png = work() / "wm.png";
  Result r = tokens("--episode 0 --t 0 --kind wm --scale 2 --out " + png.string());
  ASSERT_EQ(r.rc, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_EQ(j["kind"], "wm");
  expect_tiling(j);
  std::vector<std::string> names;
  for (const auto& s : j["segments"]) names.push_back(s["name"]);
  std::vector<std::string> want{"bos", "text", "front t", "wrist t", "action t", "front t+1", "wrist t+1", "eos"};
  ASSERT_EQ(names, want) << j["segments"].dump();
  EXPECT_EQ(j["segments"][5]["loss"], "image_ce");
  EXPECT_EQ(j["segments"][2]["loss"], "none");
  EXPECT_EQ(j["segments"][4]["loss"], "none");
  EXPECT_EQ(j["supervision"]["image_ce"]["count"], 2 * kImageBlock + 1);
  EXPECT_EQ(j["supervision"]["action_ce"]["count"], 0);
  EXPECT_FALSE(j["supervision"].contains("l1"));
  const int64_t T = j["length"];
  EXPECT_EQ(j["mask"]["kind"], "causal");
  EXPECT_EQ(j["mask"]["allowed"], T * (T + 1) / 2);
  EXPECT_EQ(j["mask"]["scale"], 2);
  cv::Mat img = cv::imread(png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, j["mask"]["margin"].get<int>() + 2 * T);
}

// --episode all: one JSON line per episode, each the sample --episode E prints (its token_ids included).
TEST(DataTokens, AllEpisodesGiveOneLineEachWithTheTokenIds) {
  Result all = tokens("--episode all --t 0");
  ASSERT_EQ(all.rc, 0) << all.err;
  std::vector<json> lines;
  std::istringstream in(all.out);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) lines.push_back(json::parse(l));
  ASSERT_GE(lines.size(), 2u);
  for (size_t e = 0; e < lines.size(); ++e) {
    EXPECT_EQ(lines[e]["episode"], (int64_t)e);
    EXPECT_EQ(lines[e]["mask"]["png"], "");
    for (const auto& seg : lines[e]["segments"])
      EXPECT_EQ((int64_t)seg["token_ids"].size(), seg["length"].get<int64_t>()) << seg.dump();
  }
  Result one = tokens("--episode 1 --t 0 --out " + (work() / "one.png").string());
  ASSERT_EQ(one.rc, 0) << one.err;
  json j = json::parse(one.out);
  ASSERT_EQ(j["segments"].size(), lines[1]["segments"].size());
  for (size_t i = 0; i < j["segments"].size(); ++i)
    EXPECT_EQ(j["segments"][i]["token_ids"], lines[1]["segments"][i]["token_ids"]) << j["segments"][i]["name"];
  // The front block: img_start, 4 rows of 4 codes each closed by a row break, img_end.
  const json codes = range_of(j["vocab"], "image_code"), special = range_of(j["vocab"], "special");
  int n_codes = 0;
  for (int64_t id : lines[1]["segments"][3]["token_ids"]) {
    const bool is_code = id >= codes["begin"].get<int64_t>() && id < codes["end"].get<int64_t>();
    n_codes += is_code;
    EXPECT_TRUE(is_code || (id >= special["begin"].get<int64_t>() && id < special["end"].get<int64_t>())) << id;
  }
  EXPECT_EQ(n_codes, 16);
}

// data.crop reaches the samples: with the whole frame's tokenizer the front view's codes change and the wrist
// view's do not, and the run is warned that the tokenizer saw other frames; left to itself a cropped run trains a
// tokenizer of its own (vq.dir's default names the box), which records the box.
TEST(DataTokens, CropChangesTheFrontCodesOnlyAndGetsItsOwnTokenizer) {
  const std::string box = " data.crop.top=0.25 data.crop.left=0.25 data.crop.height=0.5 data.crop.width=0.5";
  Result whole = tokens("--episode 0 --t 0 --out " + (work() / "whole.png").string());
  ASSERT_EQ(whole.rc, 0) << whole.err;
  const fs::path whole_vq = work() / "tokenizer_data_32";
  ASSERT_TRUE(fs::exists(whole_vq / "vq.json")) << whole.err;
  Result shared = tokens("--episode 0 --t 0" + box + " vq.dir=" + whole_vq.string() + " --out " +
                         (work() / "shared.png").string());
  ASSERT_EQ(shared.rc, 0) << shared.err;
  json a = json::parse(whole.out), b = json::parse(shared.out);
  ASSERT_EQ(a["segments"][3]["name"], "front t");
  ASSERT_EQ(a["segments"][4]["name"], "wrist t");
  EXPECT_NE(a["segments"][3]["token_ids"], b["segments"][3]["token_ids"]);
  EXPECT_EQ(a["segments"][4]["token_ids"], b["segments"][4]["token_ids"]);
  EXPECT_EQ(a["segments"][2]["token_ids"], b["segments"][2]["token_ids"]);  // state
  EXPECT_EQ(whole.err.find("tokenizer: warning:"), std::string::npos) << whole.err;
  EXPECT_NE(shared.err.find("tokenizer: warning: " + whole_vq.string() + " was trained on front frames cropped to "
                            "[0.0,0.0,1.0,1.0]; this run crops them to [0.25,0.25,0.5,0.5]"),
            std::string::npos)
      << shared.err;
  Result own = tokens("--episode 0 --t 0" + box + " --out " + (work() / "own.png").string());
  ASSERT_EQ(own.rc, 0) << own.err;
  const fs::path own_vq = work() / "tokenizer_data_32_crop0.25-0.25-0.5-0.5";
  ASSERT_TRUE(fs::exists(own_vq / "vq_train.json")) << own.err;
  EXPECT_EQ(json::parse(slurp(own_vq / "vq_train.json"))["front_crop"], json({0.25, 0.25, 0.5, 0.5}));
  EXPECT_EQ(own.err.find("tokenizer: warning:"), std::string::npos) << own.err;
}

TEST(DataTokens, BadArgumentsFailWithOneLine) {
  Result r = tokens("--episode 0 --t 0 --kind both");
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.err.find("--kind must be vla or wm, got 'both'"), std::string::npos) << r.err;
  r = tokens("--episode 999 --t 0");
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.err.find("--episode 999 out of range"), std::string::npos) << r.err;
  r = tokens("--episode 0 --t 100000 --kind wm");
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.err.find("--t 100000 out of range for a wm sample"), std::string::npos) << r.err;
  r = tokens("--t 0");
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.err.find("missing --episode"), std::string::npos) << r.err;
  r = tokens("--episode all --t 0 --out " + (work() / "all.png").string());
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.err.find("--episode all writes none (drop --out)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(work() / "all.png"));
}
