#pragma once
// Structure-aware fuzzing of the HDF5 readers (.datx, our .h5 schema).
//
// Byte-level mutations of an HDF5 file mostly exercise libhdf5's own parser (not our code, and
// not instrumented here). So an input that does not start with the HDF5 signature is read as a
// *recipe*: a short byte program that builds a well-formed HDF5 file with the fuzzer's choice of
// datasets (paths, element types, shapes, values) and attributes (names, types, shapes, values),
// drawn mostly from the names the reader looks for. The reader then meets every combination of
// present/missing/mistyped/mis-shaped objects its format allows. An input that starts with the
// signature is written as is (raw HDF5 bytes, e.g. the regression inputs).
//
// Recipe grammar (every read past the end yields 0, so any byte string is a recipe):
//   objects := count (1 + byte % 4) × { path, element kind, shape, values, attributes }
//   root attributes := count (byte % 8) × attribute
//   path := byte → names[byte] if < names.size(), else "/" + text; a path ending in '/' is a
//           group that gets the attributes instead of a dataset
//   attribute := name (byte → attribute_names or text), kind, shape, values
//   kind := byte % 9: f64, f32, i32, u8, fixed string, variable string, Zygo converter compound
//                     (vlen Parameters), converter with array Parameters, link-table compound
//   shape := rank (byte % 4, 0 = scalar), dims (byte % 9 each, so 0 occurs); ≤ 4096 elements

#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_util.hpp"

