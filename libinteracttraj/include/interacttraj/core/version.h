#pragma once
namespace itraj {
inline constexpr const char* kVersion = "0.1.0";
}  // namespace itraj
