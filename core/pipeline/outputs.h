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

// Throws Error when `dir` holds a finished session and `overwrite` is false, or
// cannot be written. Each file is replaced atomically.
void WriteProcessOutputs(const dataset::Session& session, const std::filesystem::path& dir,
                         bool overwrite);

void WriteDiagnosticsCsv(const dataset::Session& session, const std::filesystem::path& path);

// True when `dir` holds a complete `egonav process` output.
bool IsCompleteOutput(const std::filesystem::path& dir);

}  // namespace egonav::pipeline
