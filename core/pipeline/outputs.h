// The files `egonav process` writes into its output folder:
//   session.json      the session (core/dataset/session.h), written last: its
//                     presence means the folder is complete (batch resumes on it)
//   diagnostics.csv   one row per frame: VO diagnostics, every motion signal, labels
//   trajectory.tum    the VO trajectory (TUM format, loads in evo)
#pragma once

#include <filesystem>

#include "core/dataset/session.h"

namespace egonav::pipeline {

inline constexpr const char* kSessionFileName = "session.json";

inline constexpr const char* kPreviousSessionFileName = "session.previous.json";

// Before `session` is written into `dir` over an earlier session (process
// --overwrite, a batch redo): it takes that session's id when it is of the
// same video (dataset::AdoptIdOfReplacedSession); the earlier session is kept
// as session.previous.json; and when a person had edited it (corrected
// labels, episodes split, trimmed, prompted or retagged), `session` gets a
// warning saying so and where they are, since they are not in the new one.
void PrepareToReplace(dataset::Session& session, const std::filesystem::path& dir);
// The same for any session file (the studio processing onto one): it is kept
// as PreviousSessionPath(session_file). A kept session that holds a person's
// edits is never replaced: a second run over an unedited session leaves it,
// and one over an edited session moves it aside (session.previous.2.json).
void PrepareToReplaceSessionFile(dataset::Session& session, const std::filesystem::path& session_file);
// walk.session.json -> walk.session.previous.json (session.json -> session.previous.json).
std::filesystem::path PreviousSessionPath(const std::filesystem::path& session_file);

// Before a run into `dir`: makes it (throws Error when it cannot be written)
// and removes the temporary files a run killed there left (a video that fails
// again never gets to a clean-up after its outputs).
void PrepareOutputFolder(const std::filesystem::path& dir);

// Throws Error when `dir` holds a finished session and `overwrite` is false, or
// cannot be written. Each file is replaced atomically.
void WriteProcessOutputs(const dataset::Session& session, const std::filesystem::path& dir,
                         bool overwrite);

void WriteDiagnosticsCsv(const dataset::Session& session, const std::filesystem::path& path);

// True when `dir` holds a complete `egonav process` output.
bool IsCompleteOutput(const std::filesystem::path& dir);

}  // namespace egonav::pipeline
