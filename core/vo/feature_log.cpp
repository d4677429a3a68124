#include "core/vo/feature_log.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include <zlib.h>

#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace egonav::vo {
namespace fs = std::filesystem;

namespace {

static_assert(std::endian::native == std::endian::little, "the feature log is written little-endian as in memory");

constexpr char kMagic[8] = {'E', 'G', 'O', 'N', 'A', 'V', 'F', 'L'};
constexpr char kTrailerMagic[8] = {'E', 'G', 'O', 'N', 'A', 'V', 'I', 'X'};
constexpr uint32_t kVersion = 1;
constexpr size_t kHeaderBytes = 16;       // magic, version, reserved
constexpr size_t kIndexEntryBytes = 24;   // frame, offset, stored bytes, raw bytes
constexpr size_t kTrailerBytes = 32;      // index offset, record count, footer bytes, magic
constexpr size_t kRecordHeadBytes = 25;   // frame, keyframe, keypoints, matches, flags
constexpr float kSubpixel = 8.0f;         // keypoints in 1/8 px
constexpr size_t kMaxKeypoints = 65535;   // indices are 16-bit

template <typename T>
void Put(std::vector<uint8_t>& out, T value) {
  const size_t at = out.size();
  out.resize(at + sizeof(T));
  std::memcpy(out.data() + at, &value, sizeof(T));
}

template <typename T>
T Get(const uint8_t* data, size_t& at) {
  T value;
  std::memcpy(&value, data + at, sizeof(T));
  at += sizeof(T);
  return value;
}

uint16_t ToFixed(float px) {
  return static_cast<uint16_t>(std::clamp(std::lround(px * kSubpixel), 0L, 65535L));
}

void EncodeRecord(const MeasuredPair& m, std::vector<uint8_t>& raw) {
  raw.clear();
  const size_t n_kp = std::min(m.keypoints_px.size(), kMaxKeypoints);
  std::vector<size_t> kept;  // matches whose indices fit
  kept.reserve(m.matches.size());
  for (size_t i = 0; i < m.matches.size(); ++i) {
    const features::Match& match = m.matches[i];
    if (match.index0 >= 0 && match.index0 < static_cast<int>(kMaxKeypoints) && match.index1 >= 0 &&
        match.index1 < static_cast<int>(n_kp) && kept.size() < kMaxKeypoints)
      kept.push_back(i);
  }
  Put<int64_t>(raw, m.frame);
  Put<int64_t>(raw, m.keyframe);
  Put<uint32_t>(raw, static_cast<uint32_t>(n_kp));
  Put<uint32_t>(raw, static_cast<uint32_t>(kept.size()));
  Put<uint8_t>(raw, m.essential ? 1 : 0);
  for (size_t i = 0; i < n_kp; ++i) {
    Put<uint16_t>(raw, ToFixed(m.keypoints_px[i].x));
    Put<uint16_t>(raw, ToFixed(m.keypoints_px[i].y));
  }
  for (size_t i : kept) {
    Put<uint16_t>(raw, static_cast<uint16_t>(m.matches[i].index0));
    Put<uint16_t>(raw, static_cast<uint16_t>(m.matches[i].index1));
  }
  std::vector<uint8_t> bits((kept.size() + 7) / 8, 0);
  for (size_t j = 0; j < kept.size(); ++j)
    if (kept[j] < m.inlier.size() && m.inlier[kept[j]]) bits[j / 8] |= static_cast<uint8_t>(1u << (j % 8));
  raw.insert(raw.end(), bits.begin(), bits.end());
}

// Decodes one raw record; false when its sizes do not add up.
bool DecodeRecord(const std::vector<uint8_t>& raw, MeasuredPair& m) {
  if (raw.size() < kRecordHeadBytes) return false;
  size_t at = 0;
  m.frame = Get<int64_t>(raw.data(), at);
  m.keyframe = Get<int64_t>(raw.data(), at);
  const uint32_t n_kp = Get<uint32_t>(raw.data(), at);
  const uint32_t n_match = Get<uint32_t>(raw.data(), at);
  m.essential = Get<uint8_t>(raw.data(), at) != 0;
  const uint64_t need = kRecordHeadBytes + 4ull * n_kp + 4ull * n_match + (n_match + 7ull) / 8;
  if (raw.size() != need || n_kp > kMaxKeypoints) return false;
  m.keypoints_px.resize(n_kp);
  for (auto& k : m.keypoints_px) {
    k.x = Get<uint16_t>(raw.data(), at) / kSubpixel;
    k.y = Get<uint16_t>(raw.data(), at) / kSubpixel;
  }
  m.matches.resize(n_match);
  for (auto& match : m.matches) {
    match.index0 = Get<uint16_t>(raw.data(), at);
    match.index1 = Get<uint16_t>(raw.data(), at);
    match.score = 1.0f;  // not logged
    if (match.index1 >= static_cast<int>(n_kp)) return false;
  }
  m.inlier.resize(n_match);
  for (uint32_t j = 0; j < n_match; ++j) m.inlier[j] = (raw[at + j / 8] >> (j % 8)) & 1u;
  return true;
}

}  // namespace

