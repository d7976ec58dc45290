// Our HDF5 schema (see surface_io.hpp), plus the shared HDF5 helpers of h5_util.hpp.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

#include "metrology/io/atomic_file.hpp"
#include "metrology/io/binary_reader.hpp"
#include "metrology/io/h5_util.hpp"
#include "metrology/io/surface_io.hpp"

namespace smoothsim::metrology::io {
namespace detail {

H5Handle openH5ReadOnly(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) fail(path, "cannot open: no such regular file");
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    fail(path, "not an HDF5 file (no HDF5 signature; truncated or another format)");
  }
  H5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.valid()) fail(path, "cannot open as HDF5 (truncated or corrupt file)");
  return file;
}

bool h5PathExists(hid_t file, const std::string& name) {
  if (name.empty() || name[0] != '/') return false;
  std::size_t pos = 1;
  while (pos <= name.size()) {
    const std::size_t slash = std::min(name.find('/', pos), name.size());
    const std::string prefix = name.substr(0, slash);
    if (prefix.size() > 1 && H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    pos = slash + 1;
  }
  return true;
}

namespace {
std::optional<std::string> readString(hid_t attr) {
  H5Handle type(H5Aget_type(attr), H5Tclose);
  if (!type.valid() || H5Tget_class(type.get()) != H5T_STRING) return std::nullopt;
  H5Handle space(H5Aget_space(attr), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n < 1) return std::nullopt;
  if (H5Tis_variable_str(type.get()) > 0) {
    std::vector<char*> values(static_cast<std::size_t>(n), nullptr);
    H5Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.get(), H5T_VARIABLE);
    H5Tset_cset(mem.get(), H5Tget_cset(type.get()));  // HDF5 does not convert between csets
    if (H5Aread(attr, mem.get(), values.data()) < 0) return std::nullopt;
    std::string result = values[0] != nullptr ? values[0] : "";
    H5Dvlen_reclaim(mem.get(), space.get(), H5P_DEFAULT, values.data());
    return result;
  }
  const std::size_t size = H5Tget_size(type.get());
  std::vector<char> buffer(size * static_cast<std::size_t>(n) + 1, '\0');
  H5Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mem.get(), size);
  H5Tset_cset(mem.get(), H5Tget_cset(type.get()));
  if (H5Aread(attr, mem.get(), buffer.data()) < 0) return std::nullopt;
  return std::string(buffer.data(), strnlen(buffer.data(), size));
}
}  // namespace

