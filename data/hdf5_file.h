#pragma once
// Thin RAII layer over the libhdf5 C API for the LIBERO reader/writer. Every failure throws rynn::Error
// "<file>: <object path>: <what>" (libhdf5's own error printing is switched off).
#include <hdf5.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace rynn::data::h5 {

// Owns one hid_t; closes it with the matching H5*close.
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  Handle(Handle&& o) noexcept : id_(o.id_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void reset();

 private:
  hid_t id_ = -1;
};

enum class Kind { kFloat, kUInt8, kInteger };

class File {
 public:
  static File open_read(const std::string& path);
  static File create(const std::string& path);  // truncates
  const std::string& path() const { return path_; }
  hid_t id() const { return file_.get(); }
  void close();

  bool exists(const std::string& obj) const;  // every component of "a/b/c" exists
  std::vector<std::string> children(const std::string& group) const;
  std::vector<hsize_t> dims(const std::string& dset) const;
  // Reads a dataset of the given kind, converting to the memory type. Checks the stored type class
  // (kFloat: any float width; kUInt8: 1-byte unsigned; kInteger: any integer) and the rank.
  std::vector<float> read_float(const std::string& dset, int rank, std::vector<hsize_t>* shape) const;
  std::vector<double> read_double(const std::string& dset, int rank, std::vector<hsize_t>* shape) const;
  std::vector<uint8_t> read_u8(const std::string& dset, int rank, std::vector<hsize_t>* shape) const;
  // String attribute (variable or fixed length); nullopt when absent.
  std::optional<std::string> string_attr(const std::string& obj, const std::string& name) const;

  void make_group(const std::string& group);
  void write(const std::string& dset, const std::vector<hsize_t>& shape, const double* data);
  void write(const std::string& dset, const std::vector<hsize_t>& shape, const uint8_t* data);
  void set_attr(const std::string& obj, const std::string& name, const std::string& value);  // vlen UTF-8, as h5py
  void set_attr(const std::string& obj, const std::string& name, int64_t value);
  void set_attr(const std::string& obj, const std::string& name, const std::vector<double>& value);

 private:
  void read_raw(const std::string& dset, Kind kind, hid_t mem_type, int rank, std::vector<hsize_t>* shape,
                void* (*alloc)(void* vec, size_t n), void* vec) const;
  std::string path_;
  Handle file_;
};

}  // namespace rynn::data::h5
