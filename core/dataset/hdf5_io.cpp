#include "core/dataset/hdf5_io.h"

#include <cstring>

#include "core/util/error.h"

namespace egonav::dataset::h5 {
namespace {
Handle Type(hid_t id) { return Handle(id, H5Tclose); }
Handle Space(hid_t id) { return Handle(id, H5Sclose); }
Handle Attr(hid_t id) { return Handle(id, H5Aclose); }
Handle Plist(hid_t id) { return Handle(id, H5Pclose); }

// A vlen UTF-8 string type as h5py writes str attributes.
Handle VlenStringType() {
  Handle t = Type(H5Tcopy(H5T_C_S1));
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}
}  // namespace

// HDF5 closes what is still open at exit. After a failed close (a flush on a
// full disk) its tables hold a half-freed file, and that exit-time close
// crashed the process (status 139 after a clean error message). Every file
// here is closed explicitly, so the exit handler is not needed.
const bool kNoHdf5ExitHandler = (H5dont_atexit(), true);

Quiet::Quiet() {
  H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}
Quiet::~Quiet() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }

File File::Create(const std::filesystem::path& path) {
  hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (id < 0) throw Error("hdf5", path.string(), "cannot create file");
  return File(id, path.string(), /*created=*/true);
}

File File::Open(const std::filesystem::path& path, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error(what, path.string(), "file does not exist");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw Error(what, path.string(), "not an HDF5 file");
  hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw Error(what, path.string(), "cannot open HDF5 file");
  return File(id, path.string(), /*created=*/false);
}

void File::Close() {
  if (file_.get() < 0) return;
  hid_t raw = file_.Release();
  H5Fflush(raw, H5F_SCOPE_LOCAL);
  if (H5Fclose(raw) < 0) Fail("closing the file failed (disk full?)");
}

File::~File() {
  if (file_.get() < 0) return;  // closed, or moved from
  if (created_) {
    std::error_code ec;
    std::filesystem::resize_file(name_, 0, ec);  // an abandoned file: its content is not wanted
  }
  Quiet quiet;
  H5Fclose(file_.Release());  // a failure leaves the id to HDF5, which no longer closes it at exit
}

void File::Fail(const std::string& problem) const { throw Error("hdf5", name_, problem); }

Handle File::CreateGroup(const std::string& path) const {
  Handle lcpl = Plist(H5Pcreate(H5P_LINK_CREATE));
  H5Pset_create_intermediate_group(lcpl, 1);
  // No modification times: the same export gives byte-identical files.
  Handle gcpl = Plist(H5Pcreate(H5P_GROUP_CREATE));
  H5Pset_obj_track_times(gcpl, 0);
  return Handle(Check(H5Gcreate2(id(), path.c_str(), lcpl, gcpl, H5P_DEFAULT),
                      "cannot create group '" + path + "'"),
                H5Gclose);
}

bool File::Exists(const std::string& path) const {
  // Check each prefix: H5Lexists fails rather than returning false on a missing parent.
  size_t pos = 0;
  while (true) {
    pos = path.find('/', pos + 1);
    std::string prefix = path.substr(0, pos);
    if (prefix.empty() || prefix == "/") return true;
    if (H5Lexists(id(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (pos == std::string::npos) return true;
  }
}

Handle File::CreateDataset(const std::string& path, hid_t type, const std::vector<hsize_t>& shape,
                           const std::vector<hsize_t>& chunk, int gzip_level) const {
  Handle space = Space(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr));
  Handle dcpl = Plist(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_obj_track_times(dcpl, 0);  // byte-identical files for identical exports
  if (!chunk.empty()) Check(H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data()), "bad chunk", 0);
  if (gzip_level > 0) {
    if (chunk.empty()) Fail("dataset '" + path + "': gzip needs a chunked dataset");
    if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) <= 0) Fail("this HDF5 library has no gzip (deflate) filter; export without it (egonav export --hdf5-gzip 0)");
    Check(H5Pset_deflate(dcpl, static_cast<unsigned>(gzip_level)), "cannot set gzip level for '" + path + "'", 0);
  }
  Handle lcpl = Plist(H5Pcreate(H5P_LINK_CREATE));
  H5Pset_create_intermediate_group(lcpl, 1);
  return Handle(Check(H5Dcreate2(id(), path.c_str(), type, space, lcpl, dcpl, H5P_DEFAULT),
                      "cannot create dataset '" + path + "'"),
                H5Dclose);
}

