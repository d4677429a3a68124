#include "app/unknown_flag.h"

#include <algorithm>
#include <cctype>
#include <vector>

namespace egonav::cli {

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

namespace {
// "-o" and the like; not "-1" (a negative value) nor "-" (standard input).
bool IsShortFlag(const std::string& word) {
  return word.size() == 2 && word[0] == '-' && std::isalpha(static_cast<unsigned char>(word[1]));
}
}  // namespace

std::string UnknownFlag(CLI::App& app, int argc, char** argv) {
  CLI::App* at = &app;
  std::string path = app.get_name();
  std::vector<CLI::App*> chain = {at};
  std::vector<std::string> flags;
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word == "--") break;
    if (word.rfind("--", 0) == 0 || IsShortFlag(word)) {
      flags.push_back(word.substr(0, word.find('=')));
      continue;
    }
    const std::vector<CLI::App*> commands = at->get_subcommands([](CLI::App*) { return true; });
    auto sub = std::find_if(commands.begin(), commands.end(), [&](CLI::App* c) { return c->check_name(word); });
    if (sub != commands.end()) {
      at = *sub;
      chain.push_back(at);
      path += " " + word;
    }
  }
  for (const std::string& flag : flags) {
    const bool is_short = flag.rfind("--", 0) != 0;
    bool known = false;
    std::string nearest;
    size_t best = 3;  // at most two edits away: a typo, not another flag
    for (CLI::App* command : chain)
      for (const CLI::Option* option : command->get_options()) {
        for (const std::string& name : option->get_snames())
          if ("-" + name == flag) known = true;
        for (const std::string& name : option->get_lnames()) {
          if ("--" + name == flag) known = true;
          if (is_short) continue;  // one letter is no basis for a guess
          if (const size_t d = EditDistance("--" + name, flag); d < best) {
            best = d;
            nearest = "--" + name;
          }
        }
      }
    if (known) continue;
    return flag + " is not a flag of " + path + (nearest.empty() ? "" : " (did you mean " + nearest + "?)") +
           "; see " + path + " --help";
  }
  return "";
}

}  // namespace egonav::cli
