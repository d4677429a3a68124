// A small unpickler for the subset of the pickle protocol (0-5 binary opcodes)
// that torch.save emits, plus a reader for uncompressed (stored) zip archives.
// Tensors appear in the pickle as calls of torch._utils._rebuild_tensor_v2 on
// persistent storage ids; their bytes live in zip records or, in the legacy
// format, after a second pickle that lists the storage keys.
#include "core/features/learned/state_dict.h"

#include <cstring>
#include <memory>
#include <optional>
#include <unordered_map>

#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace egonav::features {
namespace {

struct Obj;
using Ref = std::shared_ptr<Obj>;

struct Storage {
  std::string key;
  std::string dtype;  // "float32", "float64", "float16", "bfloat16", "int64", ...
  size_t element_size = 4;
  int64_t numel = 0;
  std::string view_of;       // legacy views: root key, else empty
  int64_t view_offset = 0;   // in elements
};

struct TensorRef {
  std::shared_ptr<Storage> storage;
  int64_t offset = 0;
  std::vector<int64_t> size, stride;
};

struct Obj {
  enum Kind { kNone, kBool, kInt, kFloat, kString, kTuple, kList, kDict, kGlobal, kStorage, kTensor, kOpaque };
  Kind kind = kNone;
  int64_t i = 0;
  double f = 0;
  std::string s;  // string, bytes, or "module.name" of a global
  std::vector<Ref> items;
  std::vector<std::pair<Ref, Ref>> dict;
  std::shared_ptr<Storage> storage;
  std::shared_ptr<TensorRef> tensor;
};

Ref Make(Obj::Kind k) {
  auto o = std::make_shared<Obj>();
  o->kind = k;
  return o;
}

class Unpickler {
 public:
  Unpickler(const std::string& bytes, size_t pos, std::string what, std::string where)
      : b_(bytes), pos_(pos), what_(std::move(what)), where_(std::move(where)) {}

  Ref Load();
  size_t position() const { return pos_; }
  std::vector<std::shared_ptr<Storage>>& storages() { return storages_; }

  [[noreturn]] void Fail(const std::string& problem) const {
    throw Error(what_, where_, problem + " (not a PyTorch checkpoint, or a damaged one)");
  }

