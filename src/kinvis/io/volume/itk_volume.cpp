// Every ITK call of kinvis lives in this file (ITK headers cost ~17 s per translation unit).
// The IO factories are registered here in code (DEPENDENCIES.md trap 1).
#include <fcntl.h>
#include <unistd.h>

#if defined(__SANITIZE_ADDRESS__)
#define KINVIS_SANITIZER_REPORTS 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define KINVIS_SANITIZER_REPORTS 1
#endif
#endif
#if KINVIS_SANITIZER_REPORTS
#include <sanitizer/common_interface_defs.h>
#endif

#include <itkGDCMImageIO.h>
#include <itkGDCMImageIOFactory.h>
#include <itkGDCMSeriesFileNames.h>
#include <itkImageFileReader.h>
#include <itkImageFileWriter.h>
#include <itkImageSeriesReader.h>
#include <itkImageSeriesWriter.h>
#include <itkMetaDataObject.h>
#include <itkMetaImageIO.h>
#include <itkMetaImageIOFactory.h>
#include <itkNiftiImageIO.h>
#include <itkNiftiImageIOFactory.h>
#include <itkNrrdImageIO.h>
#include <itkNrrdImageIOFactory.h>
#include <itkNumericSeriesFileNames.h>
#include <itkOutputWindow.h>
#include <itkVTKImageIO.h>
#include <itkVTKImageIOFactory.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <mutex>
#include <sstream>

#include "kinvis/core/error.hpp"
#include "kinvis/core/classic_numbers.hpp"
#include "kinvis/core/large_memory.hpp"
#include "kinvis/core/log.hpp"
#include "kinvis/io/load_volume.hpp"
#include "kinvis/io/volume/volume_file_text.hpp"
#include "kinvis/io/volume/volume_header.hpp"
#include "kinvis/io/volume/volume_preflight.hpp"

namespace kinvis {
namespace {

using FloatImage = itk::Image<float, 3>;

/// The writers are found through ITK's factories (by the output's extension); the readers are
/// chosen by imageFormatOf and created directly.
void registerFactories() {
  static std::once_flag once;
  std::call_once(once, [] {
    itk::NrrdImageIOFactory::RegisterOneFactory();
    itk::NiftiImageIOFactory::RegisterOneFactory();
    itk::MetaImageIOFactory::RegisterOneFactory();
    itk::GDCMImageIOFactory::RegisterOneFactory();
    itk::VTKImageIOFactory::RegisterOneFactory();
    // Library warnings never reach the terminal (issue 18): the user gets one line of ours.
    itk::Object::GlobalWarningDisplayOff();
  });
}

/// MetaIO (in ITK) prints its parse errors to std::cerr, and GDCM hands OpenJPEG's messages about
/// a damaged JPEG 2000 codestream to fprintf(stderr) (fuzz_volume_dicom:
/// tests/io/regressions/dicom_j2k_damaged_openjpeg_leak/). kinvis itself never writes there while
/// ITK reads, so both are muted meanwhile: the ITK exception that follows becomes our one line.
/// A sanitizer build's reports still reach the terminal (make sanitize, make fuzz).
class MuteLibraryOutput {
 public:
  MuteLibraryOutput() : saved_(std::cerr.rdbuf(nullptr)) {
    std::fflush(stderr);
    savedFd_ = ::dup(STDERR_FILENO);
    const int devNull = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (savedFd_ >= 0 && devNull >= 0) {
      ::dup2(devNull, STDERR_FILENO);
      reportTo(savedFd_);
    }
    if (devNull >= 0) ::close(devNull);
  }
  ~MuteLibraryOutput() {
    std::fflush(stderr);
    if (savedFd_ >= 0) {
      ::dup2(savedFd_, STDERR_FILENO);
      reportTo(STDERR_FILENO);
      ::close(savedFd_);
    }
    std::cerr.rdbuf(saved_);
  }
  MuteLibraryOutput(const MuteLibraryOutput&) = delete;
  MuteLibraryOutput& operator=(const MuteLibraryOutput&) = delete;

 private:
  static void reportTo([[maybe_unused]] int fd) {
#if KINVIS_SANITIZER_REPORTS
    __sanitizer_set_report_fd(reinterpret_cast<void*>(intptr_t(fd)));
#endif
  }

