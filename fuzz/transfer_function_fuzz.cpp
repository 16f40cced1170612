// The TF / PTF text format (--tf, --ptf, docs/volumes.md): parse, evaluate, resolve, write back
// and parse again (the text must round-trip), and the PTF made from it.
#include <cmath>

#include "fuzz_common.hpp"
#include "kinvis/volume/particle_tf.hpp"
#include "kinvis/volume/transfer_function.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  kinvis::fuzz::expectInputErrorOnly([&] {
    const kinvis::TransferFunction tf = kinvis::TransferFunction::parse(text, "input.tf");
    const kinvis::TransferFunction abs = tf.resolve(-3.0, 1000.0);
    for (double s : {-1e30, -5.0, 0.0, 0.5, 1.0, 999.0, 1e30}) {
      const kinvis::Vec4f c = abs.at(s);
      if (!c.allFinite()) std::abort();
    }
    const kinvis::TransferFunction again = kinvis::TransferFunction::parse(tf.toText(), "round trip");
    if (again.points().size() != tf.points().size()) std::abort();
    const kinvis::ParticleTransferFunction ptf = kinvis::ParticleTransferFunction::fromTransferFunction(abs);
    (void)ptf;
  });
  return 0;
}