 private:
  uint8_t U8() {
    if (pos_ >= b_.size()) Fail("file is truncated");
    return static_cast<uint8_t>(b_[pos_++]);
  }
  uint64_t ULE(int n) {
    if (pos_ + n > b_.size()) Fail("file is truncated");
    uint64_t v = 0;
    for (int k = 0; k < n; ++k) v |= static_cast<uint64_t>(static_cast<uint8_t>(b_[pos_ + k])) << (8 * k);
    pos_ += n;
    return v;
  }
  std::string Bytes(uint64_t n) {
    if (n > b_.size() || pos_ + n > b_.size()) Fail("file is truncated");
    std::string s = b_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  std::string Line() {
    size_t e = b_.find('\n', pos_);
    if (e == std::string::npos) Fail("file is truncated");
    std::string s = b_.substr(pos_, e - pos_);
    pos_ = e + 1;
    return s;
  }
  Ref Pop() {
    if (stack_.empty() || (!marks_.empty() && stack_.size() <= marks_.back())) Fail("pickle stack underflow");
    Ref r = stack_.back();
    stack_.pop_back();
    return r;
  }
  std::vector<Ref> PopToMark() {
    if (marks_.empty()) Fail("pickle MARK missing");
    size_t m = marks_.back();
    marks_.pop_back();
    if (m > stack_.size()) Fail("pickle stack underflow");
    std::vector<Ref> items(stack_.begin() + m, stack_.end());
    stack_.resize(m);
    return items;
  }
  Ref Top() {
    if (stack_.empty()) Fail("pickle stack underflow");
    return stack_.back();
  }
  Ref Global(const std::string& module, const std::string& name) {
    Ref g = Make(Obj::kGlobal);
    g->s = module + "." + name;
    return g;
  }
  Ref Call(const Ref& callable, const Ref& args);
  Ref PersistentLoad(const Ref& pid);

  const std::string& b_;
  size_t pos_;
  std::string what_, where_;
  std::vector<Ref> stack_;
  std::vector<size_t> marks_;
  std::unordered_map<uint64_t, Ref> memo_;
  std::vector<std::shared_ptr<Storage>> storages_;
  std::unordered_map<std::string, std::shared_ptr<Storage>> storage_by_key_;
};

bool StorageType(const std::string& global, std::string* dtype, size_t* size) {
  static const std::pair<const char*, std::pair<const char*, size_t>> kTypes[] = {
      {"torch.FloatStorage", {"float32", 4}},   {"torch.DoubleStorage", {"float64", 8}},
      {"torch.HalfStorage", {"float16", 2}},    {"torch.BFloat16Storage", {"bfloat16", 2}},
      {"torch.LongStorage", {"int64", 8}},      {"torch.IntStorage", {"int32", 4}},
      {"torch.ShortStorage", {"int16", 2}},     {"torch.CharStorage", {"int8", 1}},
      {"torch.ByteStorage", {"uint8", 1}},      {"torch.BoolStorage", {"bool", 1}},
  };
  for (const auto& t : kTypes) {
    if (global == t.first) {
      *dtype = t.second.first;
      *size = t.second.second;
      return true;
    }
  }
  return false;
}

int64_t AsInt(const Ref& r) { return r && (r->kind == Obj::kInt || r->kind == Obj::kBool) ? r->i : 0; }

std::vector<int64_t> AsInts(const Ref& r) {
  std::vector<int64_t> v;
  if (r && (r->kind == Obj::kTuple || r->kind == Obj::kList))
    for (const Ref& x : r->items) v.push_back(AsInt(x));
  return v;
}

Ref Unpickler::PersistentLoad(const Ref& pid) {
  // ('storage', storage_type, key, location, numel[, view_metadata])
  if (pid->kind != Obj::kTuple || pid->items.size() < 5 || pid->items[0]->s != "storage")
    Fail("unknown persistent id in pickle");
  const Ref& type = pid->items[1];
  const std::string key = pid->items[2]->kind == Obj::kString ? pid->items[2]->s
                                                               : std::to_string(pid->items[2]->i);
  auto it = storage_by_key_.find(key);
  std::shared_ptr<Storage> st;
  if (it != storage_by_key_.end()) {
    st = it->second;
  } else {
    st = std::make_shared<Storage>();
    st->key = key;
    if (type->kind != Obj::kGlobal || !StorageType(type->s, &st->dtype, &st->element_size))
      Fail("unsupported storage type '" + type->s + "'");
    st->numel = AsInt(pid->items[4]);
    storage_by_key_[key] = st;
    storages_.push_back(st);
  }
  if (pid->items.size() >= 6 && pid->items[5]->kind == Obj::kTuple && pid->items[5]->items.size() >= 3) {
    // Legacy view of a root storage: (view_key, offset, view_size).
    const Ref& vm = pid->items[5];
    auto view = std::make_shared<Storage>(*st);
    view->key = vm->items[0]->s;
    view->view_of = key;
    view->view_offset = AsInt(vm->items[1]);
    view->numel = AsInt(vm->items[2]);
    Ref r = Make(Obj::kStorage);
    r->storage = view;
    return r;
  }
  Ref r = Make(Obj::kStorage);
  r->storage = st;
  return r;
}

Ref Unpickler::Call(const Ref& callable, const Ref& args) {
  const std::string name = callable->kind == Obj::kGlobal ? callable->s : "";
  const std::vector<Ref> empty;
  const std::vector<Ref>& a = args->kind == Obj::kTuple ? args->items : empty;
  if (name == "torch._utils._rebuild_tensor_v2" || name == "torch._utils._rebuild_tensor") {
    if (a.size() < 4 || a[0]->kind != Obj::kStorage) Fail("malformed tensor record");
    auto t = std::make_shared<TensorRef>();
    t->storage = a[0]->storage;
    t->offset = AsInt(a[1]);
    t->size = AsInts(a[2]);
    t->stride = AsInts(a[3]);
    if (t->size.size() != t->stride.size()) Fail("malformed tensor record");
    Ref r = Make(Obj::kTensor);
    r->tensor = t;
    return r;
  }
  if (name == "torch._utils._rebuild_parameter" || name == "torch._utils._rebuild_parameter_with_state") {
    if (a.empty()) Fail("malformed parameter record");
    return a[0];
  }
  if (name == "torch.jit._pickle.restore_type_tag") {  // torch::pickle_save's typed containers
    if (a.empty()) Fail("malformed typed container");
    return a[0];
  }
  if (name == "collections.OrderedDict" || name == "builtins.dict" || name == "__builtin__.dict") {
    Ref d = Make(Obj::kDict);
    return d;
  }
  Ref o = Make(Obj::kOpaque);
  o->s = name;
  return o;
}

Ref Unpickler::Load() {
  while (true) {
    const uint8_t op = U8();
    switch (op) {
      case 0x80: U8(); break;                    // PROTO
      case 0x95: ULE(8); break;                  // FRAME
      case '.': return Pop();                    // STOP
      case '(': marks_.push_back(stack_.size()); break;
      case '}': stack_.push_back(Make(Obj::kDict)); break;
      case ']': stack_.push_back(Make(Obj::kList)); break;
      case ')': stack_.push_back(Make(Obj::kTuple)); break;
      case 'N': stack_.push_back(Make(Obj::kNone)); break;
      case 0x88: case 0x89: {                    // NEWTRUE, NEWFALSE
        Ref r = Make(Obj::kBool);
        r->i = op == 0x88;
        stack_.push_back(r);
        break;
      }
      case 'K': case 'M': case 'J': {            // BININT1, BININT2, BININT
        Ref r = Make(Obj::kInt);
        if (op == 'K') r->i = U8();
        else if (op == 'M') r->i = static_cast<int64_t>(ULE(2));
        else r->i = static_cast<int32_t>(static_cast<uint32_t>(ULE(4)));
        stack_.push_back(r);
        break;
      }
      case 0x8a: case 0x8b: {                    // LONG1, LONG4
        const uint64_t n = op == 0x8a ? U8() : ULE(4);
        std::string bytes = Bytes(n);
        Ref r = Make(Obj::kInt);
        uint64_t v = 0;
        for (size_t k = 0; k < bytes.size() && k < 8; ++k)
          v |= static_cast<uint64_t>(static_cast<uint8_t>(bytes[k])) << (8 * k);
        if (!bytes.empty() && bytes.size() < 8 && (static_cast<uint8_t>(bytes.back()) & 0x80))
          v |= ~uint64_t{0} << (8 * bytes.size());
        r->i = static_cast<int64_t>(v);
        stack_.push_back(r);
        break;
      }
      case 'G': {                                // BINFLOAT, big-endian
        std::string bytes = Bytes(8);
        uint64_t v = 0;
        for (int k = 0; k < 8; ++k) v = (v << 8) | static_cast<uint8_t>(bytes[k]);
        Ref r = Make(Obj::kFloat);
        std::memcpy(&r->f, &v, 8);
        stack_.push_back(r);
        break;
      }
      case 'X': case 0x8c: case 0x8d: case 'T': case 'U': case 'B': case 'C': case 0x8e: {
        uint64_t n = 0;
        if (op == 'X' || op == 'T' || op == 'B') n = ULE(4);
        else if (op == 0x8c || op == 'U' || op == 'C') n = U8();
        else n = ULE(8);
        Ref r = Make(Obj::kString);
        r->s = Bytes(n);
        stack_.push_back(r);
        break;
      }
      case 'q': memo_[U8()] = Top(); break;      // BINPUT
      case 'r': memo_[ULE(4)] = Top(); break;    // LONG_BINPUT
      case 0x94: {                               // MEMOIZE
        const uint64_t id = memo_.size();
        memo_[id] = Top();
        break;
      }
      case 'h': case 'j': {                      // BINGET, LONG_BINGET
        const uint64_t id = op == 'h' ? U8() : ULE(4);
        auto it = memo_.find(id);
        if (it == memo_.end()) Fail("pickle refers to an unknown memo entry");
        stack_.push_back(it->second);
        break;
      }
      case 'c': {                                // GLOBAL
        std::string module = Line();
        std::string name = Line();
        stack_.push_back(Global(module, name));
        break;
      }
      case 0x93: {                               // STACK_GLOBAL
        Ref name = Pop(), module = Pop();
        stack_.push_back(Global(module->s, name->s));
        break;
      }
      case 0x85: case 0x86: case 0x87: {         // TUPLE1..3
        const int n = op - 0x84;
        Ref t = Make(Obj::kTuple);
        t->items.resize(n);
        for (int k = n - 1; k >= 0; --k) t->items[k] = Pop();
        stack_.push_back(t);
        break;
      }
      case 't': {
        Ref t = Make(Obj::kTuple);
        t->items = PopToMark();
        stack_.push_back(t);
        break;
      }
      case 'l': {
        Ref t = Make(Obj::kList);
        t->items = PopToMark();
        stack_.push_back(t);
        break;
      }
      case 'd': {
        std::vector<Ref> items = PopToMark();
        Ref d = Make(Obj::kDict);
        for (size_t k = 0; k + 1 < items.size(); k += 2) d->dict.emplace_back(items[k], items[k + 1]);
        stack_.push_back(d);
        break;
      }
      case 'a': {
        Ref v = Pop();
        Ref l = Top();
        l->items.push_back(v);
        break;
      }
      case 'e': {
        std::vector<Ref> items = PopToMark();
        Ref l = Top();
        l->items.insert(l->items.end(), items.begin(), items.end());
        break;
      }
      case 's': {
        Ref v = Pop(), k = Pop();
        Ref d = Top();
        if (d->kind == Obj::kDict) d->dict.emplace_back(k, v);
        break;
      }
      case 'u': {
        std::vector<Ref> items = PopToMark();
        Ref d = Top();
        if (d->kind == Obj::kDict)
          for (size_t k = 0; k + 1 < items.size(); k += 2) d->dict.emplace_back(items[k], items[k + 1]);
        break;
      }
      case 'R': {                                // REDUCE
        Ref args = Pop(), callable = Pop();
        stack_.push_back(Call(callable, args));
        break;
      }
      case 0x81: {                               // NEWOBJ
        Ref args = Pop(), cls = Pop();
        stack_.push_back(Call(cls, args));
        break;
      }
      case 'b': Pop(); break;                    // BUILD: object state (e.g. _metadata) is not needed
      case 'Q': {                                // BINPERSID
        Ref pid = Pop();
        stack_.push_back(PersistentLoad(pid));
        break;
      }
      case '0': Pop(); break;                    // POP
      case '2': stack_.push_back(Top()); break;  // DUP
      case '1': PopToMark(); break;              // POP_MARK
      default: {
        char hex[8];
        std::snprintf(hex, sizeof(hex), "0x%02x", op);
        Fail(std::string("unsupported pickle opcode ") + hex);
      }
    }
  }
}

// ---- zip (stored entries only, as torch.save writes them) ----

struct ZipEntry {
  uint64_t data_offset = 0, size = 0;
  uint16_t method = 0;
};

uint64_t LE(const std::string& b, size_t pos, int n) {
  uint64_t v = 0;
  for (int k = 0; k < n; ++k) v |= static_cast<uint64_t>(static_cast<uint8_t>(b[pos + k])) << (8 * k);
  return v;
}

std::unordered_map<std::string, ZipEntry> ReadZipDirectory(const std::string& b, const std::string& what,
                                                           const std::string& where) {
  auto fail = [&](const std::string& p) -> void {
    throw Error(what, where, p + " (the file is truncated or damaged; download it again)");
  };
  std::unordered_map<std::string, ZipEntry> entries;
  if (b.size() < 22) fail("zip archive too short");
  size_t eocd = std::string::npos;
  const size_t lo = b.size() > 65557 ? b.size() - 65557 : 0;
  for (size_t p = b.size() - 22 + 1; p-- > lo;) {
    if (LE(b, p, 4) == 0x06054b50) {
      eocd = p;
      break;
    }
  }
  if (eocd == std::string::npos) fail("zip end-of-directory record not found");
  uint64_t n_entries = LE(b, eocd + 10, 2);
  uint64_t cd_offset = LE(b, eocd + 16, 4);
  if ((n_entries == 0xffff || cd_offset == 0xffffffff) && eocd >= 20 && LE(b, eocd - 20, 4) == 0x07064b50) {
    const uint64_t z64 = LE(b, eocd - 20 + 8, 8);
    if (z64 + 56 > b.size() || LE(b, z64, 4) != 0x06064b50) fail("bad zip64 directory");
    n_entries = LE(b, z64 + 32, 8);
    cd_offset = LE(b, z64 + 48, 8);
  }
  size_t p = cd_offset;
  for (uint64_t e = 0; e < n_entries; ++e) {
    if (p + 46 > b.size() || LE(b, p, 4) != 0x02014b50) fail("bad zip central directory");
    ZipEntry z;
    z.method = static_cast<uint16_t>(LE(b, p + 10, 2));
    uint64_t comp = LE(b, p + 20, 4);
    const uint64_t name_len = LE(b, p + 28, 2), extra_len = LE(b, p + 30, 2), comment_len = LE(b, p + 32, 2);
    uint64_t local = LE(b, p + 42, 4);
    uint64_t uncomp = LE(b, p + 24, 4);
    if (p + 46 + name_len + extra_len > b.size()) fail("bad zip central directory");
    std::string name = b.substr(p + 46, name_len);
    // zip64 extended information: present values replace the 0xffffffff ones, in this order.
    for (size_t x = p + 46 + name_len; x + 4 <= p + 46 + name_len + extra_len;) {
      const uint64_t id = LE(b, x, 2), len = LE(b, x + 2, 2);
      if (id == 0x0001) {
        size_t q = x + 4;
        if (uncomp == 0xffffffff) { uncomp = LE(b, q, 8); q += 8; }
        if (comp == 0xffffffff) { comp = LE(b, q, 8); q += 8; }
        if (local == 0xffffffff) { local = LE(b, q, 8); }
      }
      x += 4 + len;
    }
    if (local + 30 > b.size() || LE(b, local, 4) != 0x04034b50) fail("bad zip local header");
    z.data_offset = local + 30 + LE(b, local + 26, 2) + LE(b, local + 28, 2);
    z.size = comp;
    if (z.data_offset + z.size > b.size()) fail("zip record '" + name + "' runs past the end of the file");
    entries[name] = z;
    p += 46 + name_len + extra_len + comment_len;
  }
  return entries;
}

// Half / bfloat16 -> float.
float HalfToFloat(uint16_t h) {
  const uint32_t sign = (h & 0x8000u) << 16;
  uint32_t exp = (h >> 10) & 0x1f, mant = h & 0x3ff, bits;
  if (exp == 0) {
    if (mant == 0) {
      bits = sign;
    } else {
      exp = 127 - 15 + 1;
      while (!(mant & 0x400)) { mant <<= 1; --exp; }
      bits = sign | (exp << 23) | ((mant & 0x3ff) << 13);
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

float ElementAsFloat(const char* p, const std::string& dtype) {
  if (dtype == "float32") { float v; std::memcpy(&v, p, 4); return v; }
  if (dtype == "float64") { double v; std::memcpy(&v, p, 8); return static_cast<float>(v); }
  if (dtype == "float16") { uint16_t v; std::memcpy(&v, p, 2); return HalfToFloat(v); }
  if (dtype == "bfloat16") { uint16_t v; std::memcpy(&v, p, 2); uint32_t b = uint32_t{v} << 16; float f; std::memcpy(&f, &b, 4); return f; }
  if (dtype == "int64") { int64_t v; std::memcpy(&v, p, 8); return static_cast<float>(v); }
  if (dtype == "int32") { int32_t v; std::memcpy(&v, p, 4); return static_cast<float>(v); }
  if (dtype == "int16") { int16_t v; std::memcpy(&v, p, 2); return static_cast<float>(v); }
  if (dtype == "int8") return static_cast<float>(static_cast<int8_t>(*p));
  return static_cast<float>(static_cast<uint8_t>(*p));
}

// Storage bytes by key (views resolved to their root with an offset).
using StorageBytes = std::unordered_map<std::string, std::pair<const char*, uint64_t>>;

FloatArray Materialise(const TensorRef& t, const StorageBytes& data, const std::string& name,
                         const std::string& what, const std::string& where) {
  const Storage& st = *t.storage;
  const std::string root = st.view_of.empty() ? st.key : st.view_of;
  auto it = data.find(root);
  if (it == data.end()) throw Error(what, where, "data of tensor '" + name + "' is missing (truncated file?)");
  const int64_t base = st.view_offset + t.offset;
  FloatArray w;
  w.shape = t.size;
  const int64_t n = w.NumElements();
  w.values.resize(static_cast<size_t>(n));
  int64_t max_index = base;
  for (size_t d = 0; d < t.size.size(); ++d)
    if (t.size[d] > 0) max_index += (t.size[d] - 1) * t.stride[d];
  if (n > 0 && (base < 0 || static_cast<uint64_t>(max_index + 1) * st.element_size > it->second.second))
    throw Error(what, where, "tensor '" + name + "' lies outside its storage (truncated file?)");
  std::vector<int64_t> idx(t.size.size(), 0);
  for (int64_t k = 0; k < n; ++k) {
    int64_t off = base;
    for (size_t d = 0; d < idx.size(); ++d) off += idx[d] * t.stride[d];
    w.values[static_cast<size_t>(k)] = ElementAsFloat(it->second.first + off * st.element_size, st.dtype);
    for (size_t d = idx.size(); d-- > 0;) {
      if (++idx[d] < t.size[d]) break;
      idx[d] = 0;
    }
  }
  return w;
}

// The dict of tensors: the top-level object, or a nested "state_dict"/"model".
Ref FindTensorDict(const Ref& root) {
  if (!root || root->kind != Obj::kDict) return nullptr;
  for (const auto& [k, v] : root->dict)
    if (v->kind == Obj::kTensor) return root;
  for (const char* nested : {"state_dict", "model", "model_state_dict"})
    for (const auto& [k, v] : root->dict)
      if (k->kind == Obj::kString && k->s == nested) return FindTensorDict(v);
  return root;
}

StateDict Collect(const Ref& root, const StorageBytes& data, const std::string& what, const std::string& where) {
  Ref d = FindTensorDict(root);
  if (!d) throw Error(what, where, "checkpoint does not hold a dict of tensors");
  StateDict out;
  for (const auto& [k, v] : d->dict) {
    if (k->kind != Obj::kString || v->kind != Obj::kTensor) continue;
    out[k->s] = Materialise(*v->tensor, data, k->s, what, where);
  }
  return out;
}

}  // namespace

int64_t FloatArray::NumElements() const {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

std::string FloatArray::ShapeString() const {
  if (shape.empty()) return "scalar";
  std::string s;
  for (size_t i = 0; i < shape.size(); ++i) {
    if (i) s += 'x';
    s += std::to_string(shape[i]);  // appended apart: GCC 12's -Wrestrict misreads "x" + std::string
  }
  return s;
}

StateDict ParseStateDict(const std::string& b, const std::string& what, const std::string& where) {
  if (b.size() >= 4 && LE(b, 0, 4) == 0x04034b50) {
    auto entries = ReadZipDirectory(b, what, where);
    std::string prefix;
    bool found = false;
    for (const auto& [name, e] : entries) {
      const std::string tail = "data.pkl";
      if (name.size() >= tail.size() && name.compare(name.size() - tail.size(), tail.size(), tail) == 0 &&
          (name.size() == tail.size() || name[name.size() - tail.size() - 1] == '/')) {
        prefix = name.substr(0, name.size() - tail.size());
        found = true;
        break;
      }
    }
    if (!found) throw Error(what, where, "zip archive has no data.pkl: not a torch.save checkpoint");
    const ZipEntry& pkl = entries.at(prefix + "data.pkl");
    if (pkl.method != 0) throw Error(what, where, "compressed zip records are not supported");
    std::string pickle = b.substr(pkl.data_offset, pkl.size);
    Unpickler u(pickle, 0, what, where);
    Ref root = u.Load();
    StorageBytes data;
    for (const auto& st : u.storages()) {
      auto it = entries.find(prefix + "data/" + st->key);
      if (it == entries.end()) throw Error(what, where, "tensor record data/" + st->key + " is missing");
      if (it->second.method != 0) throw Error(what, where, "compressed zip records are not supported");
      data[st->key] = {b.data() + it->second.data_offset, it->second.size};
    }
    return Collect(root, data, what, where);
  }
  if (b.size() >= 2 && static_cast<uint8_t>(b[0]) == 0x80) {
    // Legacy: magic number, protocol version, sys info, the object, the storage keys, then the storages.
    size_t pos = 0;
    for (int k = 0; k < 3; ++k) {
      Unpickler header(b, pos, what, where);
      Ref v = header.Load();
      // The first pickle is torch's magic number 0x1950a86a20f9469cfc6c (10-byte LONG1).
      if (k == 0 && v->kind != Obj::kInt)
        throw Error(what, where, "not a PyTorch checkpoint (pickle without torch's magic number)");
      pos = header.position();
    }
    Unpickler main(b, pos, what, where);
    Ref root = main.Load();
    Unpickler keys_pickle(b, main.position(), what, where);
    Ref keys = keys_pickle.Load();
    pos = keys_pickle.position();
    if (keys->kind != Obj::kList) throw Error(what, where, "legacy checkpoint has no storage key list");
    std::unordered_map<std::string, std::shared_ptr<Storage>> by_key;
    for (const auto& st : main.storages()) by_key[st->key] = st;
    StorageBytes data;
    for (const Ref& k : keys->items) {
      auto it = by_key.find(k->s);
      if (it == by_key.end()) throw Error(what, where, "legacy checkpoint lists an unknown storage");
      if (pos + 8 > b.size()) throw Error(what, where, "file is truncated (storage data missing)");
      const uint64_t numel = LE(b, pos, 8);
      pos += 8;
      const uint64_t n_bytes = numel * it->second->element_size;
      if (numel > b.size() || pos + n_bytes > b.size())
        throw Error(what, where, "file is truncated (storage data missing)");
      data[k->s] = {b.data() + pos, n_bytes};
      pos += n_bytes;
    }
    return Collect(root, data, what, where);
  }
  throw Error(what, where, "not a PyTorch checkpoint (neither zip nor legacy torch.save format)");
}

StateDict LoadStateDict(const std::filesystem::path& path, const std::string& what) {
  if (!std::filesystem::exists(path)) throw Error(what, path.string(), "file does not exist");
  return ParseStateDict(ReadFileBytes(path, what), what, path.string());
}

}  // namespace egonav::features
