// Thin RAII and error helpers over the HDF5 C API, used by the ALOHA exporter
// and reader. Every failure throws Error("hdf5", file, what failed) instead of
// HDF5's own stack printout (automatic error printing is switched off while a
// Quiet object lives).
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace egonav::dataset::h5 {

// Owns an HDF5 identifier and closes it with the matching H5*close.
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() { Reset(); }
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      Reset();
      id_ = o.id_;
      close_ = o.close_;
      o.id_ = -1;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  operator hid_t() const { return id_; }
  hid_t Release() {  // gives up ownership without closing
    hid_t id = id_;
    id_ = -1;
    return id;
  }
  void Reset() {
    if (id_ >= 0 && close_) close_(id_);
    id_ = -1;
  }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

// Switches off HDF5's automatic error printing for its lifetime.
class Quiet {
 public:
  Quiet();
  ~Quiet();

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// `file` names the HDF5 file in errors.
class File {
 public:
  static File Create(const std::filesystem::path& path);  // truncates
  static File Open(const std::filesystem::path& path, const std::string& what);   // read-only
  // A file not closed by Close() is being abandoned after an error: one that
  // was created is emptied first (so that HDF5's closing flush has room on a
  // full disk), then closed; a close that fails lets the id go (HDF5 1.10
  // keeps a half-freed file after a failed close).
  ~File();
  File(File&&) = default;
  File& operator=(File&&) = default;
  hid_t id() const { return file_.get(); }
  const std::string& name() const { return name_; }
  void Close();  // flushes; throws if HDF5 reports an error

  [[noreturn]] void Fail(const std::string& problem) const;
  hid_t Check(hid_t id, const std::string& problem) const {
    if (id < 0) Fail(problem);
    return id;
  }
  void Check(herr_t status, const std::string& problem, int) const {
    if (status < 0) Fail(problem);
  }

  Handle CreateGroup(const std::string& path) const;
  bool Exists(const std::string& path) const;  // every link on the path exists
  // Creates a dataset of the given element type and shape; chunk empty =
  // contiguous. gzip_level 1..9 compresses each chunk with HDF5's deflate
  // filter (what h5py's compression="gzip" writes; readers decompress
  // transparently), 0 stores it as is; it needs a chunked dataset.
  Handle CreateDataset(const std::string& path, hid_t type, const std::vector<hsize_t>& shape,
                       const std::vector<hsize_t>& chunk = {}, int gzip_level = 0) const;
  void WriteDataset(const std::string& path, hid_t mem_type, const std::vector<hsize_t>& shape,
                    const void* data) const;
  Handle OpenDataset(const std::string& path) const;  // "missing dataset '<path>'" if absent
  std::vector<hsize_t> Shape(hid_t dataset, const std::string& path) const;
  int GzipLevel(hid_t dataset) const;  // the dataset's deflate level, 0 when it has no deflate filter
  // Reads a whole numeric dataset converted to double / int64.
  std::vector<double> ReadDoubles(const std::string& path, std::vector<hsize_t>* shape = nullptr) const;
  std::vector<int64_t> ReadInt64s(const std::string& path) const;
  // A 1-D dataset of strings: written vlen UTF-8 (h5py reads them as bytes,
  // .asstr() as str); read from vlen or fixed-length strings.
  void WriteStrings(const std::string& path, const std::vector<std::string>& values) const;
  std::vector<std::string> ReadStrings(const std::string& path) const;

  // Root-group attributes.
  void SetBoolAttribute(const std::string& name, bool value) const;  // h5py-style enum {FALSE, TRUE}
  void SetStringAttribute(const std::string& name, const std::string& value) const;  // vlen UTF-8
  void SetInt64Attribute(const std::string& name, int64_t value) const;
  void SetDoubleAttribute(const std::string& name, double value) const;
  bool HasAttribute(const std::string& name) const;
  bool ReadBoolAttribute(const std::string& name) const;  // enum, integer or bool-like
  std::string ReadStringAttribute(const std::string& name) const;  // vlen or fixed
  double ReadDoubleAttribute(const std::string& name) const;       // any numeric attribute, one value

  // Names of the links in a group, in name order.
  std::vector<std::string> ListGroup(const std::string& path) const;

 private:
  File(hid_t file, std::string name, bool created)
      : file_(file, H5Fclose), name_(std::move(name)), created_(created) {}
  Handle file_;
  std::string name_;
  bool created_ = false;
};

}  // namespace egonav::dataset::h5
