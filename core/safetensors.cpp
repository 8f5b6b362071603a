#include "core/safetensors.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>

#include "core/check.h"

namespace rynn {

namespace {

size_t dtype_bytes(const std::string& d) {
  if (d == "F32" || d == "I32") return 4;
  if (d == "F16" || d == "BF16") return 2;
  if (d == "F64" || d == "I64") return 8;
  if (d == "U8" || d == "BOOL") return 1;
  return 0;
}

float half_to_float(uint16_t h) {
  uint32_t sign = (uint32_t)(h & 0x8000) << 16;
  uint32_t exp = (h >> 10) & 0x1f, mant = h & 0x3ff;
  uint32_t bits;
  if (exp == 0) {
    if (mant == 0) {
      bits = sign;
    } else {  // subnormal: normalise
      int e = -1;
      do {
        mant <<= 1;
        ++e;
      } while (!(mant & 0x400));
      bits = sign | ((uint32_t)(127 - 15 - e) << 23) | ((mant & 0x3ff) << 13);
    }
  } else if (exp == 31) {
    bits = sign | 0x7f800000u | (mant << 13);
  } else {
    bits = sign | ((exp + 127 - 15) << 23) | (mant << 13);
  }
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

std::string read_whole_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_error(path, ": cannot open file");
  in.seekg(0, std::ios::end);
  std::streamoff n = in.tellg();
  if (n < 0) throw_error(path, ": cannot read file");
  std::string s((size_t)n, '\0');
  in.seekg(0);
  in.read(s.data(), n);
  if (!in) throw_error(path, ": short read");
  return s;
}

Tensor decode_entry(const SafetensorsEntry& e, const uint8_t* data, const std::string& file) {
  const uint8_t* p = data + e.begin;
  int64_t n = numel(e.shape);
  if (e.dtype == "F32") {
    Tensor t = Tensor::empty(e.shape);
    std::memcpy(t.data(), p, n * 4);
    return t;
  }
  if (e.dtype == "F16" || e.dtype == "BF16") {
    Tensor t = Tensor::empty(e.shape);
    float* o = t.data();
    bool bf = e.dtype == "BF16";
    for (int64_t i = 0; i < n; ++i) {
      uint16_t h;
      std::memcpy(&h, p + 2 * i, 2);
      if (bf) {
        uint32_t bits = (uint32_t)h << 16;
        std::memcpy(&o[i], &bits, 4);
      } else {
        o[i] = half_to_float(h);
      }
    }
    return t;
  }
  if (e.dtype == "F64") {
    Tensor t = Tensor::empty(e.shape);
    for (int64_t i = 0; i < n; ++i) {
      double d;
      std::memcpy(&d, p + 8 * i, 8);
      t.data()[i] = (float)d;
    }
    return t;
  }
  if (e.dtype == "I64") {
    Tensor t = Tensor::empty(e.shape, DType::I64);
    std::memcpy(t.data_i64(), p, n * 8);
    return t;
  }
  if (e.dtype == "I32") {
    Tensor t = Tensor::empty(e.shape, DType::I64);
    for (int64_t i = 0; i < n; ++i) {
      int32_t v;
      std::memcpy(&v, p + 4 * i, 4);
      t.data_i64()[i] = v;
    }
    return t;
  }
  if (e.dtype == "U8" || e.dtype == "BOOL") {
    Tensor t = Tensor::empty(e.shape, DType::U8);
    std::memcpy(t.data_u8(), p, n);
    return t;
  }
  throw_error(file, ": tensor ", e.name, ": unsupported dtype ", e.dtype);
}

}  // namespace

SafetensorsHeader parse_safetensors_header(const uint8_t* bytes, size_t size, const std::string& file) {
  if (size < 8) throw_error(file, ": not a safetensors file (", size, " bytes, shorter than the 8-byte header length)");
  uint64_t hlen = 0;
  for (int i = 7; i >= 0; --i) hlen = (hlen << 8) | bytes[i];
  if (hlen > size - 8)
    throw_error(file, ": header length ", hlen, " exceeds the file size ", size, " (truncated or not safetensors)");
  if (hlen > (100u << 20)) throw_error(file, ": header length ", hlen, " is implausibly large");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(reinterpret_cast<const char*>(bytes + 8), reinterpret_cast<const char*>(bytes + 8 + hlen));
  } catch (const std::exception& ex) {
    throw_error(file, ": header is not valid JSON (", ex.what(), ")");
  }
  if (!j.is_object()) throw_error(file, ": header is not a JSON object");
  SafetensorsHeader h;
  h.data_start = 8 + hlen;
  const uint64_t data_size = size - h.data_start;
  std::vector<std::pair<uint64_t, uint64_t>> ranges;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& name = it.key();
    const auto& v = it.value();
    if (name == "__metadata__") {
      if (!v.is_object()) throw_error(file, ": __metadata__ is not an object");
      for (auto m = v.begin(); m != v.end(); ++m) {
        if (!m.value().is_string()) throw_error(file, ": __metadata__.", m.key(), " is not a string");
        h.metadata[m.key()] = m.value().get<std::string>();
      }
      continue;
    }
    if (!v.is_object()) throw_error(file, ": tensor ", name, ": entry is not an object");
    SafetensorsEntry e;
    e.name = name;
    if (!v.contains("dtype") || !v["dtype"].is_string()) throw_error(file, ": tensor ", name, ": missing dtype");
    e.dtype = v["dtype"].get<std::string>();
    size_t es = dtype_bytes(e.dtype);
    if (es == 0) throw_error(file, ": tensor ", name, ": unsupported dtype ", e.dtype);
    if (!v.contains("shape") || !v["shape"].is_array()) throw_error(file, ": tensor ", name, ": missing shape");
    uint64_t count = 1;
    for (auto& d : v["shape"]) {
      if (!d.is_number_unsigned()) throw_error(file, ": tensor ", name, ": shape has a non-integer or negative entry");
      uint64_t dv = d.get<uint64_t>();
      if (dv > (uint64_t(1) << 40) || (dv && count > std::numeric_limits<uint64_t>::max() / dv / 8))
        throw_error(file, ": tensor ", name, ": shape too large");
      count *= dv;
      e.shape.push_back((int64_t)dv);
    }
    if (!v.contains("data_offsets") || !v["data_offsets"].is_array() || v["data_offsets"].size() != 2 ||
        !v["data_offsets"][0].is_number_unsigned() || !v["data_offsets"][1].is_number_unsigned())
      throw_error(file, ": tensor ", name, ": data_offsets must be [begin, end]");
    e.begin = v["data_offsets"][0].get<uint64_t>();
    e.end = v["data_offsets"][1].get<uint64_t>();
    if (e.begin > e.end || e.end > data_size)
      throw_error(file, ": tensor ", name, ": data_offsets [", e.begin, ",", e.end, "] outside the data section of ",
                  data_size, " bytes (truncated file?)");
    if (e.end - e.begin != count * es)
      throw_error(file, ": tensor ", name, ": ", e.end - e.begin, " bytes of data for shape with ", count, " ", e.dtype,
                  " elements");
    ranges.push_back({e.begin, e.end});
    h.entries.push_back(std::move(e));
  }
  std::sort(ranges.begin(), ranges.end());
  for (size_t i = 1; i < ranges.size(); ++i)
    if (ranges[i].first < ranges[i - 1].second) throw_error(file, ": tensors overlap in the data section");
  return h;
}