namespace smoothsim::fuzz {

/// The names a recipe draws from: dataset paths, attribute names and string values.
struct H5Vocabulary {
  std::vector<std::string> paths;
  std::vector<std::string> attribute_names;
  std::vector<std::string> strings;
};

namespace h5_recipe_detail {

/// Reads the recipe bytes; past the end every read is 0.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  double number() {
    // A small table of the values readers care about, or 8 raw bytes.
    static constexpr double kSpecial[] = {0.0, 1.0, -1.0, 1e-3, 2e-5, 0.5, 632.8e-9,
                                          1.7976931348623157e308, -1e300, 1e-320};
    const std::uint8_t b = byte();
    if (b < 200) return kSpecial[b % std::size(kSpecial)] * (b < 100 ? 1.0 : b - 99.0);
    if (b < 230) return std::nan("");
    std::uint64_t bits = 0;
    for (int i = 0; i < 8; ++i) bits = (bits << 8) | byte();
    double v = 0.0;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  std::string text(std::size_t max_length) {
    const std::size_t n = std::min<std::size_t>(byte() % (max_length + 1), size_ - std::min(pos_, size_));
    std::string s(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += n;
    return s;
  }
  std::string pick(const std::vector<std::string>& names, const char* prefix) {
    const std::uint8_t b = byte();
    if (b < names.size() * 2) return names[b % names.size()];  // names are drawn most of the time
    return prefix + text(24);
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

inline hid_t dataspace(Bytes& in, hsize_t* count) {
  const int rank = in.byte() % 4;
  hsize_t dims[3] = {1, 1, 1};
  *count = 1;
  for (int i = 0; i < rank; ++i) {
    dims[i] = in.byte() % 9;
    *count *= dims[i];
  }
  return rank == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(rank, dims, nullptr);
}

/// Writes one dataset (`object` is a location, `name` its path) or attribute (`attribute`).
inline void writeObject(Bytes& in, hid_t location, const std::string& name, bool attribute,
                        const H5Vocabulary& vocabulary) {
  if (!attribute && !name.empty() && name.back() == '/') {  // a group with attributes
    const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    const hid_t g = H5Gcreate2(location, name.substr(0, name.size() - 1).c_str(), lcpl,
                               H5P_DEFAULT, H5P_DEFAULT);
    H5Pclose(lcpl);
    if (g < 0) return;
    const int n_attributes = in.byte() % 8;
    for (int i = 0; i < n_attributes; ++i) {
      writeObject(in, g, in.pick(vocabulary.attribute_names, ""), true, vocabulary);
    }
    H5Gclose(g);
    return;
  }
  hsize_t count = 0;
  const hid_t space = dataspace(in, &count);
  if (space < 0) return;
  const int kind = in.byte() % 9;
  std::vector<std::uint8_t> buffer;
  std::vector<std::string> strings;  // keeps the char* of variable-length strings alive
  std::vector<const char*> pointers;
  std::vector<std::vector<double>> parameters;
  hid_t file_type = -1;
  hid_t memory_type = -1;
  std::vector<hid_t> owned;
  const auto own = [&](hid_t t) { owned.push_back(t); return t; };
  const auto vlen_string = [&] {
    const hid_t t = own(H5Tcopy(H5T_C_S1));
    H5Tset_size(t, H5T_VARIABLE);
    return t;
  };
  switch (kind) {
    case 0: case 1: case 2: case 3: {
      const hid_t file_types[] = {H5T_IEEE_F64LE, H5T_IEEE_F32BE, H5T_STD_I32LE, H5T_STD_U8LE};
      file_type = file_types[kind];
      memory_type = H5T_NATIVE_DOUBLE;
      buffer.resize(count * sizeof(double));
      for (hsize_t i = 0; i < count; ++i) {
        double v = in.number();
        if (kind >= 2 && !(v > -1e9 && v < 1e9)) v = 0.0;  // integer conversion of NaN/inf
        std::memcpy(buffer.data() + i * sizeof(double), &v, sizeof v);
      }
      break;
    }
    case 4: {  // fixed-length strings
      const std::size_t length = 1 + in.byte() % 32;
      file_type = memory_type = own(H5Tcopy(H5T_C_S1));
      H5Tset_size(file_type, length);
      buffer.assign(count * length, 0);
      for (hsize_t i = 0; i < count; ++i) {
        const std::string s = in.pick(vocabulary.strings, "");
        std::memcpy(buffer.data() + i * length, s.data(), std::min(length, s.size()));
      }
      break;
    }
    case 5: {  // variable-length strings
      file_type = memory_type = vlen_string();
      for (hsize_t i = 0; i < count; ++i) strings.push_back(in.pick(vocabulary.strings, ""));
      for (const auto& s : strings) pointers.push_back(s.c_str());
      buffer.resize(count * sizeof(char*));
      if (!buffer.empty()) std::memcpy(buffer.data(), pointers.data(), buffer.size());
      break;
    }
    case 6: case 7: {  // Zygo converter {Category, BaseUnit, Parameters}
      const bool vlen = kind == 6;
      const hsize_t n_parameters = 1 + in.byte() % 4;
      const hid_t str = vlen_string();
      const hid_t parameter_type = own(vlen ? H5Tvlen_create(H5T_NATIVE_DOUBLE)
                                            : H5Tarray_create2(H5T_NATIVE_DOUBLE, 1, &n_parameters));
      const std::size_t parameter_size = vlen ? sizeof(hvl_t) : n_parameters * sizeof(double);
      const std::size_t record = 2 * sizeof(char*) + parameter_size;
      file_type = memory_type = own(H5Tcreate(H5T_COMPOUND, record));
      if (in.byte() % 4 != 0) H5Tinsert(file_type, "Category", 0, str);
      if (in.byte() % 4 != 0) H5Tinsert(file_type, "BaseUnit", sizeof(char*), str);
      if (in.byte() % 4 != 0) H5Tinsert(file_type, "Parameters", 2 * sizeof(char*), parameter_type);
      buffer.assign(count * record, 0);
      for (hsize_t i = 0; i < count; ++i) strings.push_back(in.pick(vocabulary.strings, ""));
      parameters.resize(count);
      for (hsize_t i = 0; i < count; ++i) {
        auto* r = buffer.data() + i * record;
        const char* category = "LateralCat";
        const char* unit = strings[i].c_str();
        std::memcpy(r, &category, sizeof(char*));
        std::memcpy(r + sizeof(char*), &unit, sizeof(char*));
        for (hsize_t k = 0; k < n_parameters; ++k) parameters[i].push_back(in.number());
        if (vlen) {
          const hvl_t v{parameters[i].size(), parameters[i].data()};
          std::memcpy(r + 2 * sizeof(char*), &v, sizeof v);
        } else {
          std::memcpy(r + 2 * sizeof(char*), parameters[i].data(), parameter_size);
        }
      }
      break;
    }
    default: {  // link table {Source, Link, Destination} (the .datx /MetaData)
      const hid_t str = vlen_string();
      file_type = memory_type = own(H5Tcreate(H5T_COMPOUND, 3 * sizeof(char*)));
      const char* members[] = {"Source", "Link", "Destination"};
      for (int m = 0; m < 3; ++m) {
        if (in.byte() % 8 != 0) H5Tinsert(file_type, members[m], m * sizeof(char*), str);
      }
      for (hsize_t i = 0; i < 3 * count; ++i) strings.push_back(in.pick(vocabulary.strings, ""));
      for (const auto& s : strings) pointers.push_back(s.c_str());
      buffer.resize(pointers.size() * sizeof(char*));
      if (!buffer.empty()) std::memcpy(buffer.data(), pointers.data(), buffer.size());
      break;
    }
  }
  if (H5Tget_size(file_type) > 0 && (kind < 6 || H5Tget_nmembers(file_type) > 0)) {
    if (attribute) {
      const hid_t a = H5Acreate2(location, name.c_str(), file_type, space, H5P_DEFAULT,
                                 H5P_DEFAULT);
      if (a >= 0) {
        H5Awrite(a, memory_type, buffer.data());
        H5Aclose(a);
      }
    } else {
      const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
      H5Pset_create_intermediate_group(lcpl, 1);
      const hid_t d = H5Dcreate2(location, name.c_str(), file_type, space, lcpl, H5P_DEFAULT,
                                 H5P_DEFAULT);
      H5Pclose(lcpl);
      if (d >= 0) {
        H5Dwrite(d, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data());
        const int n_attributes = in.byte() % 8;
        for (int i = 0; i < n_attributes; ++i) {
          writeObject(in, d, in.pick(vocabulary.attribute_names, ""), true, vocabulary);
        }
        H5Dclose(d);
      }
    }
  }
  for (auto it = owned.rbegin(); it != owned.rend(); ++it) H5Tclose(*it);
  H5Sclose(space);
}

}  // namespace h5_recipe_detail

/// Writes the input as an HDF5 file (raw when it starts with the HDF5 signature, else built from
/// the recipe) and returns its path.
inline std::filesystem::path writeH5Input(const std::uint8_t* data, std::size_t size,
                                          const std::string& file_name,
                                          const H5Vocabulary& vocabulary) {
  static constexpr std::uint8_t kSignature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  const auto path = writeInputFile(data, size, file_name);
  if (size >= 8 && std::memcmp(data, kSignature, 8) == 0) return path;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // failed calls of a recipe are expected
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0) contractViolation("cannot create the scratch HDF5 file " + path.string());
  h5_recipe_detail::Bytes in(data, size);
  const int n_objects = 1 + in.byte() % 4;
  for (int i = 0; i < n_objects; ++i) {
    const std::string name = in.pick(vocabulary.paths, "/");
    h5_recipe_detail::writeObject(in, file, name, false, vocabulary);
  }
  const hid_t root = H5Gopen2(file, "/", H5P_DEFAULT);
  const int n_root_attributes = in.byte() % 8;
  for (int i = 0; i < n_root_attributes; ++i) {
    h5_recipe_detail::writeObject(in, root, in.pick(vocabulary.attribute_names, ""), true,
                                  vocabulary);
  }
  H5Gclose(root);
  H5Fclose(file);
  return path;
}

}  // namespace smoothsim::fuzz
