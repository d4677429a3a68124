// Project exception type. Thrown for bad input and broken preconditions; caught
// at the CLI and GUI boundary and shown as one line. Expected per-frame outcomes
// (VO lost, low parallax) are values, never exceptions.
//
//   throw egonav::Error("calibration", path, "field 'fx' must be a positive number");
//   -> "calibration: /data/cam.json: field 'fx' must be a positive number"
#pragma once

#include <stdexcept>
#include <string>

namespace egonav {

class Error : public std::runtime_error {
 public:
  // `what`: the kind of thing that failed ("video", "session", "calibration");
  // `where`: a file path, field or frame that locates it (may be empty);
  // `problem`: what is wrong, phrased for the user.
  Error(std::string what, std::string where, std::string problem);
  explicit Error(const std::string& message);

  const std::string& where() const { return where_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string where_;
  std::string problem_;
};

// Thrown when the user cancels a long job through a CancelToken.
class Cancelled : public Error {
 public:
  Cancelled() : Error("cancelled by user") {}
  // `note`: what the cancelled work left behind, for the user ("hdf5 had been written and stays ...").
  explicit Cancelled(std::string note) : Error("cancelled by user; " + note), note_(std::move(note)) {}
  const std::string& note() const { return note_; }

 private:
  std::string note_;
};

}  // namespace egonav
