#include "data/hdf5_file.h"

#include "core/check.h"

namespace rynn::data::h5 {

namespace {

void quiet() {
  static bool done = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

template <class T>
void* resize_vec(void* v, size_t n) {
  auto* vec = static_cast<std::vector<T>*>(v);
  vec->resize(n);
  return vec->data();
}

}  // namespace

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = o.id_;
    o.id_ = -1;
  }
  return *this;
}

void Handle::reset() {
  if (id_ < 0) return;
  switch (H5Iget_type(id_)) {
    case H5I_FILE: H5Fclose(id_); break;
    case H5I_GROUP: H5Gclose(id_); break;
    case H5I_DATASET: H5Dclose(id_); break;
    case H5I_DATASPACE: H5Sclose(id_); break;
    case H5I_DATATYPE: H5Tclose(id_); break;
    case H5I_ATTR: H5Aclose(id_); break;
    case H5I_GENPROP_LST: H5Pclose(id_); break;
    default: break;
  }
  id_ = -1;
}

File File::open_read(const std::string& path) {
  quiet();
  File f;
  f.path_ = path;
  if (H5Fis_hdf5(path.c_str()) <= 0) throw_error(path, ": not a readable HDF5 file (missing, truncated or corrupt)");
  f.file_ = Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!f.file_.valid()) throw_error(path, ": cannot open HDF5 file (truncated or corrupt)");
  return f;
}

File File::create(const std::string& path) {
  quiet();
  File f;
  f.path_ = path;
  f.file_ = Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  if (!f.file_.valid()) throw_error(path, ": cannot create HDF5 file");
  return f;
}

void File::close() {
  if (file_.valid() && H5Fclose(file_.get()) < 0) {
    throw_error(path_, ": closing the HDF5 file failed");
  }
  // H5Fclose already released the id; drop it without closing twice.
  Handle dead(-1);
  file_ = std::move(dead);
}