void File::WriteDataset(const std::string& path, hid_t mem_type, const std::vector<hsize_t>& shape,
                        const void* data) const {
  Handle d = CreateDataset(path, mem_type, shape);
  Check(H5Dwrite(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "cannot write dataset '" + path + "'", 0);
}

void File::WriteStrings(const std::string& path, const std::vector<std::string>& values) const {
  std::vector<const char*> pointers;
  pointers.reserve(values.size());
  for (const std::string& v : values) pointers.push_back(v.c_str());
  Handle type = VlenStringType();
  WriteDataset(path, type, {static_cast<hsize_t>(values.size())}, pointers.data());
}

std::vector<std::string> File::ReadStrings(const std::string& path) const {
  Handle d = OpenDataset(path);
  Handle type = Type(H5Dget_type(d));
  if (H5Tget_class(type) != H5T_STRING) Fail("dataset '" + path + "' does not hold strings");
  const std::vector<hsize_t> shape = Shape(d, path);
  if (shape.size() != 1) Fail("dataset '" + path + "' is not one-dimensional");
  std::vector<std::string> values(shape[0]);
  if (values.empty()) return values;
  if (H5Tis_variable_str(type) > 0) {
    Handle mem = VlenStringType();
    std::vector<char*> pointers(values.size(), nullptr);
    Check(H5Dread(d, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, pointers.data()), "cannot read dataset '" + path + "'", 0);
    for (size_t i = 0; i < values.size(); ++i) {
      values[i] = pointers[i] ? pointers[i] : "";
      H5free_memory(pointers[i]);
    }
    return values;
  }
  // Fixed length: one byte more per string than stored (as ReadStringAttribute).
  const size_t size = H5Tget_size(type) + 1;
  std::string buf(size * values.size(), '\0');
  Handle mem = Type(H5Tcopy(H5T_C_S1));
  H5Tset_size(mem, size);
  H5Tset_cset(mem, H5Tget_cset(type));
  Check(H5Dread(d, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), "cannot read dataset '" + path + "'", 0);
  for (size_t i = 0; i < values.size(); ++i) values[i] = std::string(buf.c_str() + i * size);
  return values;
}

Handle File::OpenDataset(const std::string& path) const {
  if (!Exists(path)) Fail("missing dataset '" + path + "'");
  return Handle(Check(H5Dopen2(id(), path.c_str(), H5P_DEFAULT), "cannot open dataset '" + path + "'"), H5Dclose);
}

std::vector<hsize_t> File::Shape(hid_t dataset, const std::string& path) const {
  Handle space = Space(Check(H5Dget_space(dataset), "cannot read the shape of '" + path + "'"));
  int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 0) Fail("cannot read the shape of '" + path + "'");
  std::vector<hsize_t> dims(rank);
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  return dims;
}

int File::GzipLevel(hid_t dataset) const {
  Handle dcpl = Plist(Check(H5Dget_create_plist(dataset), "cannot read a dataset's creation properties"));
  unsigned flags = 0, values[1] = {0};
  size_t count = 1;
  if (H5Pget_filter_by_id2(dcpl, H5Z_FILTER_DEFLATE, &flags, &count, values, 0, nullptr, nullptr) < 0) return 0;
  return count >= 1 ? static_cast<int>(values[0]) : 0;
}

std::vector<double> File::ReadDoubles(const std::string& path, std::vector<hsize_t>* shape) const {
  Handle d = OpenDataset(path);
  Handle type = Type(H5Dget_type(d));
  H5T_class_t cls = H5Tget_class(type);
  if (cls != H5T_FLOAT && cls != H5T_INTEGER) Fail("dataset '" + path + "' is not numeric");
  std::vector<hsize_t> dims = Shape(d, path);
  size_t n = 1;
  for (hsize_t v : dims) n *= v;
  std::vector<double> out(n);
  if (n) Check(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()),
               "cannot read dataset '" + path + "'", 0);
  if (shape) *shape = dims;
  return out;
}

std::vector<int64_t> File::ReadInt64s(const std::string& path) const {
  Handle d = OpenDataset(path);
  std::vector<hsize_t> dims = Shape(d, path);
  size_t n = 1;
  for (hsize_t v : dims) n *= v;
  std::vector<int64_t> out(n);
  if (n) Check(H5Dread(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()),
               "cannot read dataset '" + path + "'", 0);
  return out;
}

