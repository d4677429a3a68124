// Internal: SuperPoint's convolutions and max pools run on oneDNN directly
// (the library Debian's libtorch itself calls), so that the 3x3 layers can use
// Winograd convolution, which ATen's mkldnn_convolution cannot ask for.
//
// Winograd F(2x2,3x3) / F(4x4,3x3) does the 3x3 convolutions with 2.25-4x
// fewer multiplications; on 2 AVX-512 cores the conv stack at 480x640 drops
// from ~175 ms (direct, at the FMA peak) to ~113 ms. conv1a (one input
// channel, padded to 16 by Winograd) and the 1x1 heads stay direct. The cost
// is rounding: against direct convolution the softmax scores differ by up to
// ~3e-6 and the normalised descriptors by ~3e-7 (measured on the golden
// images; the reference port's tolerances are 1e-5).
//
// Primitives (and the weights in their formats) are built for one input size
// and rebuilt when the size changes (~50 ms).
//
//   SuperPointDnnl net(weights, /*winograd=*/true);
//   SuperPointDnnl::Outputs o = net.Run(pixels, h, w, /*want_encoder=*/false);
//   // o.semi [1, 65, h/8, w/8], o.desc [1, 256, h/8, w/8]: plain float tensors
#pragma once

#include <map>
#include <memory>
#include <string>

#include <ATen/ATen.h>

namespace egonav::features::detail {

class SuperPointDnnl {
 public:
  // `weights`: "conv1a.weight" [out, in, k, k], "conv1a.bias" [out], ... for
  // the 12 layers of SuperPoint. winograd = false gives direct convolution
  // everywhere (the same numbers as ATen's oneDNN path).
  SuperPointDnnl(const std::map<std::string, at::Tensor>& weights, bool winograd);
  ~SuperPointDnnl();
  SuperPointDnnl(const SuperPointDnnl&) = delete;
  SuperPointDnnl& operator=(const SuperPointDnnl&) = delete;

  struct Outputs {
    at::Tensor encoder;  // [1, 128, h/8, w/8] after conv4b + ReLU; undefined unless asked for
    at::Tensor semi;     // [1, 65, h/8, w/8] detector logits (convPb)
    at::Tensor desc;     // [1, 256, h/8, w/8] raw descriptors (convDb)
  };
  // `image`: h x w floats in [0, 1], row-major. h, w >= 8.
  Outputs Run(const float* image, int h, int w, bool want_encoder);

  // How many 3x3 layers run as Winograd for the current size (0 before Run).
  int WinogradLayers() const;

 private:
  struct Net;
  std::map<std::string, at::Tensor> weights_;
  bool winograd_;
  std::unique_ptr<Net> net_;
};

}  // namespace egonav::features::detail