std::map<std::string, Tensor> load_safetensors(const std::string& path, std::map<std::string, std::string>* metadata) {
  const std::string suffix = ".index.json";
  if (path.size() > suffix.size() && path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0) {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(read_whole_file(path));
    } catch (const nlohmann::json::exception& ex) {
      throw_error(path, ": not valid JSON (", ex.what(), ")");
    }
    if (!j.contains("weight_map") || !j["weight_map"].is_object()) throw_error(path, ": missing weight_map");
    std::set<std::string> shards;
    for (auto& [name, f] : j["weight_map"].items()) {
      if (!f.is_string()) throw_error(path, ": weight_map.", name, " is not a file name");
      shards.insert(f.get<std::string>());
    }
    std::filesystem::path dir = std::filesystem::path(path).parent_path();
    std::map<std::string, Tensor> all;
    for (auto& s : shards) {
      auto part = load_safetensors((dir / s).string(), metadata);
      for (auto& [k, v] : part) all[k] = v;
    }
    for (auto& [name, f] : j["weight_map"].items())
      if (!all.count(name)) throw_error(path, ": ", name, " is listed in weight_map but not in ", f.get<std::string>());
    return all;
  }
  std::string bytes = read_whole_file(path);
  const uint8_t* p = reinterpret_cast<const uint8_t*>(bytes.data());
  SafetensorsHeader h = parse_safetensors_header(p, bytes.size(), path);
  std::map<std::string, Tensor> out;
  for (auto& e : h.entries) out[e.name] = decode_entry(e, p + h.data_start, path);
  if (metadata)
    for (auto& [k, v] : h.metadata) (*metadata)[k] = v;
  return out;
}

