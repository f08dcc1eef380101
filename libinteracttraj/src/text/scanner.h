// The scanner of the description parser (internal to the text module): tokens -> clauses of
// vehicle mentions and events. rules.cc holds the phrase rules, scanner.cc the scanning itself,
// parser.cc the attachment of events to vehicles.
#pragma once

#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "description.h"
#include "lexicon.h"

namespace itraj::text::detail {

// ---- Events and mentions -----------------------------------------------------------------------

enum class Ev {
  kManeuver,
  kStopVerb,
  kTrend,
  kSpeedClass,
  kSpeed,
  kFinalSpeed,
  kFasterThan,
  kSlowerThan,
  kSameSpeedAs,
  kRel,
  kDistance,
  kClose,
  kFar,
  kLane,
  kHeading,
  kSideFrom,
  kCompass,
  kSignalSide,  ///< "indicates left": the side (+1 left / -1 right) of a turn or lane change left open
  kInteraction,
  kHave,
  kNegate,
  kMoves,
  kReturnLane,
  kAtIntersection,
  kCause,
  kFor,
  kMapIntersection,
  kMapNoIntersection,
  kMapHighway,
  kMapOneWay,
  kMapTwoWay,
  kMapLanes,
  kMapJam,
  kMapStraightRoad,
  kUnsupported,
  kSameAction,
  kEachSide,
  kEgoRed,
  kQueuePos,
  kRampSide,
  kGroupMark,
  kGroupCount,  ///< "- four of them -": the mention before is that many vehicles
  kLaneDrop,    ///< "the left lane ends": merges in the scene come from that side (ival)
  kPassiveBy,   ///< "(we are approached from behind) by (X)": the agent of a passive no rule inverts
};

// kRel event modes: where the vehicle starts (the default) or where it ends up.
enum RelMode { kRelStart = 0, kRelFinal = 1 };
// Event::mode of a kSpeed: the ego's speed named in another vehicle's clause ("twice our speed of 30 km/h").
enum SpeedMode { kSpeedOfEgo = 7 };
// Lane event modes.
enum LaneMode { kLaneOffset, kLaneBesideUnknown, kLaneSame, kLaneOpposite, kLaneAbs, kLaneFromLeft, kLaneWord };
// kMapLanes modes.
enum LanesMode { kLanesPlain, kLanesEach, kLanesSame, kLanesOpposite, kLanesCross, kLanesMulti };

struct Event {
  Ev kind;
  int ival = 0;
  double dval = 0;
  int mode = 0;
  bool wants_object = false;            ///< a mention right after it is its object
  bool object_becomes_subject = false;  ///< "lets X merge": X is the subject of what follows
  bool passive = false;                 ///< "is overtaken by X"
  bool no_agent = false;                ///< a passive without "by X": "we were overtaken", "it got rear-ended"
  bool sudden = false;
  bool merge_behind = false;         ///< a merge "... behind X" (its side stays in mode)
  bool participle = false;           ///< a speed after "doing" / "going" / "travelling": its noun's
  bool to_last_group = false;        ///< applies to (or takes as its object) the last group named ("none of them")
  bool after_noun = false;           ///< its phrase starts right after a vehicle mention ("the bus behind us")
  std::optional<double> distance_m;  ///< a Rel with its distance ("20 m ahead")
  bool close = false, far = false;
  std::string word;  ///< kLaneWord: "leftmost", ...; kUnsupported: the reason
  std::string phrase;
};

// kAll: "everyone" (the ego included); kFormer / kLatter: "the former" / "the latter" (the first and the
// second of the last two vehicles named).
enum class Pron { kNone, kIt, kThey, kEgo, kAll, kFormer, kLatter };

struct Mention {
  int count = 1;
  bool count_given = false;
  bool plural = false;
  bool definite = false;
  bool indefinite = false;
  bool bare_name = false;     ///< a singular noun with no determiner ("POV brakes"): definite, never the ego
  bool other = false;         ///< "another", "the other"
  bool existential = false;   ///< "there is/are ...", "a scene with ..."
  bool total_hint = false;    ///< "... in total", "a scene with N vehicles"
  bool includes_ego = false;  ///< "four cars, including ours": the ego is one of the count
  int ego_in_group = 0;       ///< "ours at the back" +1 (the others ahead), "at the front" -1
  bool none = false;          ///< "no other vehicles": no vehicle at all
  /// "Four cars wait ahead: two in our lane and two in the left lane": a number with its noun left
  /// out that is a part of the group named before (the parts add up to it), not more vehicles.
  bool share = false;
  int share_of = 0;        ///< the count of that group
  bool partitive = false;  ///< "two of which", "three of them": a share named as a part of the group
  /// "the first of them", "the last of them": that member (1, 2, ...; -1 the last) of the last group.
  int member = 0;
  /// "All three are ...": a count of vehicles named before (the ego among them when the count needs it).
  bool group_ref = false;
  /// "One of them is a bus": a mention right after "is" / "are" that names the subject, not another vehicle.
  bool predicate = false;
  /// "(four of them,) plus us at the back": the ego joins the last group, at its back (+1) or front (-1).
  int joins_group = 0;
  std::string noun;
  std::vector<std::string> adjectives;
  int number = 0;
  int ordinal = 0;
  Pron pron = Pron::kNone;
  std::vector<Event> modifiers;  ///< "slow", "oncoming", "parked", ...
  std::string phrase;
};

enum class ItemType { kMention, kEvent, kAnd, kComma };

struct Item {
  ItemType type;
  Mention m;
  Event e;
};

struct Clause {
  std::vector<Item> items;
  /// How it started: 0 text start / sentence, 1 a conjunction ("while", "then"), 2 a relative
  /// pronoun ("which", "that": the subject is the last mention), 3 "lets X ..." (object -> subject).
  int start = 0;
  /// An inverted passive of the ego's ("the ego is approached by X"): the ego stays the subject after it.
  bool ego_passive = false;
  /// The conjunction that opened it ("because", "so", "while", ...; empty for none).
  std::string opener;
};

// ---- Phrase patterns ---------------------------------------------------------------------------

struct Elem {
  std::vector<std::string> alts;  // lemma or text alternatives; "#" = a number
  bool optional = false;
};

struct Match {
  size_t begin = 0, end = 0;  // token range [begin, end)
  std::vector<int> at;        // token index per pattern element, -1 when an optional one is absent
};

class Scanner;
using Handler = std::function<void(Scanner&, const Match&)>;

struct Rule {
  std::vector<Elem> elems;
  Handler fn;
  std::string spec;
};

/// Compiles a phrase pattern: elements separated by spaces, alternatives by '|', a trailing '?'
/// makes an element optional, '#' matches a number, and @det / @side / @dunit / @vunit expand to
/// determiners, left|right, distance and speed units.
[[nodiscard]] std::vector<Elem> compile(const std::string& spec);
/// Longest match of elems[k..] at tokens[i..] (unused tokens only; lemma or text equality);
/// fills at[k..] with token indices (-1 for an absent optional element). Returns the end, or -1.
[[nodiscard]] int match_from(const std::vector<Elem>& elems, size_t k, const std::vector<Token>& toks, size_t i,
                             std::vector<int>& at);
[[nodiscard]] double to_mps(double v, const std::string& unit);
[[nodiscard]] double to_m(double v, const std::string& unit);
/// +1 when the matched tokens say "left", -1 for "right", 0 for neither.
[[nodiscard]] int side_of(const std::vector<Token>& t, const Match& m);
/// "neighbouring", "adjacent", "next", ...: a lane beside ("one in each neighbouring lane").
[[nodiscard]] bool is_neighbour_word(const std::string& w);

// ---- The scanner ---------------------------------------------------------------------------------

/// Scans tokens into clauses. Phrase rule handlers (rules.cc) call emit() / ev().
class Scanner {
 public:
  explicit Scanner(std::vector<Token> toks) : toks_(std::move(toks)) { build_rules(); }