  std::streambuf* saved_;
  int savedFd_ = -1;
};

using volume_file::endsWith;
using volume_file::lower;

/// A file format kinvis reads through ITK: the extensions that name it (lower case), how the
/// user reads it, what its reader looks for, that reader, and whether the reader also refuses a
/// name whose extension is not in lower case (MetaIO: `V.MHA`).
struct ImageFormat {
  std::vector<const char*> extensions;
  const char* name;
  const char* expected;
  itk::ImageIOBase::Pointer (*make)();
  bool lowerCaseOnly = false;
};

template <class IO>
itk::ImageIOBase::Pointer makeIo() {
  return IO::New().GetPointer();
}

const std::vector<ImageFormat>& imageFormats() {
  static const std::vector<ImageFormat> formats = {
      {{".mha", ".mhd"}, "MetaImage header", "KEY = VALUE lines from NDims on", makeIo<itk::MetaImageIO>, true},
      {{".nrrd", ".nhdr"}, "NRRD file", "NRRD000N on its first line", makeIo<itk::NrrdImageIO>},
      {{".nii", ".nii.gz"}, "NIfTI-1 file", "a 348-byte NIfTI-1 header", makeIo<itk::NiftiImageIO>},
      {{".vtk"}, "VTK legacy file", "'# vtk DataFile Version' on its first line", makeIo<itk::VTKImageIO>},
      {{".dcm"}, "DICOM file", "DICM at byte 128 or a DICOM data set", makeIo<itk::GDCMImageIO>},
  };
  return formats;
}

/// The format a file's extension (any case) names; null for one kinvis does not read with ITK.
const ImageFormat* imageFormatOf(const std::string& path) {
  const std::string l = lower(path);
  for (const ImageFormat& f : imageFormats())
    for (const char* e : f.extensions)
      if (endsWith(l, e)) return &f;
  return nullptr;
}

/// The reader of a volume file, chosen by its extension as kinvis dispatches volumes, and
/// asked alone whether it can read the file; null for an extension kinvis does not read with ITK.
/// Never ITK's factory probe (CreateImageIO): that asks every registered reader, GDCM's too, and
/// GDCM asserts (abort) on a truncated DICOM stream whatever the file is named (fuzz_volume_mhd:
/// a .mhd holding DICM at byte 128). Throws InputError for a file not of its extension's format.
itk::ImageIOBase::Pointer readerFor(const std::string& path) {
  const ImageFormat* format = imageFormatOf(path);
  if (!format) return nullptr;
  itk::ImageIOBase::Pointer io = format->make();
  if (io->CanReadFile(path.c_str())) return io;
  const std::string l = lower(path);
  for (const char* e : format->extensions)
    if (format->lowerCaseOnly && endsWith(l, e) && !endsWith(path, e))
      throw InputError(path, "", std::string("ITK reads a ") + format->name + " only when its name ends in " + e +
                                     " in lower case: rename the file");
  throw InputError(path, "", std::string("not a ") + format->name + " as its extension says (expected " +
                                 format->expected + ")");
}

/// The sample type as kinvis info spells it (the raw reader's names): uint8 int16 float32 ...
std::string storedTypeName(const itk::ImageIOBase& io) {
  using C = itk::IOComponentEnum;
  const std::string bits = std::to_string(8 * io.GetComponentSize());
  switch (io.GetComponentType()) {
    case C::UCHAR:
    case C::USHORT:
    case C::UINT:
    case C::ULONG:
    case C::ULONGLONG:
      return "uint" + bits;
    case C::CHAR:
    case C::SHORT:
    case C::INT:
    case C::LONG:
    case C::LONGLONG:
      return "int" + bits;
    case C::FLOAT:
    case C::DOUBLE:
      return "float" + bits;
    default:
      return "";
  }
}

/// The geometry ITK took from the header, checked before any image is built from it (ITK aborts
/// inside vnl on a non-finite spacing and crashes later on extreme ones).
void checkImageInformation(const std::string& path, const itk::ImageIOBase& io) {
  VolumeGeometry g;
  g.dimensions = int(io.GetNumberOfDimensions());
  checkVolumeGeometry(path, "header", g);
  for (unsigned a = 0; a < 3; ++a) {
    g.sizes.push_back(double(io.GetDimensions(a)));
    g.spacing.push_back(io.GetSpacing(a));
    g.origin.push_back(io.GetOrigin(a));
  }
  g.direction.resize(9);
  for (unsigned a = 0; a < 3; ++a) {
    const std::vector<double> column = io.GetDirection(a);
    for (unsigned r = 0; r < 3 && r < column.size(); ++r) g.direction[3 * r + a] = column[r];
  }
  checkVolumeGeometry(path, "header", g);
}

/// ITK's messages span lines and name ITK source files and objects; keep the description, on one
/// line, without the "ITK ERROR: VTKImageIO(0x55...): " in front of some.
std::string shortMessage(const itk::ExceptionObject& e) {
  std::string d = e.GetDescription();
  // "itk::ERROR: NrrdImageIO(0x55...): " names ITK's object and its address, nothing of the file.
  for (const char* prefix : {"ITK ERROR: ", "itk::ERROR: "})
    if (d.rfind(prefix, 0) == 0)
      if (const size_t end = d.find("): "); end != std::string::npos) d.erase(0, end + 3);
  // NrrdIO chains its messages from the outermost call in: "... [nrrd] nrrdLoad: trouble reading
  // ... [nrrd] _nrrdDataFNCheck: expected 3 filenames (of 2-D pieces) but got 2". The innermost
  // says what is wrong with the file.
  if (const size_t last = d.rfind("[nrrd] "); last != std::string::npos) {
    d.erase(0, last + 7);
    if (const size_t colon = d.find(": "); colon != std::string::npos && d.find(' ') > colon) d.erase(0, colon + 2);
  }
  std::replace(d.begin(), d.end(), '\n', ' ');
  while (!d.empty() && (d.back() == ' ' || d.back() == '\r')) d.pop_back();
  return d.empty() ? std::string("read failed") : d;
}

/// The grid and placement of an image (its largest region), without samples.
ScalarVolume geometryOf(const FloatImage* image, const std::string& source) {
  ScalarVolume v;
  const auto size = image->GetLargestPossibleRegion().GetSize();
  v.dims = Vec3i(int(size[0]), int(size[1]), int(size[2]));
  for (int a = 0; a < 3; ++a) {
    v.spacing[a] = image->GetSpacing()[a];
    v.origin[a] = image->GetOrigin()[a];
    for (int b = 0; b < 3; ++b) v.direction(a, b) = image->GetDirection()(a, b);
  }
  v.source = source;
  return v;
}

/// The image's samples as a volume; `storedType` as the file stores them (for validate()'s
/// byte-order hint), "" where not known.
ScalarVolume fromImage(const FloatImage* image, const std::string& source, const std::string& storedType) {
  ScalarVolume v = geometryOf(image, source);
  v.storedType = storedType;
  const float* p = image->GetBufferPointer();
  v.values.assign(p, p + v.voxelCount());
  v.validate();
  return v;
}

constexpr size_t kSlabVoxels = size_t(1) << 24;  // samples read at once in a streamed read

/// `n` samples of component type T at `raw` as floats at `out`, in parallel.
template <class T>
void toFloats(const char* raw, size_t n, float* out) {
  const T* in = reinterpret_cast<const T*>(raw);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i) out[i] = float(in[i]);
}

/// Reads a large scan slab by slab of slices where its format can stream (MetaImage, ...): the
/// file's samples in their stored type straight from its ImageIO, converted to float in parallel
/// into the volume, so the samples are held once, as floats, never beside a copy of the scan.
ScalarVolume readInSlabs(itk::ImageFileReader<FloatImage>& reader, const std::string& path,
                         const std::string& storedType) {
  reader.UpdateOutputInformation();
  ScalarVolume v = geometryOf(reader.GetOutput(), path);
  v.storedType = storedType;
  itk::ImageIOBase& io = *reader.GetImageIO();
  using C = itk::IOComponentEnum;
  const C type = io.GetComponentType();
  const size_t bytes = io.GetComponentSize();
  const size_t slice = size_t(v.dims.x()) * size_t(v.dims.y());
  const int slabSlices = int(std::max<size_t>(1, kSlabVoxels / slice));
  resizeLarge(v.values, v.voxelCount());
  std::vector<char> raw(size_t(std::min(slabSlices, v.dims.z())) * slice * bytes);
  for (int z0 = 0; z0 < v.dims.z(); z0 += slabSlices) {
    const int slices = std::min(slabSlices, v.dims.z() - z0);
    itk::ImageIORegion region(3);
    for (unsigned a = 0; a < 2; ++a) region.SetIndex(a, 0), region.SetSize(a, size_t(v.dims[int(a)]));
    region.SetIndex(2, z0);
    region.SetSize(2, size_t(slices));
    io.SetIORegion(region);
    io.Read(raw.data());
    const size_t n = slice * size_t(slices);
    float* out = v.values.data() + size_t(z0) * slice;
    switch (type) {
      case C::UCHAR: toFloats<uint8_t>(raw.data(), n, out); break;
      case C::CHAR: toFloats<int8_t>(raw.data(), n, out); break;
      case C::USHORT: toFloats<uint16_t>(raw.data(), n, out); break;
      case C::SHORT: toFloats<int16_t>(raw.data(), n, out); break;
      case C::UINT: toFloats<uint32_t>(raw.data(), n, out); break;
      case C::INT: toFloats<int32_t>(raw.data(), n, out); break;
      case C::ULONG:
      case C::ULONGLONG: toFloats<uint64_t>(raw.data(), n, out); break;
      case C::LONG:
      case C::LONGLONG: toFloats<int64_t>(raw.data(), n, out); break;
      case C::FLOAT: toFloats<float>(raw.data(), n, out); break;
      case C::DOUBLE: toFloats<double>(raw.data(), n, out); break;
      default: throw InputError(path, "", "cannot read the volume: samples of type " + io.GetComponentTypeAsString(type));
    }
  }
  v.validate();
  return v;
}

FloatImage::Pointer toImage(const ScalarVolume& v) {
  auto image = FloatImage::New();
  FloatImage::SizeType size;
  FloatImage::SpacingType spacing;
  FloatImage::PointType origin;
  FloatImage::DirectionType direction;
  for (int a = 0; a < 3; ++a) {
    size[a] = itk::SizeValueType(v.dims[a]);
    spacing[a] = v.spacing[a];
    origin[a] = v.origin[a];
    for (int b = 0; b < 3; ++b) direction(a, b) = v.direction(a, b);
  }
  image->SetRegions(FloatImage::RegionType(size));
  image->SetSpacing(spacing);
  image->SetOrigin(origin);
  image->SetDirection(direction);
  image->Allocate();
  std::copy(v.values.begin(), v.values.end(), image->GetBufferPointer());
  return image;
}

/// True when the file's header gives an anatomical frame: a NIfTI qform or sform code > 0, or an
/// NRRD `space` (ITK turns RAS and LAS into LPS and names the space only then). MetaImage's
/// AnatomicalOrientation is written by ITK for every image, so it says nothing and is not read.
bool hasAnatomicalOrientation(const itk::MetaDataDictionary& dict) {
  std::string text;
  for (const char* key : {"qform_code", "sform_code"})
    if (itk::ExposeMetaData<std::string>(dict, key, text) && std::atoi(text.c_str()) > 0)
      return true;
  return itk::ExposeMetaData<std::string>(dict, "NRRD_space", text) && !text.empty();
}

/// Three numbers of a DICOM tag written "a\b\c" (six for "0020|0037"); empty when it is not so.
std::vector<double> tagNumbers(const itk::MetaDataDictionary& dict, const char* tag) {
  std::string text;
  std::vector<double> v;
  if (!itk::ExposeMetaData<std::string>(dict, tag, text)) return v;
  for (size_t begin = 0; begin <= text.size();) {
    const size_t end = std::min(text.find('\\', begin), text.size());
    const std::string part = text.substr(begin, end - begin);
    char* stop = nullptr;
    const double x = std::strtod(part.c_str(), &stop);
    if (stop == part.c_str() || !std::isfinite(x)) return {};
    v.push_back(x);
    begin = end + 1;
  }
  return v;
}

/// A series whose slices step off their orientation's normal (a CT's gantry tilt) was read as an
/// upright grid, the anatomy unsheared: a 20-degree tilt put the last of 12 slices 7.5 mm from
/// where its file said (found by hand). kinvis reads upright grids only, so such a series is
/// refused with its tilt, once the slices' offset across the normal exceeds half a pixel.
void checkSlicesAlongTheNormal(const std::string& dir, const std::vector<itk::MetaDataDictionary*>& slices,
                               const itk::Vector<double, 3>& spacing) {
  if (slices.size() < 2) return;
  const std::vector<double> first = tagNumbers(*slices.front(), "0020|0032");
  const std::vector<double> last = tagNumbers(*slices.back(), "0020|0032");
  const std::vector<double> axes = tagNumbers(*slices.front(), "0020|0037");
  if (first.size() != 3 || last.size() != 3 || axes.size() != 6) return;  // GDCM placed them by other means
  const Vec3d row(axes[0], axes[1], axes[2]), column(axes[3], axes[4], axes[5]);
  const Vec3d normal = row.cross(column).normalized();
  const Vec3d step = Vec3d(last[0], last[1], last[2]) - Vec3d(first[0], first[1], first[2]);
  const double along = std::abs(step.dot(normal)), across = (step - step.dot(normal) * normal).norm();
  if (!(across > 0.5 * std::min(spacing[0], spacing[1]))) return;
  ClassicOStream what;
  what.precision(3);
  what << "the slices step " << std::atan2(across, along) * 180 / M_PI
       << " degrees off their orientation's normal (a gantry tilt: the last is " << across
       << " mm across it from the first); kinvis reads upright grids only; expected slices along the normal "
          "(resample the series)";
  throw InputError(dir, "", what.str());
}

/// `choice` says which series was read when the directory holds several (empty otherwise).
ScalarVolume readDicomDirectory(const std::string& dir, std::string& choice) {
  checkDicomDirectory(dir);
  auto names = itk::GDCMSeriesFileNames::New();
  names->SetUseSeriesDetails(true);
  names->SetDirectory(dir);
  const auto& uids = names->GetSeriesUIDs();
  if (uids.empty()) throw InputError(dir, "", "no DICOM series found in the directory");
  // A study's directory often holds several series (a scout of 3 slices beside the scan): the
  // one of most slices is read, and the choice said; GDCM's first (by UID) was read before,
  // without a word, and could be the scout.
  std::vector<std::string> files;
  std::string chosen, others;
  for (const std::string& uid : uids) {
    std::vector<std::string> series = names->GetFileNames(uid);
    if (series.size() > files.size()) {
      if (!chosen.empty()) others += (others.empty() ? "" : ", ") + chosen + " (" + std::to_string(files.size()) + " slices)";
      files = std::move(series), chosen = uid;
    } else {
      others += (others.empty() ? "" : ", ") + uid + " (" + std::to_string(series.size()) + " slices)";
    }
  }
  if (uids.size() > 1)
    choice = (dir + ": " + std::to_string(uids.size()) + " DICOM series; reading " + chosen + " (" +
                 std::to_string(files.size()) + " slices), the one of most slices; the others: " + others +
                 " (a directory of one series reads only that one)");
  if (files.size() < 2) throw InputError(dir, "", "expected a DICOM series of at least 2 slices");
  auto reader = itk::ImageSeriesReader<FloatImage>::New();
  reader->SetImageIO(itk::GDCMImageIO::New());
  reader->SetFileNames(files);
  reader->Update();
  // ITK spaces the slices evenly from the first to the last, and only records (and warns, muted
  // here) a gap between neighbours that differs: a missing slice, or one of another acquisition,
  // would put the slices around it in the wrong place without a word (found by hand). Positions
  // written with a few decimals deviate by far less than 1 % of a spacing.
  double deviation = 0;
  const double sliceSpacing = reader->GetOutput()->GetSpacing()[2];
  if (itk::ExposeMetaData<double>(reader->GetOutput()->GetMetaDataDictionary(), "ITK_non_uniform_sampling_deviation",
                                  deviation) &&
      deviation > 0.01 * sliceSpacing) {
    ClassicOStream what;
    what << "the " << files.size() << " slices are not evenly spaced: a gap between neighbouring slices differs by "
         << deviation << " from the " << sliceSpacing << " the first and last slices give (a missing slice, or slices "
         << "of another acquisition?); expected evenly spaced slices";
    throw InputError(dir, "", what.str());
  }
  checkSlicesAlongTheNormal(dir, *reader->GetMetaDataDictionaryArray(), reader->GetOutput()->GetSpacing());
  ScalarVolume v = fromImage(reader->GetOutput(), dir, "");
  v.oriented = true;  // a DICOM series places every slice in the patient frame
  return v;
}

}  // namespace

