#pragma once
// Image quality against a reference, for judging lossy particle textures (Sec. V-B, Fig. 14):
// played-back frames of a compressed bake against the uncompressed bake.
#include <cstddef>
#include <cstdint>

namespace kinvis {

/// Peak signal-to-noise ratio of a against b (count 8-bit samples each), dB with peak 255;
/// +infinity when they are identical.
double psnr(const uint8_t* a, const uint8_t* b, size_t count);

/// Mean structural similarity (Wang et al. 2004) of two 8-bit images of width x height pixels with
/// `channels` interleaved channels (1: grey; 3 or 4: RGB(A), compared on BT.601 luma), over every
/// position of an 11x11 Gaussian window (sigma 1.5 pixels) that fits inside the image, constants
/// K1 = 0.01, K2 = 0.03. 1 for identical images; both sides need at least 11 pixels.
double ssim(const uint8_t* a, const uint8_t* b, int width, int height, int channels);

}  // namespace kinvis
