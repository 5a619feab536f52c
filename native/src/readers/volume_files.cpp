#include "ridges/readers/volume_files.hpp"

#include <nifti/nifti1_io.h>
#include <teem/nrrd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>

#include "memory_guard.hpp"
#include "ridges/error.hpp"

namespace ridges {

namespace {

void require_file(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(path + ": no such file");
}

// Columns of A are the world vectors of one voxel step along each axis.
void set_axes(VolumeData& v, const double A[3][3], Vec3 origin) {
  Vec3 scale;
  split_rotation_scale(A, v.world_from_grid.R, scale);
  v.grid.spacing = scale;
  // The origin goes into the rigid motion, not into the knots: knots near 1e6 would leave the
  // B-spline evaluation a few digits (world = R x + origin, x from 0 in the grid's own frame).
  v.grid.origin = {0, 0, 0};
  v.world_from_grid.t = origin;
}

}  // namespace

// A voxel size that is missing (NaN), zero or negative becomes 1, and the user is told.
static double usable_spacing(double spacing, int axis, VolumeData& v) {
  if (std::isfinite(spacing) && spacing > 0) return spacing;
  static const char* const axes[] = {"x", "y", "z"};
  v.notices.push_back(std::string("the voxel size along ") + axes[axis] + " is " +
                      (std::isnan(spacing) ? "not given" : std::to_string(spacing)) + ": using 1");
  return 1.0;
}

// Every reader refuses NaN and inf samples: a field with them has no usable surface near them,
// and `convert` would pass them on to a VDB.
static VolumeData finite_values(VolumeData v, const std::string& path) {
  for (std::size_t i = 0; i < v.grid.values.size(); ++i)
    if (!std::isfinite(v.grid.values[i]))
      throw Error(path + ": sample " + std::to_string(i) + " is " +
                  (std::isnan(v.grid.values[i]) ? "NaN" : "infinite") +
                  "; every sample must be a finite number");
  return v;
}

// Every sample costs about this much on its way to a field (the file's copy, the grid's double,
// the coefficients): what the memory check up front counts.
constexpr double kBytesPerSample = 24;

static void check_volume_memory(const std::string& path, double samples) {
  check_memory(kBytesPerSample * samples, path,
               "the volume has " + count_text(samples) + " samples: crop or downsample it");
}

// teem's error text, trimmed.
static std::string nrrd_error() {
  char* err = biffGetDone(NRRD);
  std::string message = err ? err : "unknown error";
  free(err);
  while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
  return message;
}

VolumeData read_nrrd(const std::string& path) {
  require_file(path);
  {
    // The header alone first: sizes are checked against memory before any data is read.
    std::unique_ptr<Nrrd, Nrrd* (*)(Nrrd*)> header(nrrdNew(), nrrdNuke);
    std::unique_ptr<NrrdIoState, NrrdIoState* (*)(NrrdIoState*)> io(nrrdIoStateNew(),
                                                                    nrrdIoStateNix);
    io->skipData = AIR_TRUE;
    if (nrrdLoad(header.get(), path.c_str(), io.get()))
      throw Error(path + ": cannot read NRRD (" + nrrd_error() + ")");
    double samples = 1;
    for (unsigned a = 0; a < header->dim; ++a) samples *= static_cast<double>(header->axis[a].size);
    check_volume_memory(path, samples);
  }
  std::unique_ptr<Nrrd, Nrrd* (*)(Nrrd*)> nrrd(nrrdNew(), nrrdNuke);
  if (nrrdLoad(nrrd.get(), path.c_str(), nullptr))
    throw Error(path + ": cannot read NRRD (" + nrrd_error() + ")");
  Nrrd* n = nrrd.get();
  // A leading axis of size 1 (a "channel") is allowed.
  int first = 0;
  if (n->dim == 4 && n->axis[0].size == 1) first = 1;
  if (n->dim - first != 3)
    throw Error(path + ": a volume needs 3 axes, this NRRD has " + std::to_string(n->dim));
  if (n->type == nrrdTypeBlock || n->type == nrrdTypeUnknown)
    throw Error(path + ": unsupported NRRD voxel type");
  VolumeData v;
  double A[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  Vec3 origin{0, 0, 0};
  for (int a = 0; a < 3; ++a) {
    const NrrdAxisInfo& ax = n->axis[first + a];
    v.grid.size[a] = static_cast<int>(ax.size);
    if (n->spaceDim == 3 && std::isfinite(ax.spaceDirection[0])) {
      for (int r = 0; r < 3; ++r) A[r][a] = ax.spaceDirection[r];
    } else {
      const double s = usable_spacing(ax.spacing, a, v);
      for (int r = 0; r < 3; ++r) A[r][a] = r == a ? s : 0.0;
    }
  }
  if (n->spaceDim == 3 && std::isfinite(n->spaceOrigin[0]))
    origin = {n->spaceOrigin[0], n->spaceOrigin[1], n->spaceOrigin[2]};
  set_axes(v, A, origin);
  const std::size_t count =
      static_cast<std::size_t>(v.grid.size[0]) * v.grid.size[1] * v.grid.size[2];
  v.grid.values.resize(count);
  for (std::size_t i = 0; i < count; ++i) v.grid.values[i] = nrrdDLookup[n->type](n->data, i);
  return finite_values(std::move(v), path);
}

// The bytes of image data a NIfTI file holds after its header (at most `needed` are counted): the
// file's size for a plain file; a compressed one is decompressed to count them.
static std::uint64_t nifti_data_bytes(const nifti_image& hdr, std::uint64_t needed) {
  const auto offset = static_cast<std::uint64_t>(std::max(0, hdr.iname_offset));
  if (!nifti_is_gzfile(hdr.iname)) {
    const std::uint64_t size = std::filesystem::file_size(hdr.iname);
    return size > offset ? size - offset : 0;
  }
  znzFile fp = znzopen(hdr.iname, "rb", 1);
  if (znz_isnull(fp)) return 0;
  std::uint64_t got = 0;
  if (znzseek(fp, static_cast<znz_off_t>(offset), SEEK_SET) >= 0) {
    std::vector<char> buffer(1 << 20);
    while (got < needed) {
      const std::size_t n = znzread(buffer.data(), 1, buffer.size(), fp);
      if (n == 0) break;
      got += n;
    }
  }
  znzclose(fp);
  return got;
}

// nifticlib reads a truncated image with the missing samples set to 0 and only a warning: the
// header is read first, for the memory check and to count the data's bytes.
static void require_complete_nifti(const std::string& path) {
  std::unique_ptr<nifti_image, void (*)(nifti_image*)> hdr(nifti_image_read(path.c_str(), 0),
                                                           nifti_image_free);
  if (!hdr || !hdr->iname) throw Error(path + ": cannot read NIfTI header");
  check_volume_memory(path, static_cast<double>(hdr->nvox));
  const std::uint64_t needed =
      static_cast<std::uint64_t>(hdr->nvox) * static_cast<std::uint64_t>(hdr->nbyper);
  const std::uint64_t got = nifti_data_bytes(*hdr, needed);
  if (got < needed)
    throw Error(path + ": the NIfTI data is truncated (" + std::to_string(got) + " of " +
                std::to_string(needed) + " bytes)");
}

VolumeData read_nifti(const std::string& path) {
  require_file(path);
  require_complete_nifti(path);
  std::unique_ptr<nifti_image, void (*)(nifti_image*)> img(nifti_image_read(path.c_str(), 1),
                                                           nifti_image_free);
  if (!img || !img->data) throw Error(path + ": cannot read NIfTI image");
  const nifti_image* im = img.get();
  if (im->ndim < 3 || (im->ndim > 3 && im->nt > 1))
    throw Error(path + ": a volume needs 3 dimensions (this image has " + std::to_string(im->ndim) +
                ")");
  VolumeData v;
  v.grid.size = {im->nx, im->ny, im->nz};
  // The voxel-to-world affine: sform if set, else qform, else the voxel sizes.
  const mat44& m = im->sform_code > 0 ? im->sto_xyz : im->qto_xyz;
  double A[3][3];
  Vec3 origin;
  if (im->sform_code > 0 || im->qform_code > 0) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) A[r][c] = m.m[r][c];
      origin[r] = m.m[r][3];
    }
  } else {
    const double d[3] = {usable_spacing(im->dx, 0, v), usable_spacing(im->dy, 1, v),
                         usable_spacing(im->dz, 2, v)};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) A[r][c] = r == c ? d[r] : 0.0;
    origin = {0, 0, 0};
  }
  set_axes(v, A, origin);
  const std::size_t count = static_cast<std::size_t>(im->nx) * im->ny * im->nz;
  v.grid.values.resize(count);
  const double slope = im->scl_slope != 0 && std::isfinite(im->scl_slope) ? im->scl_slope : 1.0;
  const double inter = std::isfinite(im->scl_inter) ? im->scl_inter : 0.0;
  const void* data = im->data;
  for (std::size_t i = 0; i < count; ++i) {
    double x;
    switch (im->datatype) {
      case DT_UINT8:
        x = static_cast<const std::uint8_t*>(data)[i];
        break;
      case DT_INT8:
        x = static_cast<const std::int8_t*>(data)[i];
        break;
      case DT_INT16:
        x = static_cast<const std::int16_t*>(data)[i];
        break;
      case DT_UINT16:
        x = static_cast<const std::uint16_t*>(data)[i];
        break;
      case DT_INT32:
        x = static_cast<const std::int32_t*>(data)[i];
        break;
      case DT_UINT32:
        x = static_cast<const std::uint32_t*>(data)[i];
        break;
      case DT_FLOAT32:
        x = static_cast<const float*>(data)[i];
        break;
      case DT_FLOAT64:
        x = static_cast<const double*>(data)[i];
        break;
      default:
        throw Error(path + ": unsupported NIfTI data type " + std::to_string(im->datatype));
    }
    v.grid.values[i] = slope * x + inter;
  }
  return finite_values(std::move(v), path);
}

