#pragma once
// SHA-256 (FIPS 180-4) of a byte string, for the provenance of model files. Kept in io: hashing is
// file bookkeeping, not physics.

#include <string>
#include <string_view>

namespace smoothsim::calibration::io {

/// Lower-case hex digest (64 characters) of `bytes`.
std::string sha256Hex(std::string_view bytes);

}  // namespace smoothsim::calibration::io