bool File::exists(const std::string& obj) const {
  size_t pos = 0;
  while (true) {
    size_t next = obj.find('/', pos);
    std::string prefix = obj.substr(0, next);
    if (H5Lexists(file_.get(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (next == std::string::npos) return true;
    pos = next + 1;
  }
}

std::vector<std::string> File::children(const std::string& group) const {
  Handle g(H5Gopen2(file_.get(), group.c_str(), H5P_DEFAULT));
  if (!g.valid()) throw_error(path_, ": /", group, ": missing group");
  H5G_info_t info;
  if (H5Gget_info(g.get(), &info) < 0) throw_error(path_, ": /", group, ": cannot list (corrupt file?)");
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    ssize_t n = H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (n < 0) throw_error(path_, ": /", group, ": cannot read link names (corrupt file?)");
    std::string s(size_t(n) + 1, '\0');
    H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, s.data(), s.size(), H5P_DEFAULT);
    s.resize(size_t(n));
    names.push_back(s);
  }
  return names;
}

std::vector<hsize_t> File::dims(const std::string& dset) const {
  Handle d(H5Dopen2(file_.get(), dset.c_str(), H5P_DEFAULT));
  if (!d.valid()) throw_error(path_, ": /", dset, ": missing dataset");
  Handle s(H5Dget_space(d.get()));
  int rank = H5Sget_simple_extent_ndims(s.get());
  if (rank < 0) throw_error(path_, ": /", dset, ": bad dataspace");
  std::vector<hsize_t> shape(static_cast<size_t>(rank));
  H5Sget_simple_extent_dims(s.get(), shape.data(), nullptr);
  return shape;
}

void File::read_raw(const std::string& dset, Kind kind, hid_t mem_type, int rank, std::vector<hsize_t>* shape,
                    void* (*alloc)(void*, size_t), void* vec) const {
  Handle d(H5Dopen2(file_.get(), dset.c_str(), H5P_DEFAULT));
  if (!d.valid()) throw_error(path_, ": /", dset, ": missing dataset");
  Handle t(H5Dget_type(d.get()));
  H5T_class_t cls = H5Tget_class(t.get());
  const bool ok = kind == Kind::kFloat     ? cls == H5T_FLOAT
                  : kind == Kind::kInteger ? cls == H5T_INTEGER
                                           : (cls == H5T_INTEGER && H5Tget_size(t.get()) == 1 && H5Tget_sign(t.get()) == H5T_SGN_NONE);
  if (!ok) {
    const char* want = kind == Kind::kFloat ? "float32/float64" : kind == Kind::kInteger ? "an integer type" : "uint8";
    throw_error(path_, ": /", dset, ": wrong dtype (expected ", want, ")");
  }
  Handle s(H5Dget_space(d.get()));
  int r = H5Sget_simple_extent_ndims(s.get());
  if (r != rank) throw_error(path_, ": /", dset, ": wrong shape: rank ", r, ", expected ", rank);
  shape->assign(size_t(r), 0);
  H5Sget_simple_extent_dims(s.get(), shape->data(), nullptr);
  size_t n = 1;
  for (hsize_t x : *shape) n *= size_t(x);
  if (n > (size_t(1) << 34)) throw_error(path_, ": /", dset, ": too large");
  void* buf = alloc(vec, n);
  if (n && H5Dread(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0)
    throw_error(path_, ": /", dset, ": read failed (truncated or corrupt file)");
}

std::vector<float> File::read_float(const std::string& dset, int rank, std::vector<hsize_t>* shape) const {
  std::vector<float> v;
  read_raw(dset, Kind::kFloat, H5T_NATIVE_FLOAT, rank, shape, resize_vec<float>, &v);
  return v;
}

std::vector<double> File::read_double(const std::string& dset, int rank, std::vector<hsize_t>* shape) const {
  std::vector<double> v;
  read_raw(dset, Kind::kFloat, H5T_NATIVE_DOUBLE, rank, shape, resize_vec<double>, &v);
  return v;
}

std::vector<uint8_t> File::read_u8(const std::string& dset, int rank, std::vector<hsize_t>* shape) const {
  std::vector<uint8_t> v;
  read_raw(dset, Kind::kUInt8, H5T_NATIVE_UINT8, rank, shape, resize_vec<uint8_t>, &v);
  return v;
}

std::optional<std::string> File::string_attr(const std::string& obj, const std::string& name) const {
  if (H5Aexists_by_name(file_.get(), obj.c_str(), name.c_str(), H5P_DEFAULT) <= 0) return std::nullopt;
  Handle a(H5Aopen_by_name(file_.get(), obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT));
  if (!a.valid()) throw_error(path_, ": /", obj, " attribute ", name, ": cannot open");
  Handle t(H5Aget_type(a.get()));
  if (H5Tget_class(t.get()) != H5T_STRING) throw_error(path_, ": /", obj, " attribute ", name, ": not a string");
  Handle space(H5Aget_space(a.get()));
  if (H5Sget_simple_extent_npoints(space.get()) != 1) throw_error(path_, ": /", obj, " attribute ", name, ": not a scalar string");
  if (H5Tis_variable_str(t.get()) > 0) {
    Handle mt(H5Tcopy(H5T_C_S1));
    H5Tset_size(mt.get(), H5T_VARIABLE);
    H5Tset_cset(mt.get(), H5Tget_cset(t.get()));
    char* s = nullptr;
    if (H5Aread(a.get(), mt.get(), &s) < 0) throw_error(path_, ": /", obj, " attribute ", name, ": read failed");
    std::string out = s ? s : "";
    H5free_memory(s);
    return out;
  }
  size_t n = H5Tget_size(t.get());
  if (n > (size_t(1) << 26)) throw_error(path_, ": /", obj, " attribute ", name, ": too long");
  std::string out(n, '\0');
  Handle mt(H5Tcopy(H5T_C_S1));
  H5Tset_size(mt.get(), n);
  if (n && H5Aread(a.get(), mt.get(), out.data()) < 0) throw_error(path_, ": /", obj, " attribute ", name, ": read failed");
  while (!out.empty() && out.back() == '\0') out.pop_back();
  return out;
}

void File::make_group(const std::string& group) {
  // No modification times in the file: the same demos give byte-identical files.
  Handle gcpl(H5Pcreate(H5P_GROUP_CREATE));
  H5Pset_obj_track_times(gcpl.get(), false);
  Handle g(H5Gcreate2(file_.get(), group.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT));
  if (!g.valid()) throw_error(path_, ": /", group, ": cannot create group");
}

namespace {
void write_dataset(hid_t file, const std::string& path, const std::string& dset, const std::vector<hsize_t>& shape,
                   hid_t file_type, hid_t mem_type, const void* data) {
  Handle s(H5Screate_simple(int(shape.size()), shape.data(), nullptr));
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_obj_track_times(dcpl.get(), false);
  Handle d(H5Dcreate2(file, dset.c_str(), file_type, s.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
  if (!d.valid()) throw_error(path, ": /", dset, ": cannot create dataset");
  size_t n = 1;
  for (hsize_t x : shape) n *= size_t(x);
  if (n && H5Dwrite(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) throw_error(path, ": /", dset, ": write failed");
}
}  // namespace

void File::write(const std::string& dset, const std::vector<hsize_t>& shape, const double* data) {
  write_dataset(file_.get(), path_, dset, shape, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, data);
}

void File::write(const std::string& dset, const std::vector<hsize_t>& shape, const uint8_t* data) {
  write_dataset(file_.get(), path_, dset, shape, H5T_STD_U8LE, H5T_NATIVE_UINT8, data);
}

void File::set_attr(const std::string& obj, const std::string& name, const std::string& value) {
  Handle t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t.get(), H5T_VARIABLE);
  H5Tset_cset(t.get(), H5T_CSET_UTF8);
  Handle s(H5Screate(H5S_SCALAR));
  Handle a(H5Acreate_by_name(file_.get(), obj.c_str(), name.c_str(), t.get(), s.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  const char* p = value.c_str();
  if (!a.valid() || H5Awrite(a.get(), t.get(), &p) < 0) throw_error(path_, ": /", obj, " attribute ", name, ": write failed");
}

void File::set_attr(const std::string& obj, const std::string& name, int64_t value) {
  Handle s(H5Screate(H5S_SCALAR));
  Handle a(H5Acreate_by_name(file_.get(), obj.c_str(), name.c_str(), H5T_STD_I64LE, s.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!a.valid() || H5Awrite(a.get(), H5T_NATIVE_INT64, &value) < 0) throw_error(path_, ": /", obj, " attribute ", name, ": write failed");
}

void File::set_attr(const std::string& obj, const std::string& name, const std::vector<double>& value) {
  hsize_t n = value.size();
  Handle s(H5Screate_simple(1, &n, nullptr));
  Handle a(H5Acreate_by_name(file_.get(), obj.c_str(), name.c_str(), H5T_IEEE_F64LE, s.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!a.valid() || (n && H5Awrite(a.get(), H5T_NATIVE_DOUBLE, value.data()) < 0))
    throw_error(path_, ": /", obj, " attribute ", name, ": write failed");
}

}  // namespace rynn::data::h5
