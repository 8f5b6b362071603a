// Parquet reader against DuckDB-written files (all encodings, compressions, page versions, several row groups),
// the writer against the reader, and malformed input.
#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.h"
#include "data/parquet/encoding.h"
#include "data/parquet/reader.h"
#include "data/parquet/thrift_compact.h"
#include "data/parquet/writer.h"
#include "tests/data/fixture_formulas.h"
#include "tests/data/test_util.h"

namespace rynn::data {
namespace {

using namespace rynn::data::fixture;
using parquet::ParquetFile;
using test::expect_error;

class DuckdbFiles : public ::testing::TestWithParam<const char*> {};

TEST_P(DuckdbFiles, EveryColumnMatchesTheFormulas) {
  ParquetFile f(test::fixture(std::string("parquet/") + GetParam()));
  ASSERT_EQ(f.num_rows(), kParquetRows);
  ASSERT_EQ(f.num_row_groups(), 3);  // 2048 + 2048 + 404
  EXPECT_EQ(f.row_group_rows(2), 404);

  auto idx = f.read_ints("idx");
  auto i32 = f.read_ints("i32");
  auto fl = f.read("f");
  auto d = f.read_reals("d");
  auto s = f.read_strings("s");
  auto l = f.read("l");
  auto o = f.read("o");
  ASSERT_EQ(idx.size(), size_t(kParquetRows));
  ASSERT_EQ(l.rows, kParquetRows);
  ASSERT_TRUE(l.is_list);
  ASSERT_EQ(l.offsets.size(), size_t(kParquetRows + 1));
  ASSERT_EQ(fl.type, parquet::kFloat);
  int bad = 0;
  for (int64_t i = 0; i < kParquetRows; ++i) {
    bad += idx[i] != i;
    bad += i32[i] != pq_i32(i);
    bad += float(fl.reals[i]) != pq_f(i);
    bad += d[i] != pq_d(i);
    bad += s[i] != pq_s(i);
    const int64_t n = l.offsets[i + 1] - l.offsets[i];
    bad += n != (pq_l_null(i) ? 0 : pq_l_len(i));
    for (int j = 0; j < n && j < 4; ++j) bad += float(l.reals[size_t(l.offsets[i] + j)]) != pq_l(i, j);
    bad += o.null_row[i] != (pq_o_null(i) ? 1 : 0);
    if (!pq_o_null(i)) bad += o.reals[i] != pq_o(i);
    else bad += !std::isnan(o.reals[i]);
    if (bad && bad < 5) ADD_FAILURE() << "row " << i << " differs";
  }
  EXPECT_EQ(bad, 0);
  // Reading one row group gives that group's rows only.
  auto g1 = f.read_ints("idx", 1);
  ASSERT_EQ(g1.size(), 2048u);
  EXPECT_EQ(g1.front(), 2048);
  EXPECT_EQ(g1.back(), 4095);
}

INSTANTIATE_TEST_SUITE_P(Variants, DuckdbFiles,
                         ::testing::Values("v1_snappy_dict.parquet", "v1_zstd_plain.parquet", "v1_uncompressed_dict.parquet",
                                           "v2_snappy_dict.parquet", "v2_zstd_plain.parquet"));

TEST(Parquet, TypedHelpersRejectTheWrongKind) {
  ParquetFile f(test::fixture("parquet/v1_snappy_dict.parquet"));
  expect_error([&] { f.read_ints("s"); }, {"v1_snappy_dict.parquet", "column s", "integer"});
  expect_error([&] { f.read("nope"); }, {"v1_snappy_dict.parquet", "no column 'nope'"});
  int w = 0;
  expect_error([&] { f.read_float_rows("l", &w); }, {"column l", "row 1 has 1 values, expected 0"});
  expect_error([&] { f.read_ints("o"); }, {"column o", "expected an integer"});
}

TEST(Parquet, WriterRoundTripsThroughTheReader) {
  test::ScratchDir dir("pqw");
  const int64_t rows = 300;
  std::vector<parquet::WriteColumn> cols(5);
  cols[0] = {"vec", parquet::WriteColumn::kFloatList, {}, {}, {}, 3};
  cols[1] = {"i", parquet::WriteColumn::kInt64, {}, {}, {}, 0};
  cols[2] = {"x", parquet::WriteColumn::kFloat, {}, {}, {}, 0};
  cols[3] = {"y", parquet::WriteColumn::kDouble, {}, {}, {}, 0};
  cols[4] = {"name", parquet::WriteColumn::kString, {}, {}, {}, 0};
  for (int64_t r = 0; r < rows; ++r) {
    for (int k = 0; k < 3; ++k) cols[0].reals.push_back(float(r) * 0.5f - float(k));
    cols[1].ints.push_back(r * r - (int64_t(1) << 40));
    cols[2].reals.push_back(float(r) / 7.0f);
    cols[3].reals.push_back(double(r) / 7.0);
    cols[4].strs.push_back(std::string(size_t(r % 5), char('a' + r % 26)));
  }
  parquet::write_parquet(dir / "t.parquet", cols, rows, 128);  // 3 row groups
  ParquetFile f(dir / "t.parquet");
  EXPECT_EQ(f.num_rows(), rows);
  EXPECT_EQ(f.num_row_groups(), 3);
  int w = 0;
  auto vec = f.read_float_rows("vec", &w);
  EXPECT_EQ(w, 3);
  auto i = f.read_ints("i");
  auto x = f.read_reals("x");
  auto y = f.read_reals("y");
  auto name = f.read_strings("name");
  for (int64_t r = 0; r < rows; ++r) {
    for (int k = 0; k < 3; ++k) ASSERT_EQ(vec[r * 3 + k], float(r) * 0.5f - float(k));
    ASSERT_EQ(i[r], r * r - (int64_t(1) << 40));
    ASSERT_EQ(float(x[r]), float(r) / 7.0f);
    ASSERT_EQ(y[r], double(r) / 7.0);
    ASSERT_EQ(name[r], std::string(size_t(r % 5), char('a' + r % 26)));
  }
}

TEST(Parquet, RleHybridDecodesBitPackedAndRunsAndRoundTrips) {
  // Bit-packed run of 8 values with width 3: 0..7 packed LSB first = 0x88 0xC6 0xFA, header (1 << 1) | 1.
  const uint8_t packed[] = {0x03, 0x88, 0xC6, 0xFA, /* RLE run of 4 x value 5 */ 0x08, 0x05};
  std::vector<uint32_t> v;
  parquet::decode_rle_hybrid(packed, sizeof packed, 3, 12, &v, "mem");
  EXPECT_EQ(v, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5, 6, 7, 5, 5, 5, 5}));
  std::vector<uint32_t> levels = {0, 1, 1, 1, 0, 1, 2, 2, 2, 2, 2, 0};
  std::vector<uint8_t> enc;
  parquet::encode_rle_hybrid(levels, 2, &enc);
  parquet::decode_rle_hybrid(enc.data(), enc.size(), 2, int64_t(levels.size()), &v, "mem");
  EXPECT_EQ(v, levels);
  expect_error([&] { parquet::decode_rle_hybrid(packed, 3, 3, 12, &v, "mem.parquet: col"); }, {"mem.parquet: col", "truncated"});
  const uint8_t wide[] = {0x02, 0x09};  // value 9 does not fit in 3 bits
  expect_error([&] { parquet::decode_rle_hybrid(wide, 2, 3, 1, &v, "mem"); }, {"wider than 3 bits"});
}

