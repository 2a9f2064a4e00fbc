// Unit conversions and physical constants used across the floors.
#pragma once

namespace isim {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;   // rad per degree
constexpr double kRadToDeg = 180.0 / kPi;   // degrees per rad

}  // namespace isim
