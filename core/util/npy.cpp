#include "core/util/npy.h"

#include <cstring>
#include <fstream>
#include <sstream>

#include "core/util/atomic_file.h"

namespace egonav {
namespace {

constexpr char kMagic[] = "\x93NUMPY";
constexpr size_t kMagicLen = 6;

size_t ItemSizeOf(const std::string& dtype, const std::string& where) {
  static const char* kKnown[] = {"<f4", "<f8", "<i8", "<i4", "<i2", "<u2", "|u1", "|i1", "|b1",
                                 "<u4", "<u8", "<f2"};
  for (const char* k : kKnown) {
    if (dtype == k) return static_cast<size_t>(std::stoi(dtype.substr(2)));
  }
  throw Error("npy", where, "unsupported dtype '" + dtype +
                                "' (supported: little-endian ints, floats, uint8, bool)");
}

// Returns the text of the value of `'key':` in the header dict.
std::string HeaderValue(const std::string& header, const std::string& key, const std::string& where) {
  const std::string pattern = "'" + key + "':";
  size_t pos = header.find(pattern);
  if (pos == std::string::npos) throw Error("npy", where, "header has no '" + key + "' entry");
  pos += pattern.size();
  while (pos < header.size() && header[pos] == ' ') ++pos;
  if (pos >= header.size()) throw Error("npy", where, "header entry '" + key + "' is empty");
  size_t end;
  if (header[pos] == '\'') {
    end = header.find('\'', pos + 1);
    if (end == std::string::npos) throw Error("npy", where, "unterminated string in header");
    return header.substr(pos + 1, end - pos - 1);
  }
  if (header[pos] == '(') {
    end = header.find(')', pos);
    if (end == std::string::npos) throw Error("npy", where, "unterminated shape tuple in header");
    return header.substr(pos, end - pos + 1);
  }
  end = header.find_first_of(",}", pos);
  return header.substr(pos, end - pos);
}

std::vector<int64_t> ParseShape(const std::string& tuple, const std::string& where) {
  std::vector<int64_t> shape;
  std::string inner = tuple.substr(1, tuple.size() - 2);
  std::stringstream ss(inner);
  std::string item;
  while (std::getline(ss, item, ',')) {
    size_t b = item.find_first_not_of(' ');
    if (b == std::string::npos) continue;
    try {
      long long v = std::stoll(item.substr(b));
      if (v < 0) throw std::invalid_argument("negative");
      shape.push_back(v);
    } catch (const std::exception&) {
      throw Error("npy", where, "bad shape " + tuple + " in header");
    }
  }
  return shape;
}

}  // namespace

int64_t NpyArray::NumElements() const {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

size_t NpyArray::ItemSize() const { return ItemSizeOf(dtype, "array"); }

template <> std::string NpyDtype<float>() { return "<f4"; }
template <> std::string NpyDtype<double>() { return "<f8"; }
template <> std::string NpyDtype<int64_t>() { return "<i8"; }
template <> std::string NpyDtype<int32_t>() { return "<i4"; }
template <> std::string NpyDtype<int16_t>() { return "<i2"; }
template <> std::string NpyDtype<uint16_t>() { return "<u2"; }
template <> std::string NpyDtype<uint8_t>() { return "|u1"; }
template <> std::string NpyDtype<int8_t>() { return "|i1"; }
template <> std::string NpyDtype<bool>() { return "|b1"; }

template <typename T>
std::vector<T> NpyArray::Values() const {
  if (dtype != NpyDtype<T>())
    throw Error("npy", "array", "holds dtype '" + dtype + "', not '" + NpyDtype<T>() + "'");
  std::vector<T> out(static_cast<size_t>(NumElements()));
  if (out.size() * sizeof(T) != bytes.size())
    throw Error("npy", "array", "byte count does not match its shape");
  std::memcpy(out.data(), bytes.data(), bytes.size());
  return out;
}

template <typename T>
NpyArray MakeNpy(const std::vector<T>& values, std::vector<int64_t> shape) {
  NpyArray a;
  a.dtype = NpyDtype<T>();
  a.shape = std::move(shape);
  if (a.NumElements() != static_cast<int64_t>(values.size()))
    throw Error("npy", "MakeNpy", "shape does not match the number of values");
  a.bytes.resize(values.size() * sizeof(T));
  if (!values.empty()) std::memcpy(a.bytes.data(), values.data(), a.bytes.size());
  return a;
}

#define EGONAV_NPY_INSTANTIATE(T)                                 \
  template std::vector<T> NpyArray::Values<T>() const;            \
  template NpyArray MakeNpy<T>(const std::vector<T>&, std::vector<int64_t>);
EGONAV_NPY_INSTANTIATE(float)
EGONAV_NPY_INSTANTIATE(double)
EGONAV_NPY_INSTANTIATE(int64_t)
EGONAV_NPY_INSTANTIATE(int32_t)
EGONAV_NPY_INSTANTIATE(int16_t)
EGONAV_NPY_INSTANTIATE(uint16_t)
EGONAV_NPY_INSTANTIATE(uint8_t)
EGONAV_NPY_INSTANTIATE(int8_t)
#undef EGONAV_NPY_INSTANTIATE

NpyArray ReadNpy(const std::filesystem::path& path) {
  const std::string where = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("npy", where, "cannot open file");
  char prefix[8];
  in.read(prefix, 8);
  if (in.gcount() != 8 || std::memcmp(prefix, kMagic, kMagicLen) != 0)
    throw Error("npy", where, "not a NumPy .npy file (bad magic string)");
  const int major = static_cast<unsigned char>(prefix[6]);
  uint32_t header_len = 0;
  if (major == 1) {
    unsigned char b[2];
    in.read(reinterpret_cast<char*>(b), 2);
    header_len = b[0] | (b[1] << 8);
  } else if (major == 2 || major == 3) {
    unsigned char b[4];
    in.read(reinterpret_cast<char*>(b), 4);
    header_len = b[0] | (b[1] << 8) | (b[2] << 16) | (static_cast<uint32_t>(b[3]) << 24);
  } else {
    throw Error("npy", where, "unsupported format version " + std::to_string(major));
  }
  if (!in || header_len > (1u << 24)) throw Error("npy", where, "truncated header");
  std::string header(header_len, '\0');
  in.read(header.data(), header_len);
  if (static_cast<uint32_t>(in.gcount()) != header_len) throw Error("npy", where, "truncated header");

  NpyArray a;
  a.dtype = HeaderValue(header, "descr", where);
  if (a.dtype == "=f4") a.dtype = "<f4";
  if (a.dtype.size() == 3 && a.dtype[0] == '<' && a.dtype[2] == '1') a.dtype[0] = '|';
  const size_t item = ItemSizeOf(a.dtype, where);
  std::string fortran = HeaderValue(header, "fortran_order", where);
  if (fortran.find("True") != std::string::npos)
    throw Error("npy", where, "Fortran-order arrays are not supported (save with np.ascontiguousarray)");
  a.shape = ParseShape(HeaderValue(header, "shape", where), where);
  const size_t n_bytes = static_cast<size_t>(a.NumElements()) * item;
  a.bytes.resize(n_bytes);
  in.read(reinterpret_cast<char*>(a.bytes.data()), static_cast<std::streamsize>(n_bytes));
  if (static_cast<size_t>(in.gcount()) != n_bytes)
    throw Error("npy", where, "truncated data: expected " + std::to_string(n_bytes) + " bytes");
  return a;
}

void WriteNpy(const std::filesystem::path& path, const NpyArray& array) {
  const size_t item = ItemSizeOf(array.dtype, path.string());
  if (static_cast<size_t>(array.NumElements()) * item != array.bytes.size())
    throw Error("npy", path.string(), "byte count does not match the shape");
  std::string shape = "(";
  for (size_t i = 0; i < array.shape.size(); ++i) {
    shape += std::to_string(array.shape[i]);
    if (array.shape.size() == 1 || i + 1 < array.shape.size()) shape += ",";
    if (i + 1 < array.shape.size()) shape += " ";
  }
  shape += ")";
  std::string header = "{'descr': '" + array.dtype + "', 'fortran_order': False, 'shape': " + shape + ", }";
  const size_t unpadded = kMagicLen + 2 + 2 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header += '\n';
  std::string out(kMagic, kMagicLen);
  out += '\x01';
  out += '\x00';
  out += static_cast<char>(header.size() & 0xff);
  out += static_cast<char>((header.size() >> 8) & 0xff);
  out += header;
  out.append(reinterpret_cast<const char*>(array.bytes.data()), array.bytes.size());
  WriteFileAtomic(path, out);
}

}  // namespace egonav
