#pragma once
// Thrift compact protocol, the subset parquet's footer and page headers use (hand-written; no Thrift runtime).
// Reader: every read is bounds-checked against [data, data+size); a malformed buffer throws rynn::Error
// naming `where` (file) and the struct/field being decoded. Writer: appends to a byte vector.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace rynn::data::thrift {

enum Type : uint8_t {
  kStop = 0, kTrue = 1, kFalse = 2, kByte = 3, kI16 = 4, kI32 = 5, kI64 = 6, kDouble = 7,
  kBinary = 8, kList = 9, kSet = 10, kMap = 11, kStruct = 12
};

class Reader {
 public:
  Reader(const uint8_t* data, size_t size, std::string where) : p_(data), end_(data + size), begin_(data), where_(std::move(where)) {}
  // Calls on_field(id, type) for each field of a struct until STOP; on_field must consume the value
  // (read_* or skip). `name` is the struct's name, used in error messages.
  void read_struct(const char* name, const std::function<void(int16_t id, Type type)>& on_field);
  int64_t read_i64();  // also reads i32 / i16 / byte (all zigzag varints in compact)
  int32_t read_i32();
  bool read_bool(Type t);  // a bool field's value is in its type nibble; list elements are one byte
  double read_double();
  std::string read_binary();
  // List header: element type and count; then read count elements with the read_* calls.
  void read_list_header(Type* elem, int64_t* count);
  void skip(Type t, int depth = 0);
  size_t consumed() const { return size_t(p_ - begin_); }
  [[noreturn]] void fail(const std::string& what) const;
  void set_context(const char* s) { ctx_ = s; }

 private:
  uint8_t byte();
  uint64_t varint();
  const uint8_t* p_;
  const uint8_t* end_;
  const uint8_t* begin_;
  std::string where_;
  const char* ctx_ = "";
  bool pending_bool_ = false;  // bool value carried by the field header just read
  bool pending_bool_value_ = false;
  int depth_ = 0;
};

class Writer {
 public:
  explicit Writer(std::vector<uint8_t>* out) : out_(out) {}
  void begin_struct() { last_.push_back(0); }
  void end_struct() { out_->push_back(0); last_.pop_back(); }
  void field_i32(int16_t id, int32_t v) { header(id, kI32); zigzag(v); }
  void field_i64(int16_t id, int64_t v) { header(id, kI64); zigzag(v); }
  void field_bool(int16_t id, bool v) { header(id, v ? kTrue : kFalse); }
  void field_binary(int16_t id, const std::string& s) { header(id, kBinary); binary(s); }
  void field_struct(int16_t id) { header(id, kStruct); begin_struct(); }  // then fields, then end_struct()
  void field_list(int16_t id, Type elem, int64_t n) { header(id, kList); list_header(elem, n); }
  // List elements: for ints use zigzag(), strings binary(), structs begin_struct()/end_struct().
  void zigzag(int64_t v) { varint((uint64_t(v) << 1) ^ uint64_t(v >> 63)); }
  void binary(const std::string& s);
  void list_header(Type elem, int64_t n);

 private:
  void header(int16_t id, Type t);
  void varint(uint64_t v);
  std::vector<uint8_t>* out_;
  std::vector<int16_t> last_;
};

}  // namespace rynn::data::thrift