void File::SetBoolAttribute(const std::string& name, bool value) const {
  Handle type = Type(H5Tenum_create(H5T_NATIVE_INT8));
  int8_t f = 0, t = 1;
  H5Tenum_insert(type, "FALSE", &f);
  H5Tenum_insert(type, "TRUE", &t);
  Handle space = Space(H5Screate(H5S_SCALAR));
  Handle a = Attr(Check(H5Acreate2(id(), name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                        "cannot create attribute '" + name + "'"));
  int8_t v = value ? 1 : 0;
  Check(H5Awrite(a, type, &v), "cannot write attribute '" + name + "'", 0);
}

void File::SetStringAttribute(const std::string& name, const std::string& value) const {
  Handle type = VlenStringType();
  Handle space = Space(H5Screate(H5S_SCALAR));
  Handle a = Attr(Check(H5Acreate2(id(), name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                        "cannot create attribute '" + name + "'"));
  const char* p = value.c_str();
  Check(H5Awrite(a, type, &p), "cannot write attribute '" + name + "'", 0);
}

void File::SetInt64Attribute(const std::string& name, int64_t value) const {
  Handle space = Space(H5Screate(H5S_SCALAR));
  Handle a = Attr(Check(H5Acreate2(id(), name.c_str(), H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT),
                        "cannot create attribute '" + name + "'"));
  Check(H5Awrite(a, H5T_NATIVE_INT64, &value), "cannot write attribute '" + name + "'", 0);
}

void File::SetDoubleAttribute(const std::string& name, double value) const {
  Handle space = Space(H5Screate(H5S_SCALAR));
  Handle a = Attr(Check(H5Acreate2(id(), name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT),
                        "cannot create attribute '" + name + "'"));
  Check(H5Awrite(a, H5T_NATIVE_DOUBLE, &value), "cannot write attribute '" + name + "'", 0);
}

bool File::HasAttribute(const std::string& name) const { return H5Aexists(id(), name.c_str()) > 0; }

double File::ReadDoubleAttribute(const std::string& name) const {
  if (!HasAttribute(name)) Fail("missing attribute '" + name + "'");
  Handle a = Attr(Check(H5Aopen(id(), name.c_str(), H5P_DEFAULT), "cannot open attribute '" + name + "'"));
  Handle type = Type(H5Aget_type(a));
  const H5T_class_t cls = H5Tget_class(type);
  Handle space = Space(H5Aget_space(a));
  if ((cls != H5T_FLOAT && cls != H5T_INTEGER) || H5Sget_simple_extent_npoints(space) != 1)
    Fail("attribute '" + name + "' is not a number");
  double value = 0;  // HDF5 converts integers and floats of any size
  Check(H5Aread(a, H5T_NATIVE_DOUBLE, &value), "cannot read attribute '" + name + "'", 0);
  return value;
}

bool File::ReadBoolAttribute(const std::string& name) const {
  if (!HasAttribute(name)) Fail("missing attribute '" + name + "'");
  Handle a = Attr(Check(H5Aopen(id(), name.c_str(), H5P_DEFAULT), "cannot open attribute '" + name + "'"));
  Handle type = Type(H5Aget_type(a));
  H5T_class_t cls = H5Tget_class(type);
  if (cls == H5T_ENUM || cls == H5T_INTEGER) {
    // Read the stored integer (an enum's base) at its own size, then widen.
    Handle base = Type(cls == H5T_ENUM ? H5Tget_super(type) : H5Tcopy(type));
    Handle native = Type(H5Tget_native_type(base, H5T_DIR_ASCEND));
    size_t size = H5Tget_size(native);
    if (size == 0 || size > 8) Fail("attribute '" + name + "' has an unexpected integer size");
    int64_t raw = 0;
    if (cls == H5T_ENUM) {
      Handle mem = Type(H5Tget_native_type(type, H5T_DIR_ASCEND));
      Check(H5Aread(a, mem, &raw), "cannot read attribute '" + name + "'", 0);
    } else {
      Check(H5Aread(a, H5T_NATIVE_INT64, &raw), "cannot read attribute '" + name + "'", 0);
      return raw != 0;
    }
    // little-endian host: the low `size` bytes hold the value
    int64_t value = 0;
    std::memcpy(&value, &raw, size);
    return value != 0;
  }
  Fail("attribute '" + name + "' is not a boolean (enum or integer)");
}

std::string File::ReadStringAttribute(const std::string& name) const {
  if (!HasAttribute(name)) Fail("missing attribute '" + name + "'");
  Handle a = Attr(Check(H5Aopen(id(), name.c_str(), H5P_DEFAULT), "cannot open attribute '" + name + "'"));
  Handle type = Type(H5Aget_type(a));
  if (H5Tget_class(type) != H5T_STRING) Fail("attribute '" + name + "' is not a string");
  Handle space = Space(H5Aget_space(a));
  if (H5Sget_simple_extent_npoints(space) != 1) Fail("attribute '" + name + "' is not a single string");
  if (H5Tis_variable_str(type) > 0) {
    Handle mem = VlenStringType();
    char* p = nullptr;
    Check(H5Aread(a, mem, &p), "cannot read attribute '" + name + "'", 0);
    std::string value = p ? p : "";
    H5free_memory(p);
    return value;
  }
  // One byte more than stored: a NULLTERM memory type of the stored size
  // would drop the last character of a NULLPAD string (h5py's np.bytes_).
  size_t size = H5Tget_size(type) + 1;
  std::string buf(size, '\0');
  Handle mem = Type(H5Tcopy(H5T_C_S1));
  H5Tset_size(mem, size);
  H5Tset_cset(mem, H5Tget_cset(type));  // HDF5 converts no UTF-8 string to ASCII
  Check(H5Aread(a, mem, buf.data()), "cannot read attribute '" + name + "'", 0);
  buf.resize(std::strlen(buf.c_str()));
  return buf;
}

std::vector<std::string> File::ListGroup(const std::string& path) const {
  if (!Exists(path)) Fail("missing group '" + path + "'");
  Handle g = Handle(Check(H5Gopen2(id(), path.c_str(), H5P_DEFAULT), "cannot open group '" + path + "'"), H5Gclose);
  H5G_info_t info;
  Check(H5Gget_info(g, &info), "cannot read group '" + path + "'", 0);
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    ssize_t len = H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (len < 0) continue;
    std::string name(static_cast<size_t>(len), '\0');
    H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size() + 1, H5P_DEFAULT);
    names.push_back(name);
  }
  return names;
}

}  // namespace egonav::dataset::h5