TEST(Parquet, ThriftCompactRoundTripsNestedStructsAndSkipsUnknownFields) {
  std::vector<uint8_t> buf;
  thrift::Writer w(&buf);
  w.begin_struct();
  w.field_i32(1, -5);
  w.field_binary(4, "hello");
  w.field_i64(20, int64_t(1) << 40);  // long delta: explicit field id
  w.field_list(21, thrift::kI32, 20);
  for (int i = 0; i < 20; ++i) w.zigzag(i - 10);
  w.field_struct(22);
  w.field_bool(1, true);
  w.end_struct();
  w.end_struct();
  thrift::Reader r(buf.data(), buf.size(), "mem");
  int32_t a = 0;
  std::string s;
  int64_t big = 0;
  int64_t sum = 0;
  bool flag = false;
  r.read_struct("T", [&](int16_t id, thrift::Type t) {
    if (id == 1) a = r.read_i32();
    else if (id == 4) s = r.read_binary();
    else if (id == 20) big = r.read_i64();
    else if (id == 21) {
      thrift::Type e;
      int64_t n;
      r.read_list_header(&e, &n);
      for (int64_t i = 0; i < n; ++i) sum += r.read_i32() * (i + 1);
    } else if (id == 22) {
      r.read_struct("U", [&](int16_t, thrift::Type bt) { flag = r.read_bool(bt); });
    } else r.skip(t);
  });
  EXPECT_EQ(a, -5);
  EXPECT_EQ(s, "hello");
  EXPECT_EQ(big, int64_t(1) << 40);
  int64_t want = 0;
  for (int i = 0; i < 20; ++i) want += (i - 10) * (i + 1);
  EXPECT_EQ(sum, want);
  EXPECT_TRUE(flag);
  EXPECT_EQ(r.consumed(), buf.size());
  // Skipping the whole struct consumes the same bytes.
  thrift::Reader r2(buf.data(), buf.size(), "mem");
  r2.skip(thrift::kStruct);
  EXPECT_EQ(r2.consumed(), buf.size());
  // Truncated: a clear error, no read past the end.
  thrift::Reader r3(buf.data(), buf.size() - 3, "cut.parquet");
  expect_error([&] { r3.skip(thrift::kStruct); }, {"cut.parquet", "truncated"});
}

