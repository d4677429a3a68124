#include "ui/model/document.h"

#include <chrono>
#include <cmath>
#include <ctime>
#include <functional>

#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/json_io.h"

namespace egonav::ui {

const char* Document::SaveState() const {
  if (path.empty()) return "not saved yet";
  return dirty() ? "unsaved changes" : "saved";
}

namespace fs = std::filesystem;

namespace {
// The file's version from its stamp and the bytes read from it or written to it.
std::optional<DiskVersion> VersionOf(const std::optional<FileStamp>& stamp, const std::string& bytes) {
  if (!stamp) return std::nullopt;
  return DiskVersion{*stamp, std::hash<std::string>{}(bytes)};
}

// A session from its file's bytes, named by the file.
dataset::Session SessionFromFileText(const std::string& text, const fs::path& path) {
  nlohmann::json j = ParseJsonText(text, "session", path);
  if (j.is_object() && j.contains("schema_version") && j["schema_version"].is_number_integer()) {
    const int version = j["schema_version"].get<int>();
    if (version > dataset::kSessionSchemaVersion)
      throw Error("session", path.string(),
                  "was written by a newer egonav (schema " + std::to_string(version) + "); this build reads up to schema " +
                      std::to_string(dataset::kSessionSchemaVersion) + ". Update egonav to open it.");
  }
  dataset::Session session = dataset::SessionFromJson(j, path.string());
  dataset::ResolveSessionPaths(session, path);
  return session;
}
}  // namespace

std::optional<DiskVersion> DiskVersionOf(const fs::path& path) {
  const std::optional<FileStamp> stamp = StampOf(path);
  if (!stamp) return std::nullopt;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return DiskVersion{*stamp, 0};
  return VersionOf(stamp, ReadFileBytes(path, "session"));
}

bool SameFile(const fs::path& a, const fs::path& b) {
  if (a.empty() || b.empty()) return false;
  std::error_code ec_a, ec_b;
  if (fs::equivalent(a, b, ec_a)) return true;  // both exist: hard links and symlinks too
  const fs::path abs_a = fs::absolute(a, ec_a), abs_b = fs::absolute(b, ec_b);
  if (ec_a || ec_b) return a.lexically_normal() == b.lexically_normal();
  const fs::path canon_a = fs::weakly_canonical(abs_a, ec_a), canon_b = fs::weakly_canonical(abs_b, ec_b);
  if (ec_a || ec_b) return abs_a.lexically_normal() == abs_b.lexically_normal();
  return canon_a == canon_b;
}

bool Document::ChangedOnDisk() const {
  if (!on_disk || path.empty()) return false;
  const std::optional<FileStamp> now = StampOf(path);
  if (!now || *now == on_disk->stamp) return false;
  const std::optional<DiskVersion> version = DiskVersionOf(path);
  return version && version->content_hash != on_disk->content_hash;
}

void Document::Save(const fs::path& to) {
  FinishAutosave();  // a write still in flight would bring back the autosave this save removes
  // Save As onto the open file under another spelling is a save of it.
  const bool own_file = to.empty() || SameFile(to, path);
  const fs::path target = own_file ? path : to;
  if (target.empty()) throw Error("save", "", "the session has no file name yet; use Save As");
  if (own_file && ChangedOnDisk())
    throw Error("save", target.string(),
                "changed on disk since it was opened (saved by another studio window, a script or egonav "
                "process): use Save As to keep both, or reopen it");
  if (!own_file) dataset::AdoptIdOfReplacedSession(session, target);  // Save As over another session
  if (session.id.empty()) session.id = dataset::NewSessionId();  // a session from before ids gets one
  RemoveTempFilesOfDeadWritersOf(target);  // a save of it killed mid-write
  const std::string text = dataset::SessionFileText(session, target);
  WriteFileAtomic(target, text);
  on_disk = VersionOf(StampOf(target), text);
  std::error_code ec;
  fs::remove(AutosavePath(target), ec);
  // Saved elsewhere: the old file's autosave goes if it held this document's
  // edits, not if a studio that crashed left it there (still to recover).
  if (!path.empty() && !own_file && (autosaved || recovered)) fs::remove(AutosavePath(path), ec);
  path = target;
  undo.MarkClean();
  recovered = false;
  autosaved = false;
  autosaved_revision.reset();
}

dataset::Session ReadSessionFile(const fs::path& path) {
  return SessionFromFileText(ReadFileBytes(path, "session"), path);
}

Document OpenDocument(const fs::path& path) {
  Document doc;
  // Read once, for the session and its version; stamped first: a write while
  // it is read is caught on save.
  const std::optional<FileStamp> stamp = StampOf(path);
  const std::string text = ReadFileBytes(path, "session");
  doc.session = SessionFromFileText(text, path);
  doc.on_disk = VersionOf(stamp, text);
  doc.path = path;
  return doc;
}

void Document::Autosave() {
  FinishAutosave();
  WriteAutosave(*this);
  autosaved = true;
  autosaved_revision = undo.revision();
}

AutosaveWriter& Document::autosave_writer() {
  if (!autosave_writer_) autosave_writer_ = std::make_unique<AutosaveWriter>();
  return *autosave_writer_;
}

void Document::AutosaveInBackground() {
  if (path.empty()) return;
  autosave_writer().Submit(session, AutosavePath(path));
  autosaved = true;
  autosaved_revision = undo.revision();
}

void Document::FinishAutosave() {
  if (autosave_writer_) autosave_writer_->Wait();
}

std::string Document::TakeAutosaveError() { return autosave_writer_ ? autosave_writer_->TakeError() : std::string(); }

void Document::DropStaleAutosave() {
  if (!autosaved || dirty() || path.empty()) return;
  FinishAutosave();
  std::error_code ec;
  fs::remove(AutosavePath(path), ec);
  autosaved = false;
}

fs::path AutosavePath(const fs::path& session_path) {
  fs::path p = session_path;
  p += ".autosave";
  return p;
}

void WriteAutosave(const Document& doc) {
  if (doc.path.empty()) return;
  dataset::SaveSession(doc.session, AutosavePath(doc.path));
}

std::optional<fs::path> FindRecovery(const fs::path& session_path) {
  const fs::path a = AutosavePath(session_path);
  std::error_code ec;
  if (!fs::exists(a, ec)) return std::nullopt;
  if (fs::exists(session_path, ec) && fs::last_write_time(a, ec) < fs::last_write_time(session_path, ec))
    return std::nullopt;
  return a;
}

namespace {
std::string LocalTime(fs::file_time_type t) {
  const std::time_t tt = std::chrono::system_clock::to_time_t(std::chrono::file_clock::to_sys(t));
  std::tm local{};
  localtime_r(&tt, &local);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M", &local);
  return buf;
}
}  // namespace

std::string DescribeRecovery(const fs::path& session_path) {
  std::error_code ec;
  const fs::file_time_type autosaved = fs::last_write_time(AutosavePath(session_path), ec);
  std::string text = "An autosave of " + session_path.filename().string();
  if (ec) return text + " exists (egonav-gui did not close cleanly).";
  text += " from " + LocalTime(autosaved) + " exists\n(egonav-gui did not close cleanly).";
  const fs::file_time_type saved = fs::last_write_time(session_path, ec);
  if (ec) return text + " The session file itself was never saved.";
  const auto minutes = std::lround(std::chrono::duration<double>(autosaved - saved).count() / 60);
  std::string gap;
  if (minutes < 1)
    gap = "less than a minute";
  else if (minutes < 120)
    gap = std::to_string(minutes) + " min";
  else if (minutes < 48 * 60)
    gap = std::to_string(minutes / 60) + " h " + std::to_string(minutes % 60) + " min";
  else
    gap = std::to_string(minutes / (24 * 60)) + " days";
  return text + "\nThe file was last saved " + LocalTime(saved) + ", " + gap + " earlier.";
}

Document RecoverDocument(const fs::path& session_path) {
  Document doc;
  doc.on_disk = DiskVersionOf(session_path);
  doc.session = ReadSessionFile(AutosavePath(session_path));
  doc.path = session_path;
  doc.recovered = true;
  return doc;
}

bool VideoMissing(const dataset::Session& session) {
  std::error_code ec;
  return !session.source.path.empty() && !fs::exists(session.source.path, ec);
}

}  // namespace egonav::ui
