// Value ranges of every code field (shared by the parsers and the validator). Internal.
#pragma once

#include <string>
#include <vector>

#include "interacttraj/codes/code_book.h"
#include "interacttraj/codes/codes.h"

namespace itraj::codes::detail {

struct FieldError {
  int dim = 0;          ///< index in the row's array layout
  std::string message;  ///< "dim 3 (speed at sample 0) must be in [0, 8], found 9"
};

[[nodiscard]] std::vector<FieldError> vehicle_range_errors(const VehicleCode& v, const CodeOptions& o,
                                                           bool allow_missing);
[[nodiscard]] std::vector<FieldError> map_range_errors(const MapCode& m, const CodeOptions& o);
[[nodiscard]] std::vector<FieldError> interaction_range_errors(const InteractionCode& c, const CodeOptions& o,
                                                               bool allow_missing);

/// The first error's message, or "" when the row is in range.
[[nodiscard]] std::string vehicle_range_error(const VehicleCode& v, const CodeOptions& o, bool allow_missing);
[[nodiscard]] std::string map_range_error(const MapCode& m, const CodeOptions& o);
[[nodiscard]] std::string interaction_range_error(const InteractionCode& c, const CodeOptions& o, bool allow_missing);

}  // namespace itraj::codes::detail