FeatureLogWriter::FeatureLogWriter(fs::path path) : file_(std::make_unique<AtomicFile>(std::move(path))) {
  out_.open(file_->temp_path(), std::ios::binary | std::ios::trunc);
  if (!out_) throw Error("feature log", file_->target().string(), "cannot be written");
  std::vector<uint8_t> header(kMagic, kMagic + 8);
  Put<uint32_t>(header, kVersion);
  Put<uint32_t>(header, 0);
  out_.write(reinterpret_cast<const char*>(header.data()), static_cast<std::streamsize>(header.size()));
  offset_ = header.size();
}

FeatureLogWriter::~FeatureLogWriter() = default;  // an uncommitted AtomicFile removes its temporary file

void FeatureLogWriter::Append(const MeasuredPair& pair) {
  if (!index_.empty() && pair.frame <= index_.back().frame)
    throw Error("feature log", file_->target().string(),
                "frame " + std::to_string(pair.frame) + " logged after frame " + std::to_string(index_.back().frame));
  EncodeRecord(pair, raw_);
  uLongf packed_size = compressBound(static_cast<uLong>(raw_.size()));
  packed_.resize(packed_size);
  // Level 1: the log is written while VO runs; keypoint coordinates barely compress further.
  if (compress2(packed_.data(), &packed_size, raw_.data(), static_cast<uLong>(raw_.size()), 1) != Z_OK)
    throw Error("feature log", file_->target().string(), "zlib could not compress a record");
  out_.write(reinterpret_cast<const char*>(packed_.data()), static_cast<std::streamsize>(packed_size));
  if (!out_) throw Error("feature log", file_->target().string(), "write failed (disk full?)");
  index_.push_back({pair.frame, offset_, static_cast<uint32_t>(packed_size), static_cast<uint32_t>(raw_.size())});
  offset_ += packed_size;
}

void FeatureLogWriter::Commit(nlohmann::json footer) {
  footer["records"] = index_.size();
  const std::string footer_text = footer.dump();
  std::vector<uint8_t> tail;
  tail.reserve(index_.size() * kIndexEntryBytes + footer_text.size() + kTrailerBytes);
  for (const Entry& e : index_) {
    Put<int64_t>(tail, e.frame);
    Put<uint64_t>(tail, e.offset);
    Put<uint32_t>(tail, e.stored_bytes);
    Put<uint32_t>(tail, e.raw_bytes);
  }
  tail.insert(tail.end(), footer_text.begin(), footer_text.end());
  Put<uint64_t>(tail, offset_);
  Put<uint64_t>(tail, index_.size());
  Put<uint64_t>(tail, footer_text.size());
  tail.insert(tail.end(), kTrailerMagic, kTrailerMagic + 8);
  out_.write(reinterpret_cast<const char*>(tail.data()), static_cast<std::streamsize>(tail.size()));
  out_.close();
  if (!out_) throw Error("feature log", file_->target().string(), "write failed (disk full?)");
  offset_ += tail.size();
  file_->Commit();
}

namespace {

[[noreturn]] void FailLog(const fs::path& path, const std::string& problem) {
  throw Error("feature log", path.string(), problem);
}

// Where the index and footer lie, from the trailer; every bound is checked
// without arithmetic that could wrap (the file is untrusted).
struct Layout {
  uint64_t index_offset = 0, count = 0, footer_bytes = 0;
};

Layout ReadLayout(std::ifstream& in, const fs::path& path, uint64_t size) {
  if (size < kHeaderBytes + kTrailerBytes) FailLog(path, "is too short to be a feature log");
  std::vector<uint8_t> header(kHeaderBytes), trailer(kTrailerBytes);
  in.seekg(0);
  in.read(reinterpret_cast<char*>(header.data()), kHeaderBytes);
  in.seekg(static_cast<std::streamoff>(size - kTrailerBytes));
  in.read(reinterpret_cast<char*>(trailer.data()), kTrailerBytes);
  if (!in || std::memcmp(header.data(), kMagic, 8) != 0) FailLog(path, "is not an egonav feature log");
  size_t at = 8;
  const uint32_t version = Get<uint32_t>(header.data(), at);
  if (version != kVersion)
    FailLog(path, "has format version " + std::to_string(version) + "; this egonav reads version " +
                      std::to_string(kVersion));
  if (std::memcmp(trailer.data() + 24, kTrailerMagic, 8) != 0) FailLog(path, "is truncated (no index at its end)");
  at = 0;
  Layout l;
  l.index_offset = Get<uint64_t>(trailer.data(), at);
  l.count = Get<uint64_t>(trailer.data(), at);
  l.footer_bytes = Get<uint64_t>(trailer.data(), at);
  if (l.index_offset < kHeaderBytes || l.index_offset > size - kTrailerBytes)
    FailLog(path, "has an index that does not match its size (damaged)");
  const uint64_t rest = size - kTrailerBytes - l.index_offset;  // index + footer
  if (l.count > rest / kIndexEntryBytes || l.footer_bytes != rest - l.count * kIndexEntryBytes)
    FailLog(path, "has an index that does not match its size (damaged)");
  return l;
}

}  // namespace

