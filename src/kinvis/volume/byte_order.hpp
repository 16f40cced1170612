#pragma once
// Whether a volume's samples look read in the wrong byte order. A raw scan from a big-endian
// machine read with the default --endian little, a VTK legacy file written little-endian (the
// format is big-endian), or a MetaImage header without BinaryDataByteOrderMSB: each loaded without
// a word as noise spanning the type's range. Real samples vary smoothly from voxel to voxel;
// the same bytes in the wrong order do not, so such a load is now warned about.
#include <optional>
#include <string>

#include "kinvis/volume/scalar_volume.hpp"

namespace kinvis {

/// How alike neighbouring samples are as read and in the other byte order: the correlation of
/// each sample with the next along x, over up to 2^20 pairs (rows spread through the volume),
/// leaving out pairs of equal samples (a constant background reads constant either way); float
/// samples log-compressed, so that a few huge values do not decide it. Samples below 256 of a
/// 16-bit type read in the wrong order are the right ones times 256: that cannot be told, and
/// need not be (the picture is the same, only the values are scaled).
struct ByteOrderEvidence {
  double asRead = 0, swapped = 0;  ///< neighbour correlations, -1..1
};

/// The evidence for a volume whose samples were stored as 16- or 32-bit integers or 32-bit
/// floats (storedType int16 ... float32, which its float values give back exactly enough); none
/// for other types, or too few unequal neighbours (fewer than 256) to tell.
std::optional<ByteOrderEvidence> byteOrderEvidence(const ScalarVolume& volume);

/// "" or, where the samples look byte-swapped, "; the float32 samples look byte-swapped
/// (neighbouring samples correlate ... as read and ... in the other byte order)", to end a message.
std::string byteSwapHint(const ScalarVolume& volume);

/// Logs one warning when the samples look byte-swapped (smooth in the other order, not as read),
/// naming the file and `remedy` (what the user can change: "--endian big", a header field).
void warnIfByteSwapped(const ScalarVolume& volume, const std::string& remedy);

}  // namespace kinvis