  std::vector<Clause> run() {
    clauses_.emplace_back();
    size_t i = 0;
    while (i < toks_.size()) {
      const Token& t = toks_[i];
      if (t.kind == TokenKind::kPunct) {
        toks_[i].used = true;
        if (t.text == ",") {
          push_item(ItemType::kComma);
        } else {
          // "Three vehicles: us, a bus and a motorbike." A bare count of vehicles before a colon
          // is the scene's count, the ego included.
          // Also after the ego as the speaker ("I need exactly two vehicles: the AV and a truck").
          auto& items = clauses_.back().items;
          size_t mentions = 0;
          Item* count = nullptr;
          for (Item& x : items) {
            if (x.type != ItemType::kMention) continue;
            if (x.m.pron == Pron::kEgo && !x.m.plural && !count) continue;
            ++mentions;
            if (!count) count = &x;
          }
          if (t.text == ":" && mentions == 1 && count->m.count_given && count->m.count >= 2 &&
              (count->m.noun == "vehicle" || count->m.noun == "car")) {
            count->m.total_hint = true;
          }
          new_clause(0);
          after_colon_ = t.text == ":";
          if (t.text != ":") {
            sentence_clause_ = clauses_.size() - 1;
            share_left_ = 0;
          }
        }
        ++i;
        continue;
      }
      if (size_t n = conjunction(i)) {
        i += n;
        continue;
      }
      if (size_t n = lane_drop_reference(i)) {
        i += n;
        continue;
      }
      if (size_t n = mention(i)) {
        i += n;
        traffic_apposition();
        after_colon_ = false;
        i += ego_among_group(i);
        continue;
      }
      if (size_t n = rule(i)) {
        i += n;
        continue;
      }
      ++i;  // filler or not understood; reported later
    }
    return clauses_;
  }