void write_file_atomic(const std::string& path, const std::string& bytes) {
  std::filesystem::path target(path);
  std::filesystem::path tmp = target;
  tmp += ".tmp." + std::to_string(::getpid());
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw_error(path, ": cannot create ", tmp.string(), " (", std::strerror(errno), ")");
  size_t off = 0;
  while (off < bytes.size()) {
    ssize_t w = ::write(fd, bytes.data() + off, bytes.size() - off);
    if (w < 0) {
      ::close(fd);
      ::unlink(tmp.c_str());
      throw_error(path, ": write failed (", std::strerror(errno), ")");
    }
    off += (size_t)w;
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    ::unlink(tmp.c_str());
    throw_error(path, ": fsync/close failed (", std::strerror(errno), ")");
  }
  if (::rename(tmp.c_str(), target.c_str()) != 0) {
    ::unlink(tmp.c_str());
    throw_error(path, ": rename failed (", std::strerror(errno), ")");
  }
}

void save_safetensors(const std::string& path, const std::map<std::string, Tensor>& tensors,
                      const std::map<std::string, std::string>& metadata) {
  nlohmann::json j = nlohmann::json::object();
  if (!metadata.empty()) j["__metadata__"] = metadata;
  uint64_t off = 0;
  std::vector<std::pair<const Tensor*, std::string>> order;
  for (auto& [name, t] : tensors) {
    RYNN_CHECK(t.defined()) << "save_safetensors: tensor " << name << " is undefined";
    const char* dt = t.dtype() == DType::F32 ? "F32" : t.dtype() == DType::I64 ? "I64" : "U8";
    uint64_t nb = t.numel() * dtype_size(t.dtype());
    j[name] = {{"dtype", dt}, {"shape", t.shape()}, {"data_offsets", {off, off + nb}}};
    off += nb;
    order.push_back({&t, name});
  }
  std::string header = j.dump();
  while ((header.size() + 8) % 8) header.push_back(' ');
  std::string out;
  out.reserve(8 + header.size() + off);
  uint64_t hl = header.size();
  for (int i = 0; i < 8; ++i) out.push_back((char)((hl >> (8 * i)) & 0xff));
  out += header;
  for (auto& [t, name] : order) {
    Tensor c = t->contiguous();
    const char* p = static_cast<const char*>(c.impl()->storage->data()) + c.offset() * dtype_size(c.dtype());
    out.append(p, c.numel() * dtype_size(c.dtype()));
  }
  write_file_atomic(path, out);
}

}  // namespace rynn