TEST(Parquet, TruncatedAndGarbageFilesGiveErrorsNamingTheFile) {
  test::ScratchDir dir("pqbad");
  const auto good = test::read_file(test::fixture("parquet/v2_snappy_dict.parquet"));
  ASSERT_GT(good.size(), 1000u);
  // Every truncation point in steps: open + read everything must throw rynn::Error, never crash.
  int errors = 0, tried = 0;
  for (size_t cut = 0; cut < good.size(); cut += 211) {
    auto b = std::vector<uint8_t>(good.begin(), good.begin() + cut);
    ++tried;
    try {
      auto f = ParquetFile::from_memory(b, "cut.parquet");
      for (const auto& l : f.leaves()) f.read(l.name);
    } catch (const rynn::Error& e) {
      ++errors;
      EXPECT_NE(std::string(e.what()).find("cut.parquet"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(errors, tried);
  test::write_file(dir / "half.parquet", std::vector<uint8_t>(good.begin(), good.begin() + good.size() / 2));
  expect_error([&] { ParquetFile f(dir / "half.parquet"); }, {"half.parquet", "PAR1"});
  // Intact magic and footer, data pages cut out: the column read names the column.
  std::vector<uint8_t> holed = good;
  for (size_t i = 200; i < good.size() / 2; ++i) holed[i] = uint8_t(i * 31);
  test::write_file(dir / "holed.parquet", holed);
  ParquetFile f(dir / "holed.parquet");
  int col_errors = 0;
  for (const auto& l : f.leaves()) {
    try {
      f.read(l.name);
    } catch (const rynn::Error& e) {
      ++col_errors;
      EXPECT_NE(std::string(e.what()).find("holed.parquet: column " + l.name), std::string::npos) << e.what();
    }
  }
  EXPECT_GT(col_errors, 0);
  expect_error([&] { ParquetFile g(dir / "missing.parquet"); }, {"missing.parquet", "cannot open"});
}

}  // namespace
}  // namespace rynn::data
