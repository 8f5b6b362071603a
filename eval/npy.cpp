#include "eval/npy.h"

#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

#include "core/check.h"

namespace rynn::eval {

std::string NpyArray::shape_str() const {
  std::string s = "(";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

namespace {

constexpr char kMagic[] = "\x93NUMPY";

// Value of `key` in the header dict: the text after "'key':" up to the next top-level ',' or '}'
// (a parenthesised shape tuple is kept whole).
std::string dict_value(const std::string& path, const std::string& header, const std::string& key) {
  size_t k = header.find("'" + key + "'");
  if (k == std::string::npos) k = header.find("\"" + key + "\"");
  if (k == std::string::npos) throw_error(path, ": .npy header has no '", key, "' field");
  size_t colon = header.find(':', k);
  if (colon == std::string::npos) throw_error(path, ": .npy header: malformed '", key, "' field");
  size_t i = colon + 1;
  while (i < header.size() && header[i] == ' ') ++i;
  size_t end = i;
  if (i < header.size() && header[i] == '(') {
    end = header.find(')', i);
    if (end == std::string::npos) throw_error(path, ": .npy header: unterminated shape tuple");
    return header.substr(i, end - i + 1);
  }
  while (end < header.size() && header[end] != ',' && header[end] != '}') ++end;
  std::string v = header.substr(i, end - i);
  while (!v.empty() && v.back() == ' ') v.pop_back();
  return v;
}

std::vector<int64_t> parse_shape(const std::string& path, const std::string& tuple) {
  std::vector<int64_t> shape;
  std::string inner = tuple.substr(1, tuple.size() - 2);
  size_t i = 0;
  while (i < inner.size()) {
    while (i < inner.size() && (inner[i] == ' ' || inner[i] == ',')) ++i;
    if (i >= inner.size()) break;
    size_t j = i;
    while (j < inner.size() && inner[j] >= '0' && inner[j] <= '9') ++j;
    if (j == i || j - i > 15) throw_error(path, ": .npy header: bad shape ", tuple);
    shape.push_back(std::stoll(inner.substr(i, j - i)));
    i = j;
    while (i < inner.size() && inner[i] == 'L') ++i;  // Python 2 longs
    if (i < inner.size() && inner[i] != ',' && inner[i] != ' ') throw_error(path, ": .npy header: bad shape ", tuple);
  }
  return shape;
}

}  // namespace

NpyArray read_npy(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw_error(path, ": cannot open file");
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (f.bad()) throw_error(path, ": read error");
  return parse_npy(bytes, path);
}

NpyArray parse_npy(const std::string& bytes, const std::string& path) {
  if (bytes.size() < 10 || bytes.compare(0, 6, kMagic, 6) != 0) throw_error(path, ": not a .npy file (bad magic)");
  const int major = uint8_t(bytes[6]);
  size_t header_len, offset;
  if (major == 1) {
    header_len = uint8_t(bytes[8]) | (size_t(uint8_t(bytes[9])) << 8);
    offset = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) throw_error(path, ": truncated .npy header");
    header_len = 0;
    for (int i = 0; i < 4; ++i) header_len |= size_t(uint8_t(bytes[8 + i])) << (8 * i);
    offset = 12;
  } else {
    throw_error(path, ": unsupported .npy format version ", major);
  }
  if (bytes.size() < offset + header_len) throw_error(path, ": truncated .npy header");
  const std::string header = bytes.substr(offset, header_len);
  offset += header_len;

  std::string descr = dict_value(path, header, "descr");
  if (descr.size() >= 2 && (descr.front() == '\'' || descr.front() == '"')) descr = descr.substr(1, descr.size() - 2);
  NpyArray a;
  size_t item;
  if (descr == "<f4") {
    a.float32 = true;
    item = 4;
  } else if (descr == "<f8") {
    item = 8;
  } else {
    throw_error(path, ": dtype '", descr, "' is not supported (need float32 '<f4' or float64 '<f8')");
  }
  const std::string fortran = dict_value(path, header, "fortran_order");
  if (fortran == "True") throw_error(path, ": Fortran-order arrays are not supported (save with C order)");
  if (fortran != "False") throw_error(path, ": .npy header: bad fortran_order '", fortran, "'");
  const std::string tuple = dict_value(path, header, "shape");
  if (tuple.empty() || tuple.front() != '(') throw_error(path, ": .npy header: bad shape '", tuple, "'");
  a.shape = parse_shape(path, tuple);

  size_t count = 1;
  for (int64_t d : a.shape) {
    if (d != 0 && count > std::numeric_limits<size_t>::max() / 16 / size_t(d))
      throw_error(path, ": .npy shape ", a.shape_str(), " is too large");
    count *= size_t(d);
  }
  const size_t need = count * item, have = bytes.size() - offset;
  if (have < need)
    throw_error(path, ": truncated: shape ", a.shape_str(), " ", a.float32 ? "float32" : "float64", " needs ", need,
                " data bytes, file has ", have);
  a.data.resize(count);
  const char* p = bytes.data() + offset;
  if (a.float32) {
    for (size_t i = 0; i < count; ++i) {
      float v;
      std::memcpy(&v, p + 4 * i, 4);
      a.data[i] = v;
    }
  } else {
    std::memcpy(a.data.data(), p, need);
  }
  return a;
}

Eigen::MatrixXd read_npy_matrix(const std::string& path) {
  NpyArray a = read_npy(path);
  if (a.shape.size() != 2)
    throw_error(path, ": expected a 2-D array (N samples x D features), got shape ", a.shape_str());
  Eigen::MatrixXd m(a.shape[0], a.shape[1]);
  for (int64_t i = 0; i < a.shape[0]; ++i)
    for (int64_t j = 0; j < a.shape[1]; ++j) m(i, j) = a.data[size_t(i) * a.shape[1] + j];
  return m;
}

void write_npy(const std::string& path, const std::vector<int64_t>& shape, const std::vector<double>& data,
               bool float32) {
  size_t count = 1;
  for (int64_t d : shape) count *= size_t(d);
  RYNN_CHECK(count == data.size()) << "write_npy: " << path << ": shape holds " << count << " values, got "
                                   << data.size();
  std::string dict = std::string("{'descr': '") + (float32 ? "<f4" : "<f8") + "', 'fortran_order': False, 'shape': (";
  for (size_t i = 0; i < shape.size(); ++i) dict += (i ? ", " : "") + std::to_string(shape[i]);
  dict += shape.size() == 1 ? ",), }" : "), }";
  // Pad with spaces so that magic + length + header + '\n' is a multiple of 64 (as numpy does).
  size_t total = 10 + dict.size() + 1;
  dict.append((64 - total % 64) % 64, ' ');
  dict += '\n';
  RYNN_CHECK(dict.size() < 65536) << "write_npy: header too long";
  std::string out(kMagic, 6);
  out += char(1);
  out += char(0);
  out += char(dict.size() & 0xff);
  out += char(dict.size() >> 8);
  out += dict;
  const size_t start = out.size();
  out.resize(start + count * (float32 ? 4 : 8));
  for (size_t i = 0; i < count; ++i) {
    if (float32) {
      float v = float(data[i]);
      std::memcpy(&out[start + 4 * i], &v, 4);
    } else {
      std::memcpy(&out[start + 8 * i], &data[i], 8);
    }
  }
  std::ofstream f(path, std::ios::binary);
  if (!f) throw_error(path, ": cannot write file");
  f.write(out.data(), std::streamsize(out.size()));
  if (!f) throw_error(path, ": write failed");
}

void write_npy(const std::string& path, const Eigen::MatrixXd& m, bool float32) {
  std::vector<double> d(size_t(m.rows()) * m.cols());
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) d[size_t(i) * m.cols() + j] = m(i, j);
  write_npy(path, {int64_t(m.rows()), int64_t(m.cols())}, d, float32);
}

}  // namespace rynn::eval
