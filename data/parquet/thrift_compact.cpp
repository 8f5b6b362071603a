#include "data/parquet/thrift_compact.h"

#include <cstring>

#include "core/check.h"

namespace rynn::data::thrift {

namespace {
constexpr int kMaxDepth = 32;         // nesting bound: parquet metadata is at most ~6 deep
constexpr int64_t kMaxString = 1 << 28;
}  // namespace

void Reader::fail(const std::string& what) const {
  throw_error(where_, ": parquet metadata: ", ctx_, ": ", what, " (at byte ", consumed(), ")");
}

uint8_t Reader::byte() {
  if (p_ >= end_) fail("truncated");
  return *p_++;
}

uint64_t Reader::varint() {
  uint64_t v = 0;
  for (int shift = 0; shift < 64; shift += 7) {
    uint8_t b = byte();
    v |= uint64_t(b & 0x7f) << shift;
    if (!(b & 0x80)) return v;
  }
  fail("varint longer than 10 bytes");
}

int64_t Reader::read_i64() {
  uint64_t u = varint();
  return int64_t(u >> 1) ^ -int64_t(u & 1);
}

int32_t Reader::read_i32() {
  int64_t v = read_i64();
  if (v < INT32_MIN || v > INT32_MAX) fail("i32 out of range");
  return int32_t(v);
}

bool Reader::read_bool(Type t) {
  if (pending_bool_) {
    pending_bool_ = false;
    return pending_bool_value_;
  }
  if (t == kTrue || t == kFalse) return byte() == 1;  // list element
  fail("expected bool");
}

double Reader::read_double() {
  if (end_ - p_ < 8) fail("truncated double");
  double d;
  std::memcpy(&d, p_, 8);
  p_ += 8;
  return d;
}

std::string Reader::read_binary() {
  uint64_t n = varint();
  if (int64_t(n) < 0 || int64_t(n) > kMaxString || n > size_t(end_ - p_)) fail("string length past the end");
  std::string s(reinterpret_cast<const char*>(p_), n);
  p_ += n;
  return s;
}

void Reader::read_list_header(Type* elem, int64_t* count) {
  uint8_t b = byte();
  *elem = Type(b & 0x0f);
  int64_t n = b >> 4;
  if (n == 15) n = int64_t(varint());
  if (n < 0 || n > int64_t(end_ - p_)) fail("list size past the end");  // every element takes >= 1 byte
  *count = n;
}

void Reader::read_struct(const char* name, const std::function<void(int16_t, Type)>& on_field) {
  if (++depth_ > kMaxDepth) fail("nesting too deep");
  const char* saved = ctx_;
  ctx_ = name;
  int16_t last = 0;
  while (true) {
    uint8_t b = byte();
    if (b == 0) break;
    Type t = Type(b & 0x0f);
    int16_t id;
    if (b >> 4) {
      id = int16_t(last + (b >> 4));
    } else {
      int64_t v = read_i64();
      if (v < INT16_MIN || v > INT16_MAX) fail("field id out of range");
      id = int16_t(v);
    }
    if (t > kStruct) fail("bad field type " + std::to_string(int(t)));
    last = id;
    if (t == kTrue || t == kFalse) {
      pending_bool_ = true;
      pending_bool_value_ = (t == kTrue);
    }
    on_field(id, t);
    pending_bool_ = false;
    ctx_ = name;
  }
  ctx_ = saved;
  --depth_;
}

void Reader::skip(Type t, int depth) {
  if (depth > kMaxDepth) fail("nesting too deep");
  switch (t) {
    case kTrue:
    case kFalse:
      if (pending_bool_) pending_bool_ = false;
      else byte();
      return;
    case kByte: byte(); return;
    case kI16:
    case kI32:
    case kI64: varint(); return;
    case kDouble: read_double(); return;
    case kBinary: read_binary(); return;
    case kList:
    case kSet: {
      Type e;
      int64_t n;
      read_list_header(&e, &n);
      for (int64_t i = 0; i < n; ++i) skip(e == kTrue ? kFalse : e, depth + 1);
      return;
    }
    case kMap: {
      int64_t n = int64_t(varint());
      if (n == 0) return;
      if (n < 0 || n > int64_t(end_ - p_)) fail("map size past the end");
      uint8_t kv = byte();
      for (int64_t i = 0; i < n; ++i) {
        skip(Type(kv >> 4), depth + 1);
        skip(Type(kv & 0x0f), depth + 1);
      }
      return;
    }
    case kStruct:
      read_struct(ctx_, [&](int16_t, Type ft) { skip(ft, depth + 1); });
      return;
    default: fail("cannot skip type " + std::to_string(int(t)));
  }
}

void Writer::varint(uint64_t v) {
  while (v >= 0x80) {
    out_->push_back(uint8_t(v | 0x80));
    v >>= 7;
  }
  out_->push_back(uint8_t(v));
}

void Writer::header(int16_t id, Type t) {
  RYNN_CHECK(!last_.empty()) << "thrift field outside a struct";
  int16_t delta = int16_t(id - last_.back());
  if (delta > 0 && delta <= 15) {
    out_->push_back(uint8_t((delta << 4) | t));
  } else {
    out_->push_back(uint8_t(t));
    zigzag(id);
  }
  last_.back() = id;
}

void Writer::binary(const std::string& s) {
  varint(s.size());
  out_->insert(out_->end(), s.begin(), s.end());
}

void Writer::list_header(Type elem, int64_t n) {
  if (n < 15) {
    out_->push_back(uint8_t((n << 4) | elem));
  } else {
    out_->push_back(uint8_t(0xf0 | elem));
    varint(uint64_t(n));
  }
}

}  // namespace rynn::data::thrift
