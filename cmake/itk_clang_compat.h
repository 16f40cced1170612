// Forced first include of kinvis_io's sources when the compiler is clang (the fuzz and TSan
// builds). Debian's ITK 5.2 generated its compiler detection for GCC only: with clang it stops at
// "Unsupported compiler". Its header is read once here while clang poses as the GCC that built
// ITK; its include guard then keeps the real compiler's view for everything after.
#pragma once
#if defined(__clang__) && !defined(ITK_COMPILER_DETECTION_H)
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wbuiltin-macro-redefined"
#pragma push_macro("__clang__")
#pragma push_macro("__GNUC__")
#pragma push_macro("__GNUC_MINOR__")
#undef __clang__
#undef __GNUC__
#undef __GNUC_MINOR__
#define __GNUC__ 12
#define __GNUC_MINOR__ 2
#include <itk_compiler_detection.h>
#pragma pop_macro("__GNUC_MINOR__")
#pragma pop_macro("__GNUC__")
#pragma pop_macro("__clang__")
#pragma clang diagnostic pop
#endif
