// SPDX-License-Identifier: MIT
#pragma once
/// SI inside the code; these constants convert only at the edges (loaders, CLI, reports).
namespace dem::units {
inline constexpr double kMPa = 1e6;
inline constexpr double kGPa = 1e9;
inline constexpr double kMillimetre = 1e-3;
inline constexpr double kPi = 3.14159265358979323846;
}  // namespace dem::units