  std::vector<Token>& tokens() { return toks_; }
  /// Every literal word of the phrase rules (for the spelling corrector).
  std::vector<std::string> rule_words() const {
    std::vector<std::string> w;
    for (const Rule& r : rules_) {
      for (const Elem& e : r.elems) w.insert(w.end(), e.alts.begin(), e.alts.end());
    }
    return w;
  }

  // Handlers' interface.
  void emit(Event e) {
    Item it;
    it.type = ItemType::kEvent;
    it.e = std::move(e);
    clauses_.back().items.push_back(std::move(it));
  }
  Event ev(Ev kind, const Match& m) const {
    Event e;
    e.kind = kind;
    e.phrase = phrase(m.begin, m.end);
    return e;
  }
  std::string phrase(size_t b, size_t e) const {
    std::string s;
    for (size_t i = b; i < e && i < toks_.size(); ++i) {
      if (!s.empty()) s += ' ';
      s += toks_[i].text;
    }
    return s;
  }
  const Token& tok(int i) const { return toks_[static_cast<size_t>(i)]; }
  /// The last mention of the current clause, or nullptr.
  Mention* last_mention_item() {
    auto& items = clauses_.back().items;
    for (size_t k = items.size(); k > 0; --k)
      if (items[k - 1].type == ItemType::kMention) return &items[k - 1].m;
    return nullptr;
  }
  bool in_range(size_t i) const { return i < toks_.size(); }
  /// Whether the current clause already has an action of its own (a manoeuvre, an interaction, a
  /// return to a lane): then a lane named after "into" is a place, not the end of a lane change.
  bool clause_has_action() const {
    for (const Item& x : clauses_.back().items) {
      if (x.type != ItemType::kEvent) continue;
      const Ev k = x.e.kind;
      if (k == Ev::kManeuver || k == Ev::kInteraction || k == Ev::kReturnLane || k == Ev::kStopVerb) return true;
    }
    return false;
  }
  /// Whether the current clause has an interaction of that kind.
  bool clause_has_interaction(Interaction kind) const {
    for (const Item& x : clauses_.back().items)
      if (x.type == ItemType::kEvent && x.e.kind == Ev::kInteraction && x.e.ival == static_cast<int>(kind)) return true;
    return false;
  }
  /// Whether the current clause names a vehicle.
  bool clause_has_mention() const {
    for (const Item& x : clauses_.back().items)
      if (x.type == ItemType::kMention) return true;
    return false;
  }
  size_t extra_end = 0;    // a handler may consume tokens past the match (e.g. "to pass")
  int lane_drop_side = 0;  // "the left lane ends": +1 left / -1 right; "the cars in it" are in that lane