std::string imageReaderName(const std::string& path) {
  const ImageFormat* format = imageFormatOf(path);
  return format ? format->make()->GetNameOfClass() : "";
}

std::optional<Vec3i> readImageDims(const std::string& path) {
  registerFactories();
  try {
    const MuteLibraryOutput mute;
    preflightVolumeHeader(path);
    const itk::ImageIOBase::Pointer io = readerFor(path);
    if (!io) return std::nullopt;
    io->SetFileName(path);
    io->ReadImageInformation();
    if (io->GetNumberOfComponents() != 1 || io->GetNumberOfDimensions() != 3) return std::nullopt;
    Vec3i d;
    for (unsigned a = 0; a < 3; ++a) {
      const size_t n = io->GetDimensions(a);
      if (n == 0 || n > size_t(std::numeric_limits<int>::max())) return std::nullopt;
      d[a] = int(n);
    }
    return d;
  } catch (const itk::ExceptionObject&) {
    return std::nullopt;
  }
}

ScalarVolume readImageVolume(const std::string& path) {
  registerFactories();
  std::error_code ec;
  try {
    if (std::filesystem::is_directory(path, ec)) {
      std::string choice;
      ScalarVolume v;
      {
        const MuteLibraryOutput mute;
        v = readDicomDirectory(path, choice);
      }
      if (!choice.empty()) log::warning(choice);  // once the terminal is ours again
      return v;
    }
    const MuteLibraryOutput mute;
    const SampleLayout samples = preflightVolumeHeader(path);
    const itk::ImageIOBase::Pointer io = readerFor(path);
    if (!io)
      throw InputError(path, "", "not a volume format kinvis reads (NRRD, NIfTI, MetaImage, DICOM, VTK legacy; "
                                 "raw files need " + log::spelled("dims") + " and " +
                                 log::spelled("type") + ")");
    io->SetFileName(path);
    io->ReadImageInformation();
    if (io->GetNumberOfComponents() != 1)
      throw InputError(path, "", "expected scalar samples, the file has " +
                                     std::to_string(io->GetNumberOfComponents()) + " components per voxel");
    checkImageInformation(path, *io);
    checkSamples(path, samples, size_t(io->GetImageSizeInBytes()), size_t(io->GetImageSizeInPixels()));
    auto reader = itk::ImageFileReader<FloatImage>::New();
    reader->SetFileName(path);
    reader->SetImageIO(io);
    const size_t voxels = size_t(io->GetImageSizeInPixels());
    ScalarVolume v;
    if (io->CanStreamRead() && voxels > kSlabVoxels) {
      v = readInSlabs(*reader, path, storedTypeName(*io));
    } else {
      reader->Update();
      v = fromImage(reader->GetOutput(), path, storedTypeName(*io));
    }
    v.oriented = hasAnatomicalOrientation(io->GetMetaDataDictionary());
    return v;
  } catch (const itk::ExceptionObject& e) {
    throw InputError(path, "", "cannot read the volume: " + shortMessage(e));
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    // ITK's readers throw standard exceptions too on some malformed headers (a MetaImage file
    // pattern made MetaIO throw std::length_error): still the file's fault, still one line.
    throw InputError(path, "", std::string("cannot read the volume: ") + e.what());
  }
}

