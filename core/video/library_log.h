// FFmpeg and OpenCV print their own lines on stderr when a packet is damaged
// ("Invalid NAL unit size", "partial file") or an image cannot be read. They
// repeat, in the libraries' words and with pointers in them, what egonav's own
// errors and warnings say, and they land in the middle of the progress line.
// The egonav executables call this once at start-up: their log stays the one
// line that names the file. EGONAV_LIBRARY_LOG=1 brings the libraries' lines
// back, warnings included (for a bug report about a video that decodes wrongly).
#pragma once

namespace egonav::video {

// Sets FFmpeg's log level to fatal and OpenCV's to error; with
// EGONAV_LIBRARY_LOG set to anything but "0" or "", to warning for both.
void QuietLibraryLogs();

}  // namespace egonav::video