VolumeData read_raw(const std::string& path, const RawSpec& spec) {
  require_file(path);
  static const std::pair<const char*, int> types[] = {{"int8", 1},    {"uint8", 1},  {"int16", 2},
                                                      {"uint16", 2},  {"int32", 4},  {"uint32", 4},
                                                      {"float32", 4}, {"float64", 8}};
  int bytes = 0, kind = -1;  // kind: index into types, resolved once for the whole volume
  for (int i = 0; i < 8; ++i)
    if (spec.type == types[i].first) {
      bytes = types[i].second;
      kind = i;
    }
  if (!bytes)
    throw Error(
        "raw volume: --raw-type must be one of int8 uint8 int16 uint16 int32 uint32 "
        "float32 float64 (got '" +
        spec.type + "')");
  for (int a = 0; a < 3; ++a)
    if (spec.size[a] <= 0) throw Error("raw volume: give its size with --raw-size NX NY NZ");
  // Checked products: a size whose product wraps around would pass the size check below.
  std::uint64_t count = 1, needed = 0;
  for (int a = 0; a < 3; ++a)
    if (__builtin_mul_overflow(count, static_cast<std::uint64_t>(spec.size[a]), &count))
      throw Error("raw volume: --raw-size is too large");
  if (__builtin_mul_overflow(count, static_cast<std::uint64_t>(bytes), &needed))
    throw Error("raw volume: --raw-size is too large");
  const std::uintmax_t file_size = std::filesystem::file_size(path);
  if (file_size != needed)
    throw Error(path + ": " + std::to_string(file_size) + " bytes, but " +
                std::to_string(spec.size[0]) + "x" + std::to_string(spec.size[1]) + "x" +
                std::to_string(spec.size[2]) + " " + spec.type + " needs " +
                std::to_string(needed));
  check_volume_memory(path, static_cast<double>(count));
  VolumeData v;
  v.grid.size = spec.size;
  v.grid.spacing = spec.spacing;
  v.world_from_grid.t = spec.origin;  // as set_axes: the origin stays out of the knots
  v.grid.values.resize(count);
  const bool swap = spec.big_endian;  // this machine is little-endian
  std::ifstream in(path, std::ios::binary);
  // Read and decoded in chunks, so that the file's bytes are not held beside the values.
  constexpr std::size_t kChunk = std::size_t{1} << 20;  // samples
  std::vector<unsigned char> raw(std::min<std::size_t>(count, kChunk) * bytes);
  auto decode = [&](auto sample) {
    using T = decltype(sample);
    for (std::size_t first = 0; first < count; first += kChunk) {
      const std::size_t n = std::min(kChunk, count - first);
      if (!in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(n * bytes)))
        throw Error(path + ": read error");
      for (std::size_t i = 0; i < n; ++i) {
        unsigned char b[sizeof(T)];
        std::memcpy(b, &raw[i * sizeof(T)], sizeof(T));
        if (swap) std::reverse(b, b + sizeof(T));
        T y;
        std::memcpy(&y, b, sizeof(T));
        v.grid.values[first + i] = static_cast<double>(y);
      }
    }
  };
  switch (kind) {
    case 0:
      decode(std::int8_t{});
      break;
    case 1:
      decode(std::uint8_t{});
      break;
    case 2:
      decode(std::int16_t{});
      break;
    case 3:
      decode(std::uint16_t{});
      break;
    case 4:
      decode(std::int32_t{});
      break;
    case 5:
      decode(std::uint32_t{});
      break;
    case 6:
      decode(float{});
      break;
    default:
      decode(double{});
      break;
  }
  return finite_values(std::move(v), path);
}

}  // namespace ridges