void writeImageVolume(const std::string& path, const ScalarVolume& volume, bool compress) {
  registerFactories();
  const std::string l = volume_file::lower(path);
  std::string ext;
  for (const char* e : {".nii.gz", ".nrrd", ".nhdr", ".nii", ".mha", ".mhd", ".vtk"})
    if (volume_file::endsWith(l, e)) {
      ext = e;
      break;
    }
  if (ext.empty()) throw InputError(path, "", "expected a .nrrd .nhdr .nii .nii.gz .mha .mhd or .vtk output name");
  // Detached-data formats write a second file next to the header, so they cannot go through a
  // temporary name; the single-file formats are written atomically.
  const bool detached = ext == ".nhdr" || ext == ".mhd";
  const std::filesystem::path target(path);
  const std::string tmp = detached ? path
                                   : (target.parent_path() / (".tmp-" + target.filename().string())).string();
  try {
    auto writer = itk::ImageFileWriter<FloatImage>::New();
    writer->SetFileName(tmp);
    writer->SetInput(toImage(volume));
    writer->SetUseCompression(compress);
    writer->Update();
  } catch (const itk::ExceptionObject& e) {
    std::error_code ec;
    if (!detached) std::filesystem::remove(tmp, ec);
    throw InputError(path, "", "cannot write the volume: " + shortMessage(e));
  }
  if (!detached) std::filesystem::rename(tmp, path);
}

