// The interpreter's tokenizer and word lists (internal to the text module).
//
// tokenize() lower-cases the text, splits words at spaces, hyphens and punctuation, reads
// numbers (digits, decimals, number words "three", "twenty five"), normalises speed units
// ("km/h" -> "kmh", "m/s" -> "mps") and gives every word a lemma (base form: "overtook" ->
// "overtake", "cars" -> "car" with plural = true), so that the parser's phrase patterns are
// written once per base form.
#pragma once

#include <string>
#include <vector>

namespace itraj::text::detail {

enum class TokenKind { kWord, kNumber, kPunct };

struct Token {
  TokenKind kind = TokenKind::kWord;
  std::string text;     ///< as written, lower case (number words: the words, e.g. "twenty five")
  std::string lemma;    ///< base form; kNumber: "#"; kPunct: the character
  double number = 0;    ///< kNumber: its value
  bool number_word = false;  ///< kNumber written as words ("three")
  bool plural = false;  ///< a plural noun ("cars", "lanes")
  int ordinal = 0;      ///< "first"/"1st" -> 1, ... "tenth" -> 10; 0 otherwise
  bool used = false;    ///< set by the parser when a rule consumed the token
};

/// The tokens of `text`, in order.
[[nodiscard]] std::vector<Token> tokenize(const std::string& text);

/// Words that carry no meaning the interpreter needs (articles, auxiliaries, prepositions,
/// generic motion verbs such as "drive" or "travel"): never reported as not understood.
[[nodiscard]] bool is_filler(const std::string& lemma);

/// Vehicle nouns (lemmas): "car", "truck", "bus", "motorcycle", "ambulance", ...
[[nodiscard]] bool is_vehicle_noun(const std::string& lemma);
/// Road users the codes cannot describe (pedestrian, cyclist, ...).
[[nodiscard]] bool is_non_vehicle_noun(const std::string& lemma);
/// Descriptive adjectives kept on a mention for coreference ("red", "big", "police", ...).
[[nodiscard]] bool is_descriptive_adjective(const std::string& lemma);

}  // namespace itraj::text::detail
