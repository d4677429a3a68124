#include "ui/gfx/texture.h"

#include <opencv2/imgproc.hpp>

#include "core/util/error.h"
#include "ui/gfx/texture_registry.h"

namespace egonav::ui {

Texture::~Texture() {
  if (!id_) return;
  ForgetTexture(id_);
  glDeleteTextures(1, &id_);
}

void Texture::Upload(const cv::Mat& image) {
  if (image.empty()) return;
  // RGBA, the texture's own layout: Mesa then copies rows as they are. From
  // BGR or BGRA it swizzles one byte at a time, which with llvmpipe was a
  // tenth of all the CPU a playing studio used (cvtColor's SIMD is ~5x faster).
  const int channels = image.channels();
  if (image.depth() != CV_8U || (channels != 1 && channels != 3 && channels != 4))
    throw Error("texture", "", "needs an 8-bit gray, BGR or BGRA image");
  cv::cvtColor(image, rgba_, channels == 1 ? cv::COLOR_GRAY2RGBA : channels == 3 ? cv::COLOR_BGR2RGBA : cv::COLOR_BGRA2RGBA);
  if (!id_) {
    glGenTextures(1, &id_);
    glBindTexture(GL_TEXTURE_2D, id_);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }
  glBindTexture(GL_TEXTURE_2D, id_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  if (rgba_.cols == width_ && rgba_.rows == height_) {
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, rgba_.cols, rgba_.rows, GL_RGBA, GL_UNSIGNED_BYTE, rgba_.data);
  } else {
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, rgba_.cols, rgba_.rows, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba_.data);
    width_ = rgba_.cols;
    height_ = rgba_.rows;
  }
  NoteTextureContentChanged(id_, /*opaque=*/channels != 4);  // alpha 255 from BGR or gray
}

}  // namespace egonav::ui
