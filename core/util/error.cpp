#include "core/util/error.h"

namespace egonav {
namespace {
std::string Compose(const std::string& what, const std::string& where,
                    const std::string& problem) {
  std::string message = what;
  if (!where.empty()) message += ": " + where;
  message += ": " + problem;
  return message;
}
}  // namespace

Error::Error(std::string what, std::string where, std::string problem)
    : std::runtime_error(Compose(what, where, problem)),
      where_(std::move(where)),
      problem_(std::move(problem)) {}

Error::Error(const std::string& message) : std::runtime_error(message), problem_(message) {}

}  // namespace egonav
