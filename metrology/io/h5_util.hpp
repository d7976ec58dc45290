#pragma once
// RAII handles and small helpers over the HDF5 C API (internal to metrology/io).

#include <hdf5.h>

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace smoothsim::metrology::io::detail {

/// Owns one HDF5 identifier and closes it with the matching H5*close.
class H5Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  H5Handle() = default;
  H5Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;
  H5Handle(H5Handle&& other) noexcept
      : id_(std::exchange(other.id_, H5I_INVALID_HID)), closer_(other.closer_) {}
  H5Handle& operator=(H5Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
      closer_ = other.closer_;
    }
    return *this;
  }
  ~H5Handle() { reset(); }
  void reset() {
    if (id_ >= 0 && closer_ != nullptr) closer_(id_);
    id_ = H5I_INVALID_HID;
  }
  [[nodiscard]] hid_t get() const { return id_; }
  [[nodiscard]] bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

/// Silences HDF5's automatic error-stack printing for its lifetime (our errors are one line).
class H5Quiet {
 public:
  H5Quiet() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  H5Quiet(const H5Quiet&) = delete;
  H5Quiet& operator=(const H5Quiet&) = delete;
  ~H5Quiet() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

/// Opens an existing HDF5 file read-only; throws "<path>: not an HDF5 file ..." on failure.
H5Handle openH5ReadOnly(const std::filesystem::path& path);

/// True if `name` (an absolute path) names a link that exists, checking every path component.
bool h5PathExists(hid_t file, const std::string& name);

/// Reads a dataset or attribute of any string type (fixed or variable length) as std::string.
std::optional<std::string> readStringAttribute(hid_t object, const char* name);
/// Reads the first element of a numeric attribute converted to double.
std::optional<double> readDoubleAttribute(hid_t object, const char* name);

/// Writes a scalar float64 / variable-length UTF-8 string attribute on `object`.
void writeDoubleAttribute(hid_t object, const char* name, double value,
                          const std::filesystem::path& path);
void writeStringAttribute(hid_t object, const char* name, const std::string& value,
                          const std::filesystem::path& path);

/// Reads a 2-D numeric dataset converted to double (row-major). Throws naming `path`.
std::vector<double> readDataset2d(hid_t file, const std::string& name,
                                  const std::filesystem::path& path, hsize_t* rows, hsize_t* cols);

}  // namespace smoothsim::metrology::io::detail
