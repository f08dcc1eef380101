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
  std::string text;          ///< as written, lower case (number words: the words, e.g. "twenty five")
  std::string lemma;         ///< base form; kNumber: "#"; kPunct: the character
  double number = 0;         ///< kNumber: its value
  bool number_word = false;  ///< kNumber written as words ("three")
  bool plural = false;       ///< a plural noun ("cars", "lanes")
  int ordinal = 0;           ///< "first"/"1st" -> 1, ... "tenth" -> 10; 0 otherwise
  bool used = false;         ///< set by the parser when a rule consumed the token
};

/// The tokens of `text`, in order.
[[nodiscard]] std::vector<Token> tokenize(const std::string& text);

/// Words that carry no meaning the interpreter needs (articles, auxiliaries, prepositions,
/// generic motion verbs such as "drive" or "travel"): never reported as not understood.
[[nodiscard]] bool is_filler(const std::string& lemma);

/// The ego's acronyms (lemmas): "ego", "av", "sut", "vut" (vehicle under test), "sv" (subject vehicle),
/// "hv" (host vehicle).
[[nodiscard]] inline bool is_ego_acronym(const std::string& w) {
  return w == "ego" || w == "av" || w == "sut" || w == "vut" || w == "sv" || w == "hv";
}

/// Vehicle nouns (lemmas): "car", "truck", "bus", "motorcycle", "ambulance", ...
[[nodiscard]] bool is_vehicle_noun(const std::string& lemma);
/// Road users the codes cannot describe (pedestrian, cyclist, ...).
[[nodiscard]] bool is_non_vehicle_noun(const std::string& lemma);
/// Descriptive adjectives kept on a mention for coreference ("red", "big", "police", ...).
[[nodiscard]] bool is_descriptive_adjective(const std::string& lemma);

/// Whether `word` (lower case, 5 letters or more) is an English word of Debian's wamerican or wbritish
/// lists, built into the library: such a word is never corrected.
[[nodiscard]] bool is_english_word(const std::string& word);

/// Misspelt words: every word token of at least 5 letters that no list knows (not a lemma form,
/// filler, noun, adjective or one of `known`, the phrase rules' words) and that is within edit
/// distance 1 (optimal string alignment: an insertion, deletion, substitution or swap of two
/// neighbours; 2 for words of 7 letters or more) of exactly one known word (or of forms of one
/// lemma) with the same first letter, and that is not an English word (is_english_word), is replaced by it. Returns "'vehicel' read as 'vehicle'"
/// per correction, in text order (the interpreter reports them; nothing is corrected silently).
[[nodiscard]] std::vector<std::string> correct_spelling(std::vector<Token>& tokens,
                                                        const std::vector<std::string>& known);

}  // namespace itraj::text::detail