void writeDicomSeries(const std::string& dir, const ScalarVolume& volume) {
  registerFactories();
  using U16 = itk::Image<uint16_t, 3>;
  using U16Slice = itk::Image<uint16_t, 2>;
  std::filesystem::create_directories(dir);
  const FloatImage::Pointer f = toImage(volume);
  auto image = U16::New();
  image->SetRegions(f->GetLargestPossibleRegion());
  image->CopyInformation(f);
  image->Allocate();
  for (size_t i = 0; i < volume.voxelCount(); ++i)
    image->GetBufferPointer()[i] = uint16_t(std::clamp(std::lround(volume.values[i]), 0l, 65535l));
  auto names = itk::NumericSeriesFileNames::New();
  names->SetStartIndex(0);
  names->SetEndIndex(itk::SizeValueType(volume.dims.z() - 1));
  names->SetIncrementIndex(1);
  names->SetSeriesFormat((std::filesystem::path(dir) / "slice%04d.dcm").string());
  // Per-slice position, orientation and spacing, one study and series (ITK takes the slice
  // geometry from these tags when writing a 3-D image as 2-D slices).
  using Writer = itk::ImageSeriesWriter<U16, U16Slice>;
  std::vector<itk::MetaDataDictionary> dicts(size_t(volume.dims.z()));
  Writer::DictionaryArrayType dictPointers;
  const std::string study = "1.2.826.0.1.3680043.2.1125.7." + std::to_string(volume.voxelCount());
  const std::string series = study + ".2";
  const auto triple = [](const Vec3d& a) {
    ClassicOStream s;
    s.precision(10);
    s << a.x() << '\\' << a.y() << '\\' << a.z();
    return s.str();
  };
  for (int z = 0; z < volume.dims.z(); ++z) {
    auto& d = dicts[size_t(z)];
    itk::EncapsulateMetaData<std::string>(d, "0020|000d", study);
    itk::EncapsulateMetaData<std::string>(d, "0020|000e", series);
    itk::EncapsulateMetaData<std::string>(d, "0008|0018", series + "." + std::to_string(z + 1));
    // CT Image Storage: GDCM ignores the image position of secondary-capture slices.
    itk::EncapsulateMetaData<std::string>(d, "0008|0016", "1.2.840.10008.5.1.4.1.1.2");
    itk::EncapsulateMetaData<std::string>(d, "0008|0060", "CT");
    itk::EncapsulateMetaData<std::string>(d, "0028|0004", "MONOCHROME2");
    itk::EncapsulateMetaData<std::string>(d, "0020|0013", std::to_string(z + 1));
    itk::EncapsulateMetaData<std::string>(d, "0020|0032", triple(volume.worldFromIndex(Vec3d(0, 0, z))));
    itk::EncapsulateMetaData<std::string>(d, "0020|0037",
                                          triple(volume.direction.col(0)) + "\\" + triple(volume.direction.col(1)));
    ClassicOStream spacing;
    spacing.precision(10);
    spacing << volume.spacing.y() << '\\' << volume.spacing.x();
    itk::EncapsulateMetaData<std::string>(d, "0028|0030", spacing.str());
    itk::EncapsulateMetaData<std::string>(d, "0018|0050", std::to_string(volume.spacing.z()));
    dictPointers.push_back(&d);
  }
  auto io = itk::GDCMImageIO::New();
  io->KeepOriginalUIDOn();
  auto writer = Writer::New();
  writer->SetInput(image);
  writer->SetImageIO(io);
  writer->SetFileNames(names->GetFileNames());
  writer->SetMetaDataDictionaryArray(&dictPointers);
  try {
    writer->Update();
  } catch (const itk::ExceptionObject& e) {
    throw InputError(dir, "", "cannot write the DICOM series: " + shortMessage(e));
  }
}

}  // namespace kinvis
