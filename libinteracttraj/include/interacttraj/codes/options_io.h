// CodeOptions by name: one table of every field, read by every format that stores the code book
// (the training config's `codes:` section, the map library's index.json, the resolved config a
// run directory keeps). A field added to CodeOptions is added here once; tests/codes checks that
// the table has as many entries as the struct has fields.
//
// Text forms (what code_option_value writes and set_code_option reads):
//   double  the shortest of "%.15g", "%.16g", "%.17g" that reads back to the same bits, always
//           with a '.' (15 is "15.0", 1e-8 is "1.0e-08", pi/6 is "0.5235987755982988"), so that
//           YAML 1.1 readers see a float; finite values only
//   int     decimal ("6", "-1"); no fraction, no exponent
//   bool    true | false (reads also yes/no/on/off; each lower, Capitalised or UPPER case)
// Units are those of the field's name (metres, m/s, seconds, radians; code_book.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "interacttraj/codes/code_book.h"

namespace itraj::codes {

enum class CodeOptionType : int8_t { kDouble, kInt, kBool };

/// One field of CodeOptions. Exactly one of the three member pointers is set (the one `type`
/// names).
struct CodeOptionField {
  const char* name;  ///< the C++ field name, also its key in every file format
  CodeOptionType type;
  bool map_code;  ///< read by Psi's map code (the map library's index stores these)
  double CodeOptions::*double_member;
  int CodeOptions::*int_member;
  bool CodeOptions::*bool_member;
};

/// Every CodeOptions field, in the struct's order.
[[nodiscard]] const std::vector<CodeOptionField>& code_option_fields();
/// The field called `name`, or nullptr when there is none.
[[nodiscard]] const CodeOptionField* find_code_option(const std::string& name);
/// Every field name, in the struct's order.
[[nodiscard]] std::vector<std::string> code_option_names();
/// "a number", "an integer", "a boolean (true/false)": what an error message says was expected.
[[nodiscard]] const char* expected_text(CodeOptionType type);

/// The field's value as text (see the header comment). Throws on an unknown name (listing the
/// known ones).
[[nodiscard]] std::string code_option_value(const CodeOptions& options, const std::string& name);

/// Sets one field from text. Throws itraj::Error on an unknown name ("<where>: unknown code
/// option 'x'; the code options are: ...") or text of the wrong type ("<where>: <name>: expected
/// a number, found 'fast'"). Does not validate() the result (a caller setting several fields
/// validates once at the end).
void set_code_option(CodeOptions* options, const std::string& name, const std::string& text, const std::string& where);
/// As set_code_option for a known field; returns false (and leaves the field alone) when the
/// text is not of the field's type.
[[nodiscard]] bool try_set_code_option(CodeOptions* options, const CodeOptionField& field, const std::string& text);

/// True when every field of the table is equal (doubles compared with ==).
[[nodiscard]] bool same_code_options(const CodeOptions& a, const CodeOptions& b);
/// The names of the fields that differ, in table order (empty when none): for messages such as
/// "the checkpoint's code book differs from the config's in: num_regions, speed_gap_mps".
[[nodiscard]] std::vector<std::string> differing_code_options(const CodeOptions& a, const CodeOptions& b);

// ---- The scalar text forms (shared with the training config, which reads every section so) ----

/// Strict: the whole text must be the value (no blanks around it). Doubles must be finite.
[[nodiscard]] bool parse_double_text(const std::string& text, double* out);
[[nodiscard]] bool parse_int_text(const std::string& text, int* out);
[[nodiscard]] bool parse_bool_text(const std::string& text, bool* out);
/// The shortest text that reads back (strtod) to exactly `value`, with a '.' (header comment).
[[nodiscard]] std::string double_text(double value);

}  // namespace itraj::codes
