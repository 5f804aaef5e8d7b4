#pragma once
// A JSON value read as an integer only when it is a whole number inside the type's (or a given)
// range. nlohmann's get<T>() casts whatever number it holds: a fraction, a negative number for an
// unsigned T, or a number past 2^64 (which JSON parsing keeps as a double) converts with
// undefined behaviour. Readers of user files use this instead and name the field in their error.
#include <cstdint>
#include <limits>
#include <optional>
#include <type_traits>

#include <nlohmann/json.hpp>

namespace pagc {

// nlohmann keeps non-negative whole numbers as number_unsigned, negative ones as number_integer
// and everything else (fractions, exponents, magnitudes past 64 bits) as number_float.
template <typename T>
std::optional<T> json_integer(const nlohmann::json& v, T lo = std::numeric_limits<T>::min(),
                              T hi = std::numeric_limits<T>::max()) {
  static_assert(std::is_integral_v<T> && !std::is_same_v<T, bool>, "json_integer reads integer types");
  // Both ends compared as the wider of int64 / uint64 would overflow for one of them, so compare
  // each kind of number in its own type: the JSON value's sign picks which.
  if (v.is_number_unsigned()) {
    const uint64_t u = v.get<uint64_t>();
    if constexpr (std::is_signed_v<T>) {
      if (hi < 0 || u > static_cast<uint64_t>(hi)) return std::nullopt;
    } else {
      if (u > static_cast<uint64_t>(hi)) return std::nullopt;
    }
    const T t = static_cast<T>(u);
    return t < lo ? std::nullopt : std::optional<T>(t);
  }
  if constexpr (std::is_signed_v<T>) {
    if (v.is_number_integer()) {  // negative
      const int64_t s = v.get<int64_t>();
      if (s < static_cast<int64_t>(lo) || s > static_cast<int64_t>(hi)) return std::nullopt;
      return static_cast<T>(s);
    }
  }
  return std::nullopt;
}

}  // namespace pagc
