// A 2D RGBA texture holding one video frame, re-uploaded in place when the size
// is unchanged. Its id is passed to ImGui::Image as an ImTextureID.
#pragma once

#include <opencv2/core.hpp>

#include "ui/gfx/gl.h"

namespace egonav::ui {

class Texture {
 public:
  Texture() = default;
  ~Texture();
  Texture(const Texture&) = delete;
  Texture& operator=(const Texture&) = delete;

  // `image`: 8-bit BGR, BGRA or gray, any size; throws Error for anything else.
  void Upload(const cv::Mat& image);
  GLuint id() const { return id_; }
  void* imgui_id() const { return reinterpret_cast<void*>(static_cast<intptr_t>(id_)); }
  int width() const { return width_; }
  int height() const { return height_; }
  bool empty() const { return id_ == 0 || width_ == 0; }

 private:
  GLuint id_ = 0;
  int width_ = 0, height_ = 0;
  cv::Mat rgba_;  // the upload's staging copy, kept to reuse its memory
};

}  // namespace egonav::ui
