// A compact account of a session: frame counts per VO status, action
// histogram, warnings. Printed by the CLI (human text or --json) and used by
// the demo report. The JSON has the warnings; the text leaves them to the
// caller (the CLI prints them on stderr).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "core/dataset/session.h"

namespace egonav::pipeline {

nlohmann::json SessionSummary(const dataset::Session& session);
std::string FormatSummary(const nlohmann::json& summary);

}  // namespace egonav::pipeline