 private:
  std::vector<Token> toks_;
  std::vector<Clause> clauses_;
  std::vector<Rule> rules_;
  size_t sentence_clause_ = 0;  ///< the first clause of the current sentence
  size_t mention_end_ = 0;      ///< the token after the last vehicle mention
  int share_left_ = 0;          ///< vehicles of a group still to be shared out by its parts
  bool after_colon_ = false;    ///< no mention yet since the last colon
  int share_group_ = 0;         ///< that group's count

  /// Whether the number word at q (its noun left out, after a comma or a colon) begins parts that
  /// share out the last group of the sentence: the number words that start its parts ("two ...
  /// and two ...") add up to the group's count. Returns that count, or 0.
  int shared_group_count(size_t q) const;
  /// The vehicles of the part that starts with the number word at q ("one on each side": two).
  int shared_part_count(size_t q) const;
  /// The length of a phrase naming the ego that starts at q, or 0: "the ego (car)", "the AV",
  /// "the SUT", "the VUT", "we", "ours", "our (own) car", "my blue hatchback", "the automated test
  /// vehicle", "the self-driving car", "the host (vehicle)", "the vehicle under test". Pronouns
  /// ("we", "us", ...) count only when `pronouns` is set.
  size_t ego_phrase_length(size_t q, bool pronouns) const;

  void push_item(ItemType type) {
    Item it;
    it.type = type;
    clauses_.back().items.push_back(std::move(it));
  }
  void new_clause(int start) {
    if (!clauses_.back().items.empty()) clauses_.emplace_back();
    clauses_.back().start = start;
  }

  /// Clause-joining words ("and", "then", "while", "which", ...). Returns the tokens consumed
  /// (0 = not one).
  size_t conjunction(size_t i);
  /// A vehicle mention ("three red cars", "vehicle 2", "V3", "it", "the ego", "there is a ...").
  /// Returns the tokens consumed (0 = not a mention).
  size_t mention(size_t i);
  /// "Four cars stopped at the lights, the host vehicle among them": after a mention of the ego at
  /// i, "among them" / "included" / "(is) one of them" makes the ego one of the last group with a
  /// count in the sentence (and drops the ego's own mention). Returns the tokens consumed.
  size_t ego_among_group(size_t i);
  /// After a lane drop ("the left lane ends"), "in it" / "in that lane" is the lane that ends: a lane
  /// event for the mention before, not the pronoun "it". Returns the tokens consumed.
  size_t lane_drop_reference(size_t i);
  /// "All the oncoming traffic, three cars, ...": a counted mention right after "traffic" and a comma
  /// is that traffic (it takes the traffic's modifiers, and the traffic is no vehicle of its own).
  void traffic_apposition();
  /// The longest phrase rule matching at i; its handler emits the events. Returns the tokens
  /// consumed (0 = none matched).
  size_t rule(size_t i);

  std::set<std::string> rule_word_set_;
  /// A word no list or phrase rule knows (not a filler, noun, adjective, number or rule word).
  bool unknown_word(const Token& t) {
    if (rule_word_set_.empty()) {
      for (const std::string& w : rule_words()) rule_word_set_.insert(w);
    }
    return t.kind == TokenKind::kWord && !t.used && !is_filler(t.lemma) && !is_vehicle_noun(t.lemma) &&
           !is_non_vehicle_noun(t.lemma) && !is_descriptive_adjective(t.lemma) && t.ordinal == 0 &&
           !rule_word_set_.count(t.lemma) && !rule_word_set_.count(t.text);
  }

  void add(const std::string& spec, Handler fn) { rules_.push_back({compile(spec), std::move(fn), spec}); }

  void build_rules();
};

}  // namespace itraj::text::detail