std::optional<std::string> readStringAttribute(hid_t object, const char* name) {
  if (H5Aexists(object, name) <= 0) return std::nullopt;
  H5Handle attr(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
  if (!attr.valid()) return std::nullopt;
  return readString(attr.get());
}

std::optional<double> readDoubleAttribute(hid_t object, const char* name) {
  if (H5Aexists(object, name) <= 0) return std::nullopt;
  H5Handle attr(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
  H5Handle type(H5Aget_type(attr.get()), H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_FLOAT && cls != H5T_INTEGER) return std::nullopt;
  H5Handle space(H5Aget_space(attr.get()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n < 1 || n > (1 << 20)) return std::nullopt;
  std::vector<double> values(static_cast<std::size_t>(n));
  if (H5Aread(attr.get(), H5T_NATIVE_DOUBLE, values.data()) < 0) return std::nullopt;
  return values[0];
}

void writeDoubleAttribute(hid_t object, const char* name, double value,
                          const std::filesystem::path& path) {
  H5Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  H5Handle attr(H5Acreate2(object, name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                H5Aclose);
  if (!attr.valid() || H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &value) < 0) {
    fail(path, fmt::format("cannot write attribute {}", name));
  }
}

void writeStringAttribute(hid_t object, const char* name, const std::string& value,
                          const std::filesystem::path& path) {
  H5Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  H5Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  H5Handle attr(H5Acreate2(object, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                H5Aclose);
  const char* text = value.c_str();
  if (!attr.valid() || H5Awrite(attr.get(), type.get(), &text) < 0) {
    fail(path, fmt::format("cannot write attribute {}", name));
  }
}

std::vector<double> readDataset2d(hid_t file, const std::string& name,
                                  const std::filesystem::path& path, hsize_t* rows,
                                  hsize_t* cols) {
  if (!h5PathExists(file, name)) fail(path, fmt::format("dataset {} is missing", name));
  H5Handle dset(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dset.valid()) fail(path, fmt::format("{} is not a dataset", name));
  H5Handle type(H5Dget_type(dset.get()), H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_FLOAT && cls != H5T_INTEGER) {
    fail(path, fmt::format("dataset {} is not numeric", name));
  }
  H5Handle space(H5Dget_space(dset.get()), H5Sclose);
  if (H5Sget_simple_extent_ndims(space.get()) != 2) {
    fail(path, fmt::format("dataset {} is not 2-D", name));
  }
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  if (dims[0] < 1 || dims[1] < 1 || dims[0] > (1U << 20) || dims[1] > (1U << 20) ||
      dims[0] * dims[1] > (1ULL << 28)) {  // at most 2^28 pixels (2 GiB of doubles)
    fail(path, fmt::format("dataset {} has unsupported shape {} × {}", name, dims[0], dims[1]));
  }
  // The shape is a header field: check it against the bytes the file stores before allocating
  // (a few-kB file may declare 2^28 unwritten pixels, read as fill values). 1100 bounds the
  // deflate ratio (at most 1032:1).
  hsize_t file_bytes = 0;
  H5Fget_filesize(file, &file_bytes);
  const hsize_t stored = H5Dget_storage_size(dset.get());
  const hsize_t declared = dims[0] * dims[1] * H5Tget_size(type.get());
  if (stored == 0 || stored > file_bytes || declared > 1100 * stored) {
    fail(path, fmt::format("dataset {} declares {} × {} values ({} bytes) but the file stores {} "
                           "bytes of it (unwritten or truncated data)", name, dims[0], dims[1],
                           declared, stored));
  }
  std::vector<double> values(static_cast<std::size_t>(dims[0] * dims[1]));
  if (H5Dread(dset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    fail(path, fmt::format("cannot read dataset {} (truncated or corrupt file)", name));
  }
  *rows = dims[0];
  *cols = dims[1];
  return values;
}

}  // namespace detail

using detail::fail;
using detail::H5Handle;

void writeSurfaceH5(const Surface& surface, const std::filesystem::path& path,
                    const Provenance& provenance) {
  if (surface.nx() < 1 || surface.ny() < 1 || surface.valid.rows() != surface.ny() ||
      surface.valid.cols() != surface.nx()) {
    throw std::invalid_argument(fmt::format(
        "writeSurfaceH5({}): surface must be non-empty with a mask of its shape (heights {}×{}, "
        "mask {}×{})", path.string(), surface.ny(), surface.nx(), surface.valid.rows(),
        surface.valid.cols()));
  }
  // Written to a temporary and renamed (io::AtomicFile): every handle below closes at the end
  // of the lambda, before the rename; errors still name the final path.
  smoothsim::io::writeAtomically(path, [&](const std::filesystem::path& tmp) {
    const detail::H5Quiet quiet;
    H5Handle file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    if (!file.valid()) fail(path, "cannot create the HDF5 file");

    const hsize_t dims[2] = {static_cast<hsize_t>(surface.ny()),
                             static_cast<hsize_t>(surface.nx())};
    H5Handle space(H5Screate_simple(2, dims, nullptr), H5Sclose);
    {
      H5Handle dset(H5Dcreate2(file.get(), "/height_m", H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                               H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
      if (!dset.valid() || H5Dwrite(dset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                                    surface.height_m.data()) < 0) {
        fail(path, "cannot write /height_m");
      }
    }
    {
      std::vector<std::uint8_t> valid(static_cast<std::size_t>(surface.nx() * surface.ny()));
      for (Eigen::Index iy = 0, k = 0; iy < surface.ny(); ++iy) {
        for (Eigen::Index ix = 0; ix < surface.nx(); ++ix) {
          valid[k++] = surface.valid(iy, ix) ? 1 : 0;
        }
      }
      H5Handle dset(H5Dcreate2(file.get(), "/valid", H5T_STD_U8LE, space.get(), H5P_DEFAULT,
                               H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
      if (!dset.valid() || H5Dwrite(dset.get(), H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                                    valid.data()) < 0) {
        fail(path, "cannot write /valid");
      }
    }
    H5Handle root(H5Gopen2(file.get(), "/", H5P_DEFAULT), H5Gclose);
    detail::writeDoubleAttribute(root.get(), "dx_m", surface.dx_m, path);
    detail::writeDoubleAttribute(root.get(), "dy_m", surface.dy_m, path);
    detail::writeDoubleAttribute(root.get(), "x0_m", surface.x0_m, path);
    detail::writeDoubleAttribute(root.get(), "y0_m", surface.y0_m, path);
    detail::writeStringAttribute(root.get(), "units", "m", path);
    H5Handle group(H5Gcreate2(file.get(), "/provenance", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                   H5Gclose);
    if (!group.valid()) fail(path, "cannot create /provenance");
    detail::writeStringAttribute(group.get(), "source", provenance.source, path);
    detail::writeStringAttribute(group.get(), "git_revision", provenance.git_revision, path);
    detail::writeStringAttribute(group.get(), "date", provenance.date, path);
  });
}

Surface readSurfaceH5(const std::filesystem::path& path, Provenance* provenance) {
  const detail::H5Quiet quiet;
  const H5Handle file = detail::openH5ReadOnly(path);
  hsize_t ny = 0, nx = 0, vny = 0, vnx = 0;
  const std::vector<double> heights = detail::readDataset2d(file.get(), "/height_m", path, &ny, &nx);
  const std::vector<double> valid = detail::readDataset2d(file.get(), "/valid", path, &vny, &vnx);
  if (vny != ny || vnx != nx) {
    fail(path, fmt::format("/valid is {} × {} but /height_m is {} × {}", vny, vnx, ny, nx));
  }
  H5Handle root(H5Gopen2(file.get(), "/", H5P_DEFAULT), H5Gclose);
  const auto units = detail::readStringAttribute(root.get(), "units");
  if (units && *units != "m") fail(path, fmt::format("unsupported units '{}' (expected 'm')", *units));
  Surface s;
  const auto attribute = [&](const char* name) {
    const auto value = detail::readDoubleAttribute(root.get(), name);
    if (!value || !std::isfinite(*value)) {
      fail(path, fmt::format("attribute {} is missing or not a finite number", name));
    }
    return *value;
  };
  s.dx_m = attribute("dx_m");
  s.dy_m = attribute("dy_m");
  s.x0_m = attribute("x0_m");
  s.y0_m = attribute("y0_m");
  if (s.dx_m <= 0.0 || s.dy_m <= 0.0) {
    fail(path, fmt::format("dx_m {} and dy_m {} must be > 0", s.dx_m, s.dy_m));
  }
  const auto rows = static_cast<Eigen::Index>(ny);
  const auto cols = static_cast<Eigen::Index>(nx);
  s.height_m = Eigen::Map<const Grid>(heights.data(), rows, cols);
  s.valid.resize(rows, cols);
  for (Eigen::Index iy = 0, k = 0; iy < rows; ++iy) {
    for (Eigen::Index ix = 0; ix < cols; ++ix, ++k) {
      s.valid(iy, ix) = valid[static_cast<std::size_t>(k)] != 0.0;
      if (!s.valid(iy, ix)) {
        s.height_m(iy, ix) = 0.0;  // Surface invariant; another writer may store anything (NaN)
      } else if (!std::isfinite(s.height_m(iy, ix))) {
        fail(path, fmt::format("/height_m is not finite at valid pixel (row {}, column {})", iy, ix));
      }
    }
  }
  if (provenance != nullptr) {
    *provenance = {};
    if (detail::h5PathExists(file.get(), "/provenance")) {
      H5Handle group(H5Gopen2(file.get(), "/provenance", H5P_DEFAULT), H5Gclose);
      provenance->source = detail::readStringAttribute(group.get(), "source").value_or("");
      provenance->git_revision =
          detail::readStringAttribute(group.get(), "git_revision").value_or("");
      provenance->date = detail::readStringAttribute(group.get(), "date").value_or("");
    }
  }
  return s;
}

}  // namespace smoothsim::metrology::io
