#include "core/dataset/actions_csv.h"

#include <charconv>
#include <cstdio>
#include <map>
#include <optional>
#include <sstream>

#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace egonav::dataset {
namespace {

constexpr const char* kWhat = "actions csv";

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (char ch : line) {
    if (ch == ',') {
      cells.push_back(std::move(cell));
      cell.clear();
    } else if (ch != '\r') {
      cell += ch;
    }
  }
  cells.push_back(std::move(cell));
  for (std::string& c : cells) {
    size_t b = c.find_first_not_of(" \t"), e = c.find_last_not_of(" \t");
    c = b == std::string::npos ? std::string() : c.substr(b, e - b + 1);
    if (c.size() >= 2 && c.front() == '"' && c.back() == '"') c = c.substr(1, c.size() - 2);
  }
  return cells;
}

template <typename T>
T ParseNumber(const std::string& text, const std::string& column, const std::string& where) {
  T value{};
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end)
    throw Error(kWhat, where, "column '" + column + "': '" + text + "' is not a number");
  return value;
}

}  // namespace

void WriteActionsCsv(const std::filesystem::path& path, const std::vector<ActionRow>& rows) {
  std::string text = "frame,t_s,linear,angular,action,linear_m_s,angular_rad_s,source\n";
  text.reserve(rows.size() * 64 + text.size());
  char buf[256];
  for (const ActionRow& r : rows) {
    if (r.source.find_first_of(",\n\r\"") != std::string::npos)
      throw Error(kWhat, path.string(), "source '" + r.source + "' contains a comma, quote or newline");
    std::snprintf(buf, sizeof(buf), "%lld,%.6f,%d,%d,%s,%.6g,%.6g,", static_cast<long long>(r.frame), r.t_s,
                  static_cast<int>(r.action.linear), static_cast<int>(r.action.angular),
                  motion::ToString(r.action).c_str(), r.linear_m_s, r.angular_rad_s);
    text += buf;
    text += r.source;
    text += '\n';
  }
  WriteFileAtomic(path, text);
}

std::vector<ActionRow> ReadActionsCsv(const std::filesystem::path& path) {
  std::istringstream in(ReadFileBytes(path, kWhat));
  std::string line;
  int line_no = 0;
  std::map<std::string, size_t> column;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::vector<std::string> names = SplitCsvLine(line);
    for (size_t i = 0; i < names.size(); ++i)
      if (!column.emplace(names[i], i).second)
        throw Error(kWhat, path.string() + ":" + std::to_string(line_no), "column '" + names[i] + "' repeated");
    break;
  }
  if (column.empty()) throw Error(kWhat, path.string(), "empty file (expected a header row)");
  for (const char* required : {"frame", "action"})
    if (!column.count(required))
      throw Error(kWhat, path.string() + ":" + std::to_string(line_no),
                  std::string("header lacks the column '") + required + "'");
  auto find = [&](const char* name) -> std::optional<size_t> {
    auto it = column.find(name);
    return it == column.end() ? std::nullopt : std::optional<size_t>(it->second);
  };
  const size_t c_frame = column["frame"], c_action = column["action"];
  const auto c_t = find("t_s"), c_lin = find("linear"), c_ang = find("angular"), c_lin_ms = find("linear_m_s"),
             c_ang_rs = find("angular_rad_s"), c_source = find("source");

  std::vector<ActionRow> rows;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = path.string() + ":" + std::to_string(line_no);
    std::vector<std::string> cells = SplitCsvLine(line);
    if (cells.size() < column.size())
      throw Error(kWhat, where,
                  "has " + std::to_string(cells.size()) + " cells, the header has " + std::to_string(column.size()));
    ActionRow r;
    r.frame = ParseNumber<int64_t>(cells[c_frame], "frame", where);
    try {
      r.action = motion::ActionFromString(cells[c_action]);
    } catch (const Error& e) {
      throw Error(kWhat, where, "column 'action': " + e.problem());
    }
    if (c_t) r.t_s = ParseNumber<double>(cells[*c_t], "t_s", where);
    if (c_lin && static_cast<int>(r.action.linear) != ParseNumber<int>(cells[*c_lin], "linear", where))
      throw Error(kWhat, where, "column 'linear' (" + cells[*c_lin] + ") disagrees with action '" + cells[c_action] + "'");
    if (c_ang && static_cast<int>(r.action.angular) != ParseNumber<int>(cells[*c_ang], "angular", where))
      throw Error(kWhat, where,
                  "column 'angular' (" + cells[*c_ang] + ") disagrees with action '" + cells[c_action] + "'");
    if (c_lin_ms) r.linear_m_s = ParseNumber<double>(cells[*c_lin_ms], "linear_m_s", where);
    if (c_ang_rs) r.angular_rad_s = ParseNumber<double>(cells[*c_ang_rs], "angular_rad_s", where);
    if (c_source) r.source = cells[*c_source];
    if (!rows.empty() && r.frame <= rows.back().frame)
      throw Error(kWhat, where, "frame " + std::to_string(r.frame) + " does not follow frame " +
                                    std::to_string(rows.back().frame) + " (frames must increase)");
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace egonav::dataset