FeatureLogReader::FeatureLogReader(const fs::path& path) : path_(path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) FailLog(path, fs::exists(path, ec) ? "is not a file" : "is missing");
  in_.open(path, std::ios::binary);
  if (!in_) FailLog(path, "cannot be opened");
  in_.seekg(0, std::ios::end);
  const Layout layout = ReadLayout(in_, path, static_cast<uint64_t>(in_.tellg()));
  std::vector<uint8_t> tail(layout.count * kIndexEntryBytes + layout.footer_bytes);
  in_.seekg(static_cast<std::streamoff>(layout.index_offset));
  in_.read(reinterpret_cast<char*>(tail.data()), static_cast<std::streamsize>(tail.size()));
  if (!in_) FailLog(path, "could not read its index");
  ReadIndex(tail, layout.count, layout.index_offset);
  try {
    footer_ = nlohmann::json::parse(tail.begin() + static_cast<std::ptrdiff_t>(layout.count * kIndexEntryBytes), tail.end());
  } catch (const nlohmann::json::exception& e) {
    FailLog(path, std::string("has a damaged footer: ") + e.what());
  }
}

void FeatureLogReader::ReadIndex(const std::vector<uint8_t>& tail, uint64_t count, uint64_t index_offset) {
  // The largest record EncodeRecord writes (65535 keypoints, as many matches), so a
  // damaged size cannot make Read allocate gigabytes.
  constexpr uint64_t kMaxRawBytes = kRecordHeadBytes + 4 * kMaxKeypoints + 4 * kMaxKeypoints + kMaxKeypoints / 8 + 1;
  frames_.resize(count);
  offsets_.resize(count);
  stored_bytes_.resize(count);
  raw_bytes_.resize(count);
  size_t at = 0;
  for (uint64_t i = 0; i < count; ++i) {
    frames_[i] = Get<int64_t>(tail.data(), at);
    offsets_[i] = Get<uint64_t>(tail.data(), at);
    stored_bytes_[i] = Get<uint32_t>(tail.data(), at);
    raw_bytes_[i] = Get<uint32_t>(tail.data(), at);
    const bool in_order = i == 0 || frames_[i] > frames_[i - 1];
    const bool inside = offsets_[i] >= kHeaderBytes && offsets_[i] <= index_offset &&
                        stored_bytes_[i] <= index_offset - offsets_[i];
    if (!in_order || !inside || raw_bytes_[i] > kMaxRawBytes)
      FailLog(path_, "has an index that does not match its size (damaged)");
  }
}

std::optional<MeasuredPair> FeatureLogReader::Read(int64_t frame) const {
  auto it = std::lower_bound(frames_.begin(), frames_.end(), frame);
  if (it == frames_.end() || *it != frame) return std::nullopt;
  const size_t i = static_cast<size_t>(it - frames_.begin());
  std::vector<uint8_t> packed(stored_bytes_[i]), raw(raw_bytes_[i]);
  {
    std::lock_guard lock(mu_);
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(offsets_[i]));
    in_.read(reinterpret_cast<char*>(packed.data()), static_cast<std::streamsize>(packed.size()));
    if (!in_) FailLog(path_, "could not read the record of frame " + std::to_string(frame));
  }
  uLongf raw_size = static_cast<uLongf>(raw.size());
  MeasuredPair m;
  if (uncompress(raw.data(), &raw_size, packed.data(), static_cast<uLong>(packed.size())) != Z_OK ||
      raw_size != raw.size() || !DecodeRecord(raw, m) || m.frame != frame)
    FailLog(path_, "the record of frame " + std::to_string(frame) + " is damaged");
  return m;
}

int64_t FeatureLogReader::MeasuredAtOrBefore(int64_t frame) const {
  auto it = std::upper_bound(frames_.begin(), frames_.end(), frame);
  return it == frames_.begin() ? -1 : *std::prev(it);
}

}  // namespace egonav::vo
