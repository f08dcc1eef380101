// The description parser: tokens -> clauses of mentions and events -> entities, interactions and
// the road (description.h). Three passes:
//   1. scan: at each token try a vehicle mention ("three red cars", "vehicle 2", "it", "the ego"),
//      then the phrase rules (longest match wins); mark what was used;
//   2. tidy each clause: join a distance with its relation ("20 m" + "ahead"), an overtake with
//      its side ("on the left"), a distance with the intersection it belongs to;
//   3. attach: the first mention of a clause is its subject, a mention right after an event that
//      wants an object is that event's object, and every event is applied to its subject (or to
//      the mention it directly follows, for placements), resolving coreference on the way.
// Unused content words are reported in Description::not_understood.
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>

#include "description.h"
#include "interacttraj/core/error.h"
#include "interacttraj/geometry/vec2.h"
#include "lexicon.h"

namespace itraj::text::detail {

const char* to_string(Rel r) {
  switch (r) {
    case Rel::kNone: return "unplaced";
    case Rel::kAhead: return "ahead";
    case Rel::kBehind: return "behind";
    case Rel::kLeft: return "left";
    case Rel::kRight: return "right";
    case Rel::kFrontLeft: return "front left";
    case Rel::kFrontRight: return "front right";
    case Rel::kBackLeft: return "back left";
    case Rel::kBackRight: return "back right";
    case Rel::kBeside: return "beside";
  }
  return "?";
}

const char* to_string(Maneuver m) {
  switch (m) {
    case Maneuver::kUnknown: return "unknown";
    case Maneuver::kStationary: return "stationary";
    case Maneuver::kStraight: return "straight";
    case Maneuver::kTurnLeft: return "left turn";
    case Maneuver::kTurnRight: return "right turn";
    case Maneuver::kTurnAny: return "turn";
    case Maneuver::kChangeLeft: return "lane change to the left";
    case Maneuver::kChangeRight: return "lane change to the right";
    case Maneuver::kChangeAny: return "lane change";
  }
  return "?";
}

const char* to_string(Interaction k) {
  switch (k) {
    case Interaction::kOvertake: return "overtake";
    case Interaction::kFollow: return "follow";
    case Interaction::kMerge: return "merge";
    case Interaction::kCutIn: return "cut in";
    case Interaction::kYield: return "yield";
    case Interaction::kRearEnd: return "rear-end";
    case Interaction::kCross: return "cross";
  }
  return "?";
}

namespace {

using geometry::kPi;

// ---- Events and mentions -----------------------------------------------------------------------

enum class Ev {
  kManeuver, kStopVerb, kTrend, kSpeedClass, kSpeed, kFinalSpeed, kFasterThan, kSlowerThan, kSameSpeedAs,
  kRel, kDistance, kClose, kFar, kLane, kHeading, kSideFrom, kCompass, kInteraction, kHave, kNegate,
  kMoves, kReturnLane, kAtIntersection, kCause, kFor,
  kMapIntersection, kMapNoIntersection, kMapHighway, kMapOneWay, kMapTwoWay, kMapLanes, kMapJam,
  kMapStraightRoad, kUnsupported,
};

// Lane event modes.
enum LaneMode { kLaneOffset, kLaneBesideUnknown, kLaneSame, kLaneOpposite, kLaneAbs, kLaneFromLeft, kLaneWord };
// kMapLanes modes.
enum LanesMode { kLanesPlain, kLanesEach, kLanesSame, kLanesOpposite, kLanesCross, kLanesMulti };

struct Event {
  Ev kind;
  int ival = 0;
  double dval = 0;
  int mode = 0;
  bool wants_object = false;        ///< a mention right after it is its object
  bool object_becomes_subject = false;  ///< "lets X merge": X is the subject of what follows
  bool passive = false;             ///< "is overtaken by X"
  bool sudden = false;
  std::optional<double> distance_m; ///< a Rel with its distance ("20 m ahead")
  bool close = false, far = false;
  std::string word;                 ///< kLaneWord: "leftmost", ...; kUnsupported: the reason
  std::string phrase;
};

enum class Pron { kNone, kIt, kThey, kEgo };

struct Mention {
  int count = 1;
  bool count_given = false;
  bool plural = false;
  bool definite = false;
  bool indefinite = false;
  bool other = false;       ///< "another", "the other"
  bool existential = false; ///< "there is/are ...", "a scene with ..."
  bool total_hint = false;  ///< "... in total", "a scene with N vehicles"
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
};

// ---- Phrase patterns ---------------------------------------------------------------------------

struct Elem {
  std::vector<std::string> alts;  // lemma or text alternatives; "#" = a number
  bool optional = false;
};

std::vector<Elem> compile(const std::string& spec) {
  static const std::map<std::string, std::string> kMacros = {
      {"@det", "the|a|an|its|their|his|her|our|my|this|that|your"},
      {"@side", "left|right"},
      {"@dunit", "m|meter|foot|ft|yard|km|kilometer"},
      {"@vunit", "mps|kmh|kph|mph"},
  };
  std::vector<Elem> out;
  size_t i = 0;
  while (i < spec.size()) {
    while (i < spec.size() && spec[i] == ' ') ++i;
    if (i >= spec.size()) break;
    size_t j = spec.find(' ', i);
    if (j == std::string::npos) j = spec.size();
    std::string w = spec.substr(i, j - i);
    Elem e;
    if (w.back() == '?') {
      e.optional = true;
      w.pop_back();
    }
    size_t a = 0;
    while (a <= w.size()) {
      size_t b = w.find('|', a);
      if (b == std::string::npos) b = w.size();
      std::string alt = w.substr(a, b - a);
      auto it = kMacros.find(alt);
      if (it != kMacros.end()) {
        const std::string& m = it->second;
        size_t c = 0;
        while (c <= m.size()) {
          size_t d = m.find('|', c);
          if (d == std::string::npos) d = m.size();
          e.alts.push_back(m.substr(c, d - c));
          c = d + 1;
        }
      } else {
        e.alts.push_back(alt);
      }
      a = b + 1;
    }
    out.push_back(e);
    i = j;
  }
  return out;
}

bool elem_matches(const Elem& e, const Token& t) {
  if (t.kind == TokenKind::kPunct) return false;
  for (const auto& a : e.alts) {
    if (a == "#" ? t.kind == TokenKind::kNumber : (a == t.lemma || a == t.text)) return true;
  }
  return false;
}

// Longest match of elems[k..] at tokens[i..]; fills at[k..] (token index or -1). Returns the end.
int match_from(const std::vector<Elem>& elems, size_t k, const std::vector<Token>& toks, size_t i,
               std::vector<int>& at) {
  if (k == elems.size()) return static_cast<int>(i);
  int best = -1;
  std::vector<int> best_at;
  if (i < toks.size() && !toks[i].used && elem_matches(elems[k], toks[i])) {
    std::vector<int> a = at;
    a[k] = static_cast<int>(i);
    const int end = match_from(elems, k + 1, toks, i + 1, a);
    if (end > best) {
      best = end;
      best_at = a;
    }
  }
  if (elems[k].optional) {
    std::vector<int> a = at;
    a[k] = -1;
    const int end = match_from(elems, k + 1, toks, i, a);
    if (end > best) {
      best = end;
      best_at = a;
    }
  }
  if (best >= 0) at = best_at;
  return best;
}

struct Match {
  size_t begin = 0, end = 0;   // token range [begin, end)
  std::vector<int> at;         // token index per pattern element, -1 when an optional one is absent
};

class Scanner;
using Handler = std::function<void(Scanner&, const Match&)>;

struct Rule {
  std::vector<Elem> elems;
  Handler fn;
  std::string spec;
};

// ---- The scanner ---------------------------------------------------------------------------------

double to_mps(double v, const std::string& unit) {
  if (unit == "kmh" || unit == "kph" || unit == "kilometer") return v / 3.6;
  if (unit == "mph" || unit == "mile") return v * 0.44704;
  return v;
}

double to_m(double v, const std::string& unit) {
  if (unit == "foot" || unit == "ft") return v * 0.3048;
  if (unit == "yard") return v * 0.9144;
  if (unit == "km" || unit == "kilometer") return v * 1000.0;
  return v;
}

int side_of(const std::vector<Token>& t, const Match& m) {
  for (size_t i = m.begin; i < m.end; ++i) {
    if (t[i].lemma == "left") return +1;
    if (t[i].lemma == "right") return -1;
  }
  return 0;
}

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
          new_clause(0);
        }
        ++i;
        continue;
      }
      if (size_t n = conjunction(i)) {
        i += n;
        continue;
      }
      if (size_t n = mention(i)) {
        i += n;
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
  bool in_range(size_t i) const { return i < toks_.size(); }
  /// Marks token i used and returns true when its lemma/text is one of `words`.
  bool take(size_t i, std::initializer_list<const char*> words) {
    if (i >= toks_.size() || toks_[i].used) return false;
    for (const char* w : words) {
      if (toks_[i].lemma == w || toks_[i].text == w) {
        toks_[i].used = true;
        return true;
      }
    }
    return false;
  }
  size_t extra_end = 0;  // a handler may consume tokens past the match (e.g. "to pass")

 private:
  std::vector<Token> toks_;
  std::vector<Clause> clauses_;
  std::vector<Rule> rules_;

  void push_item(ItemType type) {
    Item it;
    it.type = type;
    clauses_.back().items.push_back(std::move(it));
  }
  void new_clause(int start) {
    if (!clauses_.back().items.empty()) clauses_.emplace_back();
    clauses_.back().start = start;
  }

  // Clause-joining words. Returns the tokens consumed (0 = not one).
  size_t conjunction(size_t i) {
    const Token& t = toks_[i];
    if (t.kind != TokenKind::kWord) return 0;
    const std::string& w = t.lemma;
    if (w == "and") {
      toks_[i].used = true;
      if (i + 1 < toks_.size() && toks_[i + 1].lemma == "then") {
        toks_[i + 1].used = true;
        new_clause(1);
        return 2;
      }
      push_item(ItemType::kAnd);
      return 1;
    }
    static const std::set<std::string> kHard = {"then", "while", "as", "when", "after", "before", "because",
                                                "but", "so", "until", "whereas", "although", "though",
                                                "meanwhile", "once", "whilst", "since", "whereupon"};
    if (kHard.count(w)) {
      // "as fast as", "the same speed as": handled by the rules (they run first for these).
      if (w == "as" && i > 0 && (toks_[i - 1].lemma == "speed" || toks_[i - 1].lemma == "fast")) return 0;
      // "before the intersection": a placement, not a clause.
      if (w == "before" && i + 1 < toks_.size() &&
          (toks_[i + 1].lemma == "the" || toks_[i + 1].lemma == "an" || toks_[i + 1].lemma == "a")) {
        toks_[i].used = true;
        return 1;
      }
      toks_[i].used = true;
      new_clause(1);
      return 1;
    }
    if ((w == "which" || w == "who" || w == "that") && i > 0 && !clauses_.back().items.empty() &&
        clauses_.back().items.back().type == ItemType::kMention) {
      toks_[i].used = true;
      new_clause(2);
      return 1;
    }
    return 0;
  }

  // ---- Mentions ----

  size_t mention(size_t i) {
    Mention m;
    const size_t start = i;
    auto word = [&](size_t k) -> const Token* { return k < toks_.size() && !toks_[k].used ? &toks_[k] : nullptr; };
    auto finish = [&](size_t end) {
      for (size_t k = start; k < end; ++k) toks_[k].used = true;
      m.phrase = phrase(start, end);
      Item it;
      it.type = ItemType::kMention;
      it.m = std::move(m);
      clauses_.back().items.push_back(std::move(it));
      return end - start;
    };
    const Token* t = word(i);
    if (!t || t->kind == TokenKind::kPunct) return 0;
    const std::string& w = t->lemma;

    // Existential / scene counts: "there is", "a scene with".
    if (w == "there" && word(i + 1) && word(i + 1)->lemma == "be") {
      toks_[i].used = toks_[i + 1].used = true;
      const size_t n = mention(i + 2);
      if (n && !clauses_.back().items.empty()) clauses_.back().items.back().m.existential = true;
      return n ? n + 2 : 2;
    }
    // Ego phrases.
    auto ego = [&](size_t end) {
      m.pron = Pron::kEgo;
      return finish(end);
    };
    if (w == "ego" || w == "av") {
      size_t e = i + 1;
      if (word(e) && (word(e)->lemma == "car" || word(e)->lemma == "vehicle")) ++e;
      return ego(e);
    }
    if ((w == "the" || w == "our" || w == "my") && word(i + 1)) {
      const std::string& n1 = word(i + 1)->lemma;
      if (n1 == "ego" || n1 == "av") {
        size_t e = i + 2;
        if (word(e) && (word(e)->lemma == "car" || word(e)->lemma == "vehicle")) ++e;
        return ego(e);
      }
      if ((w == "our" || w == "my") && (n1 == "car" || n1 == "vehicle")) return ego(i + 2);
      if (n1 == "self" && word(i + 2) && word(i + 2)->lemma == "driving" && word(i + 3) &&
          (word(i + 3)->lemma == "car" || word(i + 3)->lemma == "vehicle")) {
        return ego(i + 4);
      }
      if ((n1 == "autonomous" || n1 == "host" || n1 == "subject") && word(i + 2) &&
          (word(i + 2)->lemma == "car" || word(i + 2)->lemma == "vehicle")) {
        return ego(i + 3);
      }
    }
    if (w == "we" || w == "us" || w == "i" || w == "me") return ego(i + 1);
    if (w == "it" && !(word(i + 1) && word(i + 1)->lemma == "'s")) {
      m.pron = Pron::kIt;
      return finish(i + 1);
    }
    if (w == "they" || w == "them") {
      m.pron = Pron::kThey;
      m.plural = true;
      return finish(i + 1);
    }
    // "V2", "v3".
    if (w.size() >= 2 && w[0] == 'v' && std::all_of(w.begin() + 1, w.end(), ::isdigit)) {
      m.number = std::atoi(w.c_str() + 1);
      m.noun = "vehicle";
      m.definite = true;
      return finish(i + 1);
    }

    // Noun phrase: [det] [quantity] [adjectives] noun [number].
    size_t k = i;
    if (word(k) && (word(k)->lemma == "the" || word(k)->lemma == "this" || word(k)->lemma == "these" ||
                    word(k)->lemma == "those" || word(k)->lemma == "both")) {
      m.definite = true;
      if (word(k)->lemma == "both") {
        m.count = 2;
        m.plural = true;
        m.count_given = true;
      }
      ++k;
    } else if (word(k) && (word(k)->lemma == "a" || word(k)->lemma == "an")) {
      m.indefinite = true;
      ++k;
    } else if (word(k) && word(k)->lemma == "another") {
      m.indefinite = true;
      m.other = true;
      ++k;
    }
    // Quantities.
    auto quantity = [&](int n, size_t len, bool note) {
      m.count = n;
      m.count_given = true;
      m.plural = n > 1;
      if (note) m.modifiers.push_back([&] {
        Event e;
        e.kind = Ev::kUnsupported;
        e.word = "count";
        e.ival = n;
        e.phrase = phrase(k, k + len);
        return e;
      }());
      k += len;
    };
    if (word(k) && word(k)->kind == TokenKind::kNumber && word(k)->text != "one" &&
        !(word(k + 1) && (word(k + 1)->lemma == "m" || word(k + 1)->lemma == "meter"))) {
      quantity(static_cast<int>(word(k)->number), 1, false);
      if (m.indefinite) m.indefinite = false;  // "a 3 ..." is odd; keep the number
    } else if (word(k) && word(k)->text == "one" && word(k + 1) && is_vehicle_noun(word(k + 1)->lemma)) {
      quantity(1, 1, false);
    } else if (word(k) && word(k)->lemma == "couple" && word(k + 1) && word(k + 1)->lemma == "of") {
      quantity(2, 2, false);
    } else if (word(k) && word(k)->lemma == "pair" && word(k + 1) && word(k + 1)->lemma == "of") {
      quantity(2, 2, false);
    } else if (word(k) && (word(k)->lemma == "few" || word(k)->lemma == "several" || word(k)->lemma == "multiple")) {
      quantity(3, 1, true);
    } else if (word(k) && (word(k)->lemma == "many" || word(k)->lemma == "numerous")) {
      quantity(5, 1, true);
    } else if (word(k) && word(k)->lemma == "lot" && word(k + 1) && word(k + 1)->lemma == "of") {
      quantity(5, 2, true);
    } else if (word(k) && (word(k)->lemma == "group" || word(k)->lemma == "line" || word(k)->lemma == "queue" ||
                           word(k)->lemma == "row" || word(k)->lemma == "column" || word(k)->lemma == "platoon" ||
                           word(k)->lemma == "convoy" || word(k)->lemma == "stream" || word(k)->lemma == "string") &&
               word(k + 1) && word(k + 1)->lemma == "of") {
      const bool queue = word(k)->lemma != "group";
      quantity(4, 2, true);
      if (queue) {
        Event e;
        e.kind = Ev::kUnsupported;
        e.word = "queue";
        m.modifiers.push_back(e);
      }
    }
    if (word(k) && word(k)->lemma == "other") {
      m.other = true;
      ++k;
    }
    if (word(k) && word(k)->kind == TokenKind::kNumber && !m.count_given && word(k)->text != "one") {
      quantity(static_cast<int>(word(k)->number), 1, false);  // "the other two cars"
    }
    if (word(k) && word(k)->ordinal > 0 && word(k + 1) && word(k + 1)->lemma != "lane") {
      m.ordinal = word(k)->ordinal;
      ++k;
    }
    // Adjectives: descriptive (kept for coreference) and meaningful ones (events).
    while (word(k)) {
      const Token& a = *word(k);
      const std::string& l = a.lemma;
      Event e;
      bool semantic = true;
      if (l == "slow" && a.text != "slows" && a.text != "slowed" && a.text != "slowing") {
        e.kind = Ev::kSpeedClass;
        e.ival = static_cast<int>(SpeedClass::kSlow);
      } else if (l == "fast" || a.text == "speeding") {
        e.kind = Ev::kSpeedClass;
        e.ival = static_cast<int>(SpeedClass::kFast);
      } else if (a.text == "parked" || a.text == "stopped" || l == "stationary" || a.text == "waiting" ||
                 l == "idle" || a.text == "standing" || a.text == "broken") {
        if (a.text == "broken") {
          if (!(word(k + 1) && word(k + 1)->lemma == "down")) break;
          toks_[k + 1].used = true;
          ++k;
        }
        e.kind = Ev::kManeuver;
        e.ival = static_cast<int>(Maneuver::kStationary);
      } else if (l == "oncoming" || a.text == "opposing") {
        e.kind = Ev::kHeading;
        e.ival = static_cast<int>(Heading::kOpposite);
      } else if (a.text == "crossing" && word(k + 1) && is_vehicle_noun(word(k + 1)->lemma)) {
        e.kind = Ev::kHeading;
        e.ival = static_cast<int>(Heading::kCrossing);
      } else if (a.text == "leading" || a.text == "lead" || (l == "front" && word(k + 1) && is_vehicle_noun(word(k + 1)->lemma))) {
        e.kind = Ev::kRel;
        e.ival = static_cast<int>(Rel::kAhead);
      } else if (a.text == "following" || a.text == "trailing" || (l == "rear" && word(k + 1) && is_vehicle_noun(word(k + 1)->lemma))) {
        e.kind = Ev::kRel;
        e.ival = static_cast<int>(Rel::kBehind);
      } else if (a.text == "merging") {
        e.kind = Ev::kInteraction;
        e.ival = static_cast<int>(Interaction::kMerge);
      } else if (a.text == "turning" && word(k + 1) && is_vehicle_noun(word(k + 1)->lemma)) {
        e.kind = Ev::kManeuver;
        e.ival = static_cast<int>(Maneuver::kTurnAny);
      } else if (is_descriptive_adjective(l)) {
        semantic = false;
      } else {
        break;
      }
      if (semantic) {
        e.phrase = a.text;
        m.modifiers.push_back(e);
      } else {
        m.adjectives.push_back(l);
      }
      ++k;
    }
    const Token* n = word(k);
    if (!n) return 0;
    std::string noun;
    if (is_vehicle_noun(n->lemma)) {
      noun = n->lemma;
      if (noun == "agent" || noun == "actor" || noun == "participant") noun = "vehicle";
      // "police car", "fire truck": the second noun is the head.
      if (word(k + 1) && is_vehicle_noun(word(k + 1)->lemma) && word(k + 1)->lemma != "agent") {
        m.adjectives.push_back(noun);
        ++k;
        noun = word(k)->lemma;
        n = word(k);
      }
    } else if (n->text == "one" && (m.definite || m.other || !m.adjectives.empty()) && k > start) {
      noun = "one";  // "the other one", "the red one"
    } else if (is_non_vehicle_noun(n->lemma)) {
      // Not a vehicle: reported, never a row of the codes.
      for (size_t q = start; q <= k; ++q) toks_[q].used = true;
      Event e;
      e.kind = Ev::kUnsupported;
      e.word = "non-vehicle";
      e.phrase = phrase(start, k + 1);
      emit(e);
      return k + 1 - start;
    } else {
      return 0;  // not a noun phrase
    }
    if (n->plural) m.plural = true;
    if (m.plural && !m.count_given) {
      if (m.definite) {
        m.count = 0;  // "the cars": whatever group it refers to
      } else {
        m.count = 2;  // bare plural: "cars are parked ..."
        m.modifiers.push_back([&] {
          Event e;
          e.kind = Ev::kUnsupported;
          e.word = "bare-plural";
          e.phrase = n->text;
          return e;
        }());
      }
    }
    m.noun = noun;
    ++k;
    // "vehicle 2", "car number 3".
    if (word(k) && word(k)->lemma == "number" && word(k + 1) && word(k + 1)->kind == TokenKind::kNumber) ++k;
    if (word(k) && word(k)->kind == TokenKind::kNumber && !word(k)->number_word && !m.count_given &&
        !(word(k + 1) && (word(k + 1)->lemma == "m" || word(k + 1)->lemma == "meter" || word(k + 1)->lemma == "foot" ||
                          word(k + 1)->lemma == "mps" || word(k + 1)->lemma == "kmh" || word(k + 1)->lemma == "mph"))) {
      m.number = static_cast<int>(word(k)->number);
      m.definite = true;
      ++k;
    } else if (word(k) && word(k)->kind == TokenKind::kNumber && word(k)->number_word && !m.count_given &&
               word(k)->number <= 32 && (noun == "vehicle" || noun == "car") &&
               !(word(k + 1) && (word(k + 1)->lemma == "m" || word(k + 1)->lemma == "meter"))) {
      m.number = static_cast<int>(word(k)->number);  // "vehicle one"
      m.definite = true;
      ++k;
    }
    // "... in total", "in the scene".
    if (word(k) && word(k)->lemma == "in" && word(k + 1) &&
        (word(k + 1)->lemma == "total" ||
         (word(k + 1)->lemma == "the" && word(k + 2) &&
          (word(k + 2)->lemma == "scene" || word(k + 2)->lemma == "scenario")))) {
      const size_t e = word(k + 1)->lemma == "total" ? k + 2 : k + 3;
      m.total_hint = true;
      k = e;
    } else if (word(k) && (word(k)->lemma == "total" || word(k)->lemma == "altogether")) {
      m.total_hint = true;
      ++k;
    }
    return finish(k);
  }

  // ---- Rules ----

  size_t rule(size_t i) {
    if (toks_[i].used) return 0;
    int best_end = -1;
    const Rule* best = nullptr;
    std::vector<int> best_at;
    for (const Rule& r : rules_) {
      std::vector<int> at(r.elems.size(), -1);
      const int end = match_from(r.elems, 0, toks_, i, at);
      if (end > static_cast<int>(i) && end > best_end) {
        best_end = end;
        best = &r;
        best_at = at;
      }
    }
    if (!best) return 0;
    Match m;
    m.begin = i;
    m.end = static_cast<size_t>(best_end);
    m.at = best_at;
    for (size_t k = m.begin; k < m.end; ++k) toks_[k].used = true;
    extra_end = m.end;
    best->fn(*this, m);
    return extra_end - i;
  }

  void add(const std::string& spec, Handler fn) { rules_.push_back({compile(spec), std::move(fn), spec}); }

  void build_rules();
};

// ---- The phrase rules ----------------------------------------------------------------------------

Event maneuver_event(Scanner& s, const Match& m, Maneuver man) {
  Event e = s.ev(Ev::kManeuver, m);
  e.ival = static_cast<int>(man);
  return e;
}

void Scanner::build_rules() {
  auto& T = toks_;
  auto emit_maneuver = [](Maneuver man) {
    return [man](Scanner& s, const Match& m) { s.emit(maneuver_event(s, m, man)); };
  };
  auto turn = [&T](Scanner& s, const Match& m) {
    const int side = side_of(T, m);
    s.emit(maneuver_event(s, m, side > 0 ? Maneuver::kTurnLeft : side < 0 ? Maneuver::kTurnRight : Maneuver::kTurnAny));
  };
  auto change = [&T](Scanner& s, const Match& m) {
    const int side = side_of(T, m);
    s.emit(maneuver_event(s, m, side > 0 ? Maneuver::kChangeLeft : side < 0 ? Maneuver::kChangeRight : Maneuver::kChangeAny));
  };
  auto rel = [](Rel r, bool wants_object) {
    return [r, wants_object](Scanner& s, const Match& m) {
      Event e = s.ev(Ev::kRel, m);
      e.ival = static_cast<int>(r);
      e.wants_object = wants_object;
      s.emit(e);
    };
  };
  auto rel_side = [&T](Rel left, Rel right, bool wants_object) {
    return [&T, left, right, wants_object](Scanner& s, const Match& m) {
      Event e = s.ev(Ev::kRel, m);
      e.ival = static_cast<int>(side_of(T, m) > 0 ? left : right);
      e.wants_object = wants_object;
      s.emit(e);
    };
  };
  auto close_rel = [](Rel r, bool close) {
    return [r, close](Scanner& s, const Match& m) {
      Event e = s.ev(Ev::kRel, m);
      e.ival = static_cast<int>(r);
      e.close = close;
      e.far = !close;
      e.wants_object = s.in_range(m.end) && s.tokens()[m.end].lemma == "of";
      if (e.wants_object) s.tokens()[m.end].used = true, s.extra_end = m.end + 1;
      s.emit(e);
    };
  };
  auto interaction = [&T](Interaction k, bool wants_object) {
    return [&T, k, wants_object](Scanner& s, const Match& m) {
      Event e = s.ev(Ev::kInteraction, m);
      e.ival = static_cast<int>(k);
      e.wants_object = wants_object;
      // Passive: "is overtaken by X", "followed by X".
      if (s.in_range(m.end) && T[m.end].lemma == "by" && !T[m.end].used) {
        T[m.end].used = true;
        s.extra_end = m.end + 1;
        e.passive = true;
        e.wants_object = true;
      }
      s.emit(e);
    };
  };
  auto lane = [](LaneMode mode, int value = 0) {
    return [mode, value](Scanner& s, const Match& m) {
      Event e = s.ev(Ev::kLane, m);
      e.mode = mode;
      e.ival = value;
      s.emit(e);
    };
  };
  auto trend = [](Trend t) {
    return [t](Scanner& s, const Match& m) {
      Event e = s.ev(Ev::kTrend, m);
      e.ival = static_cast<int>(t);
      s.emit(e);
    };
  };
  auto speed_class = [](SpeedClass c) {
    return [c](Scanner& s, const Match& m) {
      Event e = s.ev(Ev::kSpeedClass, m);
      e.ival = static_cast<int>(c);
      s.emit(e);
    };
  };
  auto map_event = [](Ev k, int ival = 0) {
    return [k, ival](Scanner& s, const Match& m) {
      Event e = s.ev(k, m);
      e.ival = ival;
      s.emit(e);
    };
  };
  auto heading = [](Heading h) {
    return [h](Scanner& s, const Match& m) {
      Event e = s.ev(Ev::kHeading, m);
      e.ival = static_cast<int>(h);
      s.emit(e);
    };
  };
  // Words of suddenness next to a braking phrase.
  auto mark_sudden = [&T](Scanner& s, const Match& m, Event& e) {
    static const std::set<std::string> kSudden = {"suddenly", "sudden", "hard", "sharply", "abruptly", "harshly",
                                                  "heavily", "emergency", "quickly", "urgently", "violently"};
    for (size_t k = m.begin >= 2 ? m.begin - 2 : 0; k < std::min(T.size(), m.end + 2); ++k) {
      if (kSudden.count(T[k].lemma)) {
        e.sudden = true;
        T[k].used = true;
        if (k >= m.end) s.extra_end = std::max(s.extra_end, k + 1);
      }
    }
  };

  // -- Turns --
  add("turn|make|take|do|perform|execute|complete @det? left|right turn", turn);
  add("left|right turn|turning", turn);
  add("turn|turning to? @det? left|right", turn);
  add("take|hang @det? left|right", turn);
  add("turn", turn);
  add("u turn|turning", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kUnsupported, m);
    e.word = "u-turn";
    s.emit(e);
  });
  add("turn around", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kUnsupported, m);
    e.word = "u-turn";
    s.emit(e);
  });

  // -- Lane changes --
  add("change|switch lane to|toward? @det? left|right", change);
  add("change|switch|move|shift|merge|swerve|veer|pull|cut|go|steer|drift|squeeze over? to|into|onto|toward @det? left|right lane", change);
  add("change|switch|move|shift|merge|swerve|veer|pull|cut|go|steer|drift into|to|onto @det? lane to|on @det? left|right", change);
  add("change|switch|move|shift|swerve|veer|drift|steer over? to|toward @det? left|right side?", change);
  add("left|right lane change|changing", change);
  add("change|switch lane", change);
  add("lane change|changing", change);
  add("pull over", [](Scanner& s, const Match& m) {
    s.emit(maneuver_event(s, m, Maneuver::kChangeRight));
    Event e = s.ev(Ev::kTrend, m);
    e.ival = static_cast<int>(Trend::kStopping);
    s.emit(e);
  });
  add("return|go|move|merge|cut|pull|come|get|swerve back? to|into @det? original|own|previous|former|old|initial? lane",
      map_event(Ev::kReturnLane));
  add("return|go|move|merge|cut|pull|come|get back in|into?", map_event(Ev::kReturnLane));
  for (const char* spec : {"return|go|move|merge|cut|pull|come|get back in? in front of",
                           "return|go|move|merge|cut|pull|come|get back in? ahead of"}) {
    add(spec, [](Scanner& s, const Match& m) {
      Event e = s.ev(Ev::kReturnLane, m);
      e.wants_object = true;  // the vehicle it ends in front of (its placement is the overtake's)
      s.emit(e);
    });
  }

  // -- Straight / keep lane --
  add("go|drive|continue|keep|proceed|head|move|travel|cruise|ride|run|carry straight ahead|on?", emit_maneuver(Maneuver::kStraight));
  add("straight ahead|on|through?", emit_maneuver(Maneuver::kStraight));
  add("keep|stay|remain|maintain in? @det? current|own|same|original? lane", emit_maneuver(Maneuver::kStraight));
  add("go|drive|pass|continue|proceed|cross|move|travel|head|cruise straight? through|across|into @det? intersection|junction|crossroad",
      [](Scanner& s, const Match& m) {
        s.emit(maneuver_event(s, m, Maneuver::kStraight));
        s.emit(s.ev(Ev::kAtIntersection, m));
      });

  // -- Stops --
  add("come|bring|slow|brake|decelerate|roll down? to @det? complete|full|gradual|sudden? stop|halt|standstill",
      [mark_sudden](Scanner& s, const Match& m) {
        Event e = s.ev(Ev::kTrend, m);
        e.ival = static_cast<int>(Trend::kStopping);
        mark_sudden(s, m, e);
        if (e.sudden) e.ival = static_cast<int>(Trend::kSuddenBrake);
        s.emit(e);
      });
  add("stop|halt", [mark_sudden](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kStopVerb, m);
    mark_sudden(s, m, e);
    s.emit(e);
  });
  add("be|remain|stay|sit|stand stop|park|stationary|idle|still|motionless|immobile|waiting|standing",
      emit_maneuver(Maneuver::kStationary));
  add("park|stationary|standstill|motionless|idle|immobile", emit_maneuver(Maneuver::kStationary));
  add("stand still", emit_maneuver(Maneuver::kStationary));
  add("at rest", emit_maneuver(Maneuver::kStationary));
  add("not move|moving", emit_maneuver(Maneuver::kStationary));
  add("wait", emit_maneuver(Maneuver::kStationary));
  add("stop and go", trend(Trend::kStopAndGo));

  // -- Speed trends --
  add("slow down?", [&T](Scanner& s, const Match& m) {
    const Token& t = T[m.begin];
    const bool verb = t.text == "slows" || t.text == "slowed" || t.text == "slowing" || m.end - m.begin == 2;
    Event e = s.ev(verb ? Ev::kTrend : Ev::kSpeedClass, m);
    e.ival = verb ? static_cast<int>(Trend::kSlowDown) : static_cast<int>(SpeedClass::kSlow);
    s.emit(e);
  });
  add("decelerate|brake|braking", [mark_sudden](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kTrend, m);
    mark_sudden(s, m, e);
    e.ival = static_cast<int>(e.sudden ? Trend::kSuddenBrake : Trend::kSlowDown);
    s.emit(e);
  });
  add("reduce|lower|drop|decrease @det? speed|velocity", trend(Trend::kSlowDown));
  add("hit|slam|apply on? @det? brake", [mark_sudden](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kTrend, m);
    mark_sudden(s, m, e);
    e.ival = static_cast<int>(e.sudden || s.tok(static_cast<int>(m.begin)).lemma == "slam" ? Trend::kSuddenBrake : Trend::kSlowDown);
    s.emit(e);
  });
  add("emergency|hard|sudden brake|braking|stop", trend(Trend::kSuddenBrake));
  add("speed up", trend(Trend::kSpeedUp));
  add("accelerate|acceleration", trend(Trend::kSpeedUp));
  add("pick up @det? speed|pace", trend(Trend::kSpeedUp));
  add("gain|increase|raise @det? speed|velocity", trend(Trend::kSpeedUp));
  add("at? @det? constant|steady|stable|uniform|consistent|fixed|same|unchanged speed|velocity|pace", trend(Trend::kConstant));
  add("maintain|keep|hold @det? speed|velocity|pace", trend(Trend::kConstant));
  add("cruise", trend(Trend::kConstant));
  add("at? @det? same speed|velocity|pace as", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kSameSpeedAs, m);
    e.wants_object = true;
    s.emit(e);
  });
  add("crawl|creep|inch", speed_class(SpeedClass::kSlow));
  add("at? @det? low|slow|reduced speed", speed_class(SpeedClass::kSlow));
  add("fast|rapidly|speeding|speedily", speed_class(SpeedClass::kFast));
  add("at? @det? high|great|full speed", speed_class(SpeedClass::kFast));
  add("faster|quicker than?", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kFasterThan, m);
    e.wants_object = true;
    s.emit(e);
  });
  add("slower than?", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kSlowerThan, m);
    e.wants_object = true;
    s.emit(e);
  });
  // Numeric speeds.
  add("# @vunit", [&T](Scanner& s, const Match& m) {
    const bool to = m.begin > 0 && (T[m.begin - 1].lemma == "to" || T[m.begin - 1].lemma == "until");
    Event e = s.ev(to ? Ev::kFinalSpeed : Ev::kSpeed, m);
    e.dval = to_mps(T[m.begin].number, T[m.begin + 1].lemma);
    s.emit(e);
  });
  add("# meter|kilometer|km|mile per|an|a second|hour", [&T](Scanner& s, const Match& m) {
    const bool to = m.begin > 0 && (T[m.begin - 1].lemma == "to" || T[m.begin - 1].lemma == "until");
    Event e = s.ev(to ? Ev::kFinalSpeed : Ev::kSpeed, m);
    const std::string u = T[m.begin + 1].lemma;
    e.dval = u == "meter" ? T[m.begin].number : to_mps(T[m.begin].number, u == "mile" ? "mph" : "kmh");
    s.emit(e);
  });
  add("from # @vunit? to # @vunit", [&T](Scanner& s, const Match& m) {
    const std::string unit = T[m.end - 1].lemma;
    Event a = s.ev(Ev::kSpeed, m);
    a.dval = to_mps(T[static_cast<size_t>(m.at[1])].number, unit);
    Event b = s.ev(Ev::kFinalSpeed, m);
    b.dval = to_mps(T[static_cast<size_t>(m.at[4])].number, unit);
    s.emit(a);
    s.emit(b);
  });

  // -- Placement --
  add("to|on|in? @det? front left|right", rel_side(Rel::kFrontLeft, Rel::kFrontRight, false));
  add("to|on|in? @det? left|right front", rel_side(Rel::kFrontLeft, Rel::kFrontRight, false));
  add("ahead|front on|to|and @det? left|right side?", rel_side(Rel::kFrontLeft, Rel::kFrontRight, false));
  add("ahead and to @det? left|right", rel_side(Rel::kFrontLeft, Rel::kFrontRight, false));
  add("in front on|to|and @det? left|right side?", rel_side(Rel::kFrontLeft, Rel::kFrontRight, false));
  add("to|on|in|at? @det? back|rear left|right", rel_side(Rel::kBackLeft, Rel::kBackRight, false));
  add("to|on|in|at? @det? left|right back|rear", rel_side(Rel::kBackLeft, Rel::kBackRight, false));
  add("behind on|to|and @det? left|right side?", rel_side(Rel::kBackLeft, Rel::kBackRight, false));
  add("behind and to @det? left|right", rel_side(Rel::kBackLeft, Rel::kBackRight, false));
  add("to|on|in? @det? front left|right of", rel_side(Rel::kFrontLeft, Rel::kFrontRight, true));
  add("to|on|in|at? @det? back|rear left|right of", rel_side(Rel::kBackLeft, Rel::kBackRight, true));
  add("in front of", rel(Rel::kAhead, true));
  add("ahead of", rel(Rel::kAhead, true));
  add("ahead|forward", rel(Rel::kAhead, false));
  add("in front", rel(Rel::kAhead, false));
  add("in|at @det? front", rel(Rel::kAhead, false));
  add("behind", rel(Rel::kBehind, true));  // takes the next mention when there is one
  add("in|at|to @det? back|rear of", rel(Rel::kBehind, true));
  add("at|in|to @det? back|rear", rel(Rel::kBehind, false));
  add("from behind", rel(Rel::kBehind, false));
  add("to|on|at|by @det? left|right side? of", rel_side(Rel::kLeft, Rel::kRight, true));
  add("left|right of", rel_side(Rel::kLeft, Rel::kRight, true));
  add("to|on|at|by @det? left|right side?", rel_side(Rel::kLeft, Rel::kRight, false));
  add("on|to its|his|her|their left|right side?", rel_side(Rel::kLeft, Rel::kRight, false));
  add("beside|alongside", rel(Rel::kBeside, true));
  add("next to", rel(Rel::kBeside, true));
  add("adjacent to", rel(Rel::kBeside, true));
  add("side by side with?", rel(Rel::kBeside, true));
  add("right behind", close_rel(Rel::kBehind, true));
  add("right ahead", close_rel(Rel::kAhead, true));
  add("right in front", close_rel(Rel::kAhead, true));
  add("close|closely|directly|immediately|just|right behind", close_rel(Rel::kBehind, true));
  add("close|closely|directly|immediately|just|right ahead", close_rel(Rel::kAhead, true));
  add("close|closely|directly|immediately|just|right in front", close_rel(Rel::kAhead, true));
  add("far|further|farther|way ahead", close_rel(Rel::kAhead, false));
  add("far|further|farther|way behind", close_rel(Rel::kBehind, false));
  add("close|closely|near|nearby|tight|tightly", [](Scanner& s, const Match& m) { s.emit(s.ev(Ev::kClose, m)); });
  add("far|distant", [](Scanner& s, const Match& m) { s.emit(s.ev(Ev::kFar, m)); });
  add("far away", [](Scanner& s, const Match& m) { s.emit(s.ev(Ev::kFar, m)); });
  add("in @det? distance", [](Scanner& s, const Match& m) { s.emit(s.ev(Ev::kFar, m)); });
  add("# @dunit", [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kDistance, m);
    e.dval = to_m(T[m.begin].number, T[m.begin + 1].lemma);
    s.emit(e);
  });
  add("a|an|some? distance of # @dunit", [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kDistance, m);
    e.dval = to_m(T[m.end - 2].number, T[m.end - 1].lemma);
    s.emit(e);
  });

  // -- Lanes (of the ego: absolute; of the others: relative to the ego's lane) --
  add("in|into|on|from? @det? left|right lane", [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kLane, m);
    e.mode = kLaneOffset;
    e.ival = side_of(T, m);
    if (T[m.begin].lemma == "from") {
      Event f = s.ev(Ev::kSideFrom, m);
      f.ival = side_of(T, m);
      s.emit(f);
    }
    s.emit(e);
  });
  add("in|on @det? lane to|on @det? left|right", [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kLane, m);
    e.mode = kLaneOffset;
    e.ival = side_of(T, m);
    e.wants_object = s.in_range(m.end) && T[m.end].lemma == "of";
    if (e.wants_object) T[m.end].used = true, s.extra_end = m.end + 1;
    s.emit(e);
  });
  add("# lane to @det? left|right", [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kLane, m);
    e.mode = kLaneOffset;
    e.ival = side_of(T, m) * static_cast<int>(T[m.begin].number);
    s.emit(e);
  });
  add("in|on @det? adjacent|next|neighboring|neighbor|other|parallel lane", lane(kLaneBesideUnknown));
  add("in|on @det? same lane as?", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kLane, m);
    e.mode = kLaneSame;
    s.emit(e);
  });
  add("in|on our|my lane", lane(kLaneSame));
  add("in|on @det? ego 's? lane", lane(kLaneSame));
  add("in|on|into @det? opposite|oncoming|opposing|other lane", lane(kLaneOpposite));
  add("in|on @det? opposite|oncoming|opposing lane of @det? road", lane(kLaneOpposite));
  add("in|on lane #", [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kLane, m);
    e.mode = kLaneAbs;
    e.ival = static_cast<int>(T[m.end - 1].number);
    s.emit(e);
  });
  add("in|on @det? leftmost|rightmost|middle|center|central|inner|outer|fast|slow|passing|overtaking lane",
      [&T](Scanner& s, const Match& m) {
        Event e = s.ev(Ev::kLane, m);
        e.mode = kLaneWord;
        for (size_t k = m.begin; k < m.end; ++k) {
          const std::string& w = T[k].lemma;
          if (w == "leftmost" || w == "inner" || w == "fast" || w == "passing" || w == "overtaking") e.word = "leftmost";
          if (w == "rightmost" || w == "outer" || w == "slow") e.word = "rightmost";
          if (w == "middle" || w == "center" || w == "central") e.word = "middle";
        }
        s.emit(e);
      });
  add("in|on @det? far left|right lane", [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kLane, m);
    e.mode = kLaneWord;
    e.word = side_of(T, m) > 0 ? "leftmost" : "rightmost";
    s.emit(e);
  });
  add("in|on @det? first|second|third|fourth|fifth|sixth|1st|2nd|3rd|4th|5th|6th lane from? @det? left|right?",
      [&T](Scanner& s, const Match& m) {
        Event e = s.ev(Ev::kLane, m);
        int ord = 0;
        for (size_t k = m.begin; k < m.end; ++k) ord = std::max(ord, T[k].ordinal);
        e.ival = ord;
        e.mode = side_of(T, m) > 0 ? kLaneFromLeft : kLaneAbs;
        s.emit(e);
      });

  // -- Heading --
  add("oncoming|opposing", heading(Heading::kOpposite));
  add("head on", heading(Heading::kOpposite));
  add("in|from @det? opposite|other|reverse direction", heading(Heading::kOpposite));
  add("opposite direction", heading(Heading::kOpposite));
  add("come|drive|move|head toward|towards", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kHeading, m);
    e.ival = static_cast<int>(Heading::kOpposite);
    e.wants_object = true;
    s.emit(e);
  });
  add("in @det? same direction", heading(Heading::kSame));
  add("cross|crossing|perpendicular|crosswise", heading(Heading::kCrossing));
  add("cross traffic", heading(Heading::kCrossing));
  add("cross|crossing @det? intersection|junction|crossroad|road|street", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kHeading, m);
    e.ival = static_cast<int>(Heading::kCrossing);
    s.emit(e);
    s.emit(s.ev(Ev::kAtIntersection, m));
  });
  add("cross|crossing|pass in front of", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kInteraction, m);
    e.ival = static_cast<int>(Interaction::kCross);
    e.wants_object = true;
    s.emit(e);
  });
  add("from|on @det? left|right side?", [&T](Scanner& s, const Match& m) {
    if (T[m.begin].lemma == "on") {  // "on the left" without "from": a placement
      Event e = s.ev(Ev::kRel, m);
      e.ival = static_cast<int>(side_of(T, m) > 0 ? Rel::kLeft : Rel::kRight);
      s.emit(e);
      return;
    }
    Event e = s.ev(Ev::kSideFrom, m);
    e.ival = side_of(T, m);
    s.emit(e);
  });
  add("from @det? north|south|east|west", [&T](Scanner& s, const Match& m) {
    const std::string& w = T[m.end - 1].lemma;  // coming from the north = heading south
    Event e = s.ev(Ev::kCompass, m);
    e.dval = w == "north" ? -kPi / 2 : w == "south" ? kPi / 2 : w == "east" ? kPi : 0.0;
    s.emit(e);
  });
  add("northbound|southbound|eastbound|westbound|northward|southward|eastward|westward|north|south|east|west",
      [&T](Scanner& s, const Match& m) {
        const std::string& w = T[m.begin].lemma;
        Event e = s.ev(Ev::kCompass, m);
        e.dval = w.rfind("north", 0) == 0 ? kPi / 2 : w.rfind("south", 0) == 0 ? -kPi / 2 : w.rfind("east", 0) == 0 ? 0.0 : kPi;
        s.emit(e);
      });

  // -- Interactions --
  add("overtake|overtaking|pass|passing", interaction(Interaction::kOvertake, true));
  add("pass|go|drive|move|get|speed past|by", interaction(Interaction::kOvertake, true));
  add("follow|tailgate|trail", interaction(Interaction::kFollow, true));
  add("queue|line up? behind?", interaction(Interaction::kFollow, true));
  add("wait in line|queue behind?", interaction(Interaction::kFollow, true));
  add("catch|close up to|with?", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kFasterThan, m);
    e.wants_object = true;
    s.emit(e);
  });
  add("close|closing in on", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kFasterThan, m);
    e.wants_object = true;
    s.emit(e);
  });
  add("merge|merging", interaction(Interaction::kMerge, true));
  add("merge|merging in front of", interaction(Interaction::kMerge, true));
  add("merge|merging ahead of", interaction(Interaction::kMerge, true));
  add("merge|merging into|in", interaction(Interaction::kMerge, true));
  add("merge|merging into|in @det? space|gap|spot|traffic", interaction(Interaction::kMerge, false));
  add("merge|merging behind", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kInteraction, m);
    e.ival = static_cast<int>(Interaction::kMerge);
    e.mode = 1;  // behind
    e.wants_object = true;
    s.emit(e);
  });
  add("merge|merging onto|into|on @det? highway|freeway|motorway|expressway|interstate|main road?",
      [](Scanner& s, const Match& m) {
        Event e = s.ev(Ev::kInteraction, m);
        e.ival = static_cast<int>(Interaction::kMerge);
        e.mode = 2;  // onto a road: the merging vehicle changes lanes to the left
        s.emit(e);
        Event h = s.ev(Ev::kMapHighway, m);
        s.emit(h);
      });
  add("from @det? on? ramp|onramp", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kSideFrom, m);
    e.ival = -1;
    s.emit(e);
  });
  add("from @det? slip road", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kSideFrom, m);
    e.ival = -1;
    s.emit(e);
  });
  add("cut|cutting in front of", interaction(Interaction::kCutIn, true));
  add("cut|cutting|squeeze in|into", interaction(Interaction::kCutIn, true));
  add("cut|cutting off?", interaction(Interaction::kCutIn, true));
  add("cut in", interaction(Interaction::kCutIn, true));
  add("yield|yielding to?", interaction(Interaction::kYield, true));
  add("give|make way for|to", interaction(Interaction::kYield, true));
  add("give way", interaction(Interaction::kYield, true));
  add("wait|stop for", [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kInteraction, m);
    e.ival = static_cast<int>(Interaction::kYield);
    e.wants_object = true;
    e.object_becomes_subject = true;
    s.emit(e);
    // The waiting vehicle is stationary when it "waits"; "stops for" is a stop too.
    Event st = s.ev(T[m.begin].lemma == "wait" ? Ev::kManeuver : Ev::kStopVerb, m);
    st.ival = static_cast<int>(Maneuver::kStationary);
    s.emit(st);
  });
  add("let|allow|letting|allowing", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kInteraction, m);
    e.ival = static_cast<int>(Interaction::kYield);
    e.wants_object = true;
    e.object_becomes_subject = true;
    s.emit(e);
  });
  add("rear end|ending", interaction(Interaction::kRearEnd, true));
  add("crash|collide|smash|bump|run|slam|plow|plough into|with", interaction(Interaction::kRearEnd, true));
  add("hit|strike", interaction(Interaction::kRearEnd, true));
  add("rear end collision|crash", interaction(Interaction::kRearEnd, false));
  add("traffic jam|congestion", map_event(Ev::kMapJam));
  add("jam|congestion|congested|gridlock|gridlocked", map_event(Ev::kMapJam));
  add("heavy|dense|slow moving? traffic", map_event(Ev::kMapJam));
  add("bumper to bumper", map_event(Ev::kMapJam));
  add("stop and go traffic", map_event(Ev::kMapJam));
  add("rush hour", map_event(Ev::kMapJam));

  // -- The road --
  add("#|single|multi|multiple lane", [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kMapLanes, m);
    const Token& n = T[m.begin];
    e.ival = n.kind == TokenKind::kNumber ? static_cast<int>(n.number) : n.lemma == "single" ? 1 : 2;
    e.mode = n.lemma == "multi" || n.lemma == "multiple" ? kLanesMulti : kLanesPlain;
    // Qualifiers after "N lanes": "in each direction", "per direction", "each way", "in both
    // directions", "in our direction", "in the opposite direction", "on the cross street".
    size_t k = m.end;
    auto w = [&](size_t q) -> std::string { return q < T.size() && !T[q].used ? T[q].lemma : std::string(); };
    size_t q = k;
    if (w(q) == "in" || w(q) == "on" || w(q) == "for" || w(q) == "per" || w(q) == "each") {
      std::vector<size_t> span;
      while (q < T.size() && q < k + 6 && T[q].kind == TokenKind::kWord && !T[q].used) {
        span.push_back(q);
        const std::string& x = T[q].lemma;
        if (x == "direction" || x == "way" || x == "side" || x == "street" || x == "road") break;
        ++q;
      }
      std::string joined;
      for (size_t z : span) joined += " " + T[z].lemma;
      int mode = -1;
      if (joined.find(" each") != std::string::npos || joined.find(" both") != std::string::npos ||
          joined.find(" either") != std::string::npos || joined.find(" per") != std::string::npos) {
        mode = kLanesEach;
      } else if (joined.find(" opposite") != std::string::npos || joined.find(" other direction") != std::string::npos ||
                 joined.find(" oncoming") != std::string::npos) {
        mode = kLanesOpposite;
      } else if (joined.find(" cross") != std::string::npos || joined.find(" side road") != std::string::npos ||
                 joined.find(" perpendicular") != std::string::npos) {
        mode = kLanesCross;
      } else if (joined.find(" our") != std::string::npos || joined.find(" my") != std::string::npos ||
                 joined.find(" ego") != std::string::npos || joined.find(" same") != std::string::npos ||
                 joined.find(" its") != std::string::npos || joined.find(" this direction") != std::string::npos) {
        mode = kLanesSame;
      }
      if (mode >= 0 && !span.empty() &&
          (T[span.back()].lemma == "direction" || T[span.back()].lemma == "way" || T[span.back()].lemma == "side" ||
           T[span.back()].lemma == "street" || T[span.back()].lemma == "road")) {
        e.mode = mode;
        for (size_t z : span) T[z].used = true;
        s.extra_end = span.back() + 1;
      }
    }
    s.emit(e);
  });
  add("one way", map_event(Ev::kMapOneWay));
  add("two way", map_event(Ev::kMapTwoWay));
  add("divided|undivided", map_event(Ev::kMapTwoWay));
  add("dual carriageway", map_event(Ev::kMapTwoWay));
  add("highway|freeway|motorway|expressway|interstate|autobahn", map_event(Ev::kMapHighway));
  add("intersection|junction|crossroad", map_event(Ev::kMapIntersection, 0));
  add("at|near|approaching|approach|toward|to|before @det? crossing", map_event(Ev::kMapIntersection, 0));
  add("four|4 way intersection|junction|crossroad|stop?", map_event(Ev::kMapIntersection, 4));
  add("t|three|3 way? intersection|junction|crossroad", [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kMapIntersection, m);
    const bool t = T[m.begin].lemma == "t" || T[m.begin].text == "three" || T[m.begin].text == "3";
    e.ival = t ? 3 : 0;
    s.emit(e);
  });
  add("cross street|road", map_event(Ev::kMapIntersection, 0));
  add("on|from|along @det? cross|crossing|side|perpendicular road|street", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kHeading, m);
    e.ival = static_cast<int>(Heading::kCrossing);
    s.emit(e);
    s.emit(s.ev(Ev::kMapIntersection, m));
  });
  add("crossing|side|perpendicular road|street", map_event(Ev::kMapIntersection, 0));
  add("traffic light|signal", map_event(Ev::kMapIntersection, 0));
  add("red|green|yellow|amber light|signal", map_event(Ev::kMapIntersection, 0));
  add("stop sign", map_event(Ev::kMapIntersection, 0));
  add("traffic circle", [](Scanner& s, const Match& m) {
    s.emit(s.ev(Ev::kMapIntersection, m));
    Event u = s.ev(Ev::kUnsupported, m);
    u.word = "roundabout";
    s.emit(u);
  });
  add("roundabout|rotary", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kMapIntersection, m);
    s.emit(e);
    Event u = s.ev(Ev::kUnsupported, m);
    u.word = "roundabout";
    s.emit(u);
  });
  add("straight road|street|highway|stretch|segment", map_event(Ev::kMapStraightRoad));
  add("no intersection|junction|crossroad", map_event(Ev::kMapNoIntersection));

  // -- Structure words --
  add("have|with", [](Scanner& s, const Match& m) { s.emit(s.ev(Ev::kHave, m)); });
  add("force|forcing|cause|causing|prompt|prompting|compel|require|requiring", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kCause, m);
    e.wants_object = true;
    e.object_becomes_subject = true;
    s.emit(e);
  });
  add("for", [&T](Scanner& s, const Match& m) {
    // "waits at the light for a truck to pass": the object of a wait.
    (void)T;
    Event e = s.ev(Ev::kFor, m);
    e.wants_object = true;
    e.object_becomes_subject = true;
    s.emit(e);
  });
  add("not|never|without", [](Scanner& s, const Match& m) { s.emit(s.ev(Ev::kNegate, m)); });
  add("no longer", [](Scanner& s, const Match& m) { s.emit(s.ev(Ev::kNegate, m)); });
  for (const char* spec : {"pull away", "set off", "take off", "start moving?"}) {
    add(spec, [](Scanner& s, const Match& m) { s.emit(s.ev(Ev::kMoves, m)); });
  }
  add("drive|travel|move|go|head|proceed|continue|cruise|ride|run|resume|approach|enter|leave|exit|depart|come",
      [&T](Scanner& s, const Match& m) {
        Event e = s.ev(Ev::kMoves, m);
        // "approaches the intersection", "enters the junction"
        if (T[m.begin].lemma == "approach" || T[m.begin].lemma == "enter") e.mode = 1;
        s.emit(e);
      });
  add("back up", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kUnsupported, m);
    e.word = "reverse";
    s.emit(e);
  });
  add("reverse", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kUnsupported, m);
    e.word = "reverse";
    s.emit(e);
  });
}

// ---- Pass 2: tidy each clause ----------------------------------------------------------------------

void tidy(Clause& c) {
  auto& it = c.items;
  // "the next intersection, 30 m ahead": the comma does not separate the intersection from its
  // distance.
  for (size_t k = 1; k + 1 < it.size(); ++k) {
    if (it[k].type == ItemType::kComma && it[k - 1].type == ItemType::kEvent &&
        it[k - 1].e.kind == Ev::kMapIntersection && it[k + 1].type == ItemType::kEvent &&
        (it[k + 1].e.kind == Ev::kDistance || it[k + 1].e.kind == Ev::kRel)) {
      it.erase(it.begin() + static_cast<long>(k));
    }
  }
  auto is_ev = [&](size_t k, Ev kind) { return k < it.size() && it[k].type == ItemType::kEvent && it[k].e.kind == kind; };
  // A distance joins the relation right after or right before it; one right before an
  // intersection, or one whose "ahead" follows an intersection, is the intersection's distance.
  for (size_t k = 0; k < it.size(); ++k) {
    if (!is_ev(k, Ev::kDistance)) continue;
    const double d = it[k].e.dval;
    if (is_ev(k + 1, Ev::kMapIntersection)) {
      it[k + 1].e.dval = d;
      it[k + 1].e.distance_m = d;
      it.erase(it.begin() + static_cast<long>(k));
      --k;
      continue;
    }
    if (k > 0 && is_ev(k - 1, Ev::kMapIntersection) && !is_ev(k + 1, Ev::kRel) && !it[k - 1].e.distance_m) {
      it[k - 1].e.distance_m = d;  // "an intersection 45 meters away"
      it.erase(it.begin() + static_cast<long>(k));
      --k;
      continue;
    }
    if (is_ev(k + 1, Ev::kRel) && !it[k + 1].e.distance_m) {
      it[k + 1].e.distance_m = d;
      it.erase(it.begin() + static_cast<long>(k));
      --k;
      continue;
    }
    if (k > 0 && is_ev(k - 1, Ev::kRel) && !it[k - 1].e.distance_m) {
      it[k - 1].e.distance_m = d;
      it.erase(it.begin() + static_cast<long>(k));
      --k;
      continue;
    }
  }
  for (size_t k = 0; k + 1 < it.size(); ++k) {
    if (is_ev(k, Ev::kMapIntersection) && is_ev(k + 1, Ev::kRel) &&
        static_cast<Rel>(it[k + 1].e.ival) == Rel::kAhead && !it[k + 1].e.wants_object) {
      if (it[k + 1].e.distance_m) it[k].e.distance_m = it[k + 1].e.distance_m;
      it.erase(it.begin() + static_cast<long>(k + 1));
    }
  }
  // "30 m ahead on the left": one diagonal placement.
  for (size_t k = 0; k + 1 < it.size(); ++k) {
    if (!is_ev(k, Ev::kRel) || !is_ev(k + 1, Ev::kRel) || it[k].e.wants_object || it[k + 1].e.wants_object) continue;
    const Rel a = static_cast<Rel>(it[k].e.ival), b = static_cast<Rel>(it[k + 1].e.ival);
    Rel joined_rel = Rel::kNone;
    if (a == Rel::kAhead && b == Rel::kLeft) joined_rel = Rel::kFrontLeft;
    if (a == Rel::kAhead && b == Rel::kRight) joined_rel = Rel::kFrontRight;
    if (a == Rel::kBehind && b == Rel::kLeft) joined_rel = Rel::kBackLeft;
    if (a == Rel::kBehind && b == Rel::kRight) joined_rel = Rel::kBackRight;
    if (b == Rel::kAhead && a == Rel::kLeft) joined_rel = Rel::kFrontLeft;
    if (b == Rel::kAhead && a == Rel::kRight) joined_rel = Rel::kFrontRight;
    if (joined_rel == Rel::kNone) continue;
    it[k].e.ival = static_cast<int>(joined_rel);
    if (!it[k].e.distance_m) it[k].e.distance_m = it[k + 1].e.distance_m;
    it[k].e.phrase += " " + it[k + 1].e.phrase;
    it.erase(it.begin() + static_cast<long>(k + 1));
  }
  // "overtakes (the truck) on the left": the side of the overtake, not a placement.
  for (size_t k = 0; k < it.size(); ++k) {
    if (!is_ev(k, Ev::kInteraction)) continue;
    const auto kind = static_cast<Interaction>(it[k].e.ival);
    if (kind != Interaction::kOvertake && kind != Interaction::kMerge && kind != Interaction::kCutIn) continue;
    size_t j = k + 1;
    if (j < it.size() && it[j].type == ItemType::kMention) ++j;
    if (is_ev(j, Ev::kRel) && !it[j].e.wants_object) {
      const Rel r = static_cast<Rel>(it[j].e.ival);
      if (r == Rel::kLeft || r == Rel::kRight) {
        it[k].e.mode = r == Rel::kLeft ? 10 : 11;  // side of the manoeuvre
        it.erase(it.begin() + static_cast<long>(j));
      }
    }
  }
}

// ---- Pass 3: attach ---------------------------------------------------------------------------------

Rel inverse(Rel r) {
  switch (r) {
    case Rel::kAhead: return Rel::kBehind;
    case Rel::kBehind: return Rel::kAhead;
    case Rel::kLeft: return Rel::kRight;
    case Rel::kRight: return Rel::kLeft;
    case Rel::kFrontLeft: return Rel::kBackRight;
    case Rel::kFrontRight: return Rel::kBackLeft;
    case Rel::kBackLeft: return Rel::kFrontRight;
    case Rel::kBackRight: return Rel::kFrontLeft;
    default: return r;
  }
}

bool car_like(const std::string& n) {
  static const std::set<std::string> k = {"car", "sedan", "suv", "taxi", "cab", "coupe", "hatchback", "jeep",
                                          "automobile", "auto", "convertible", "sportscar", "limo", "limousine",
                                          "wagon", "minivan"};
  return k.count(n) > 0;
}

bool noun_matches(const std::string& wanted, const std::string& have) {
  if (wanted == have || wanted == "vehicle" || wanted == "one") return true;
  if (wanted == "car" && car_like(have)) return true;
  if ((wanted == "truck" && have == "lorry") || (wanted == "lorry" && have == "truck")) return true;
  if ((wanted == "motorcycle" && have == "motorbike") || (wanted == "motorbike" && have == "motorcycle")) return true;
  return false;
}

class Attacher {
 public:
  Attacher(Description& d, std::vector<Clause>& clauses) : d_(d), clauses_(clauses) {}

  void run() {
    decide_ego_naming();
    std::vector<int> prev_subject;
    for (size_t ci = 0; ci < clauses_.size(); ++ci) {
      Clause& c = clauses_[ci];
      std::vector<int> inherited = prev_subject;
      if (c.start == 2 && !last_mention_.empty()) inherited = last_mention_;
      std::vector<int> subject = attach_clause(c, inherited, ci == first_mention_clause_);
      if (!subject.empty()) prev_subject = subject;
    }
  }

 private:
  Description& d_;
  std::vector<Clause>& clauses_;
  std::vector<int> last_mention_;      // entities of the last mention
  std::vector<int> last_group_;        // the last plural mention
  std::vector<int> recency_;           // entity indices, most recent last
  int next_group_ = 0;
  bool ego_candidate_open_ = false;
  size_t first_mention_clause_ = static_cast<size_t>(-1);

  void decide_ego_naming() {
    for (size_t ci = 0; ci < clauses_.size(); ++ci) {
      for (const Item& it : clauses_[ci].items) {
        if (it.type != ItemType::kMention) continue;
        if (first_mention_clause_ == static_cast<size_t>(-1)) first_mention_clause_ = ci;
        if (it.m.pron == Pron::kEgo || it.m.number == 1) d_.ego_named = true;
      }
    }
    ego_candidate_open_ = !d_.ego_named;
  }

  void touch(int e) {
    recency_.erase(std::remove(recency_.begin(), recency_.end(), e), recency_.end());
    recency_.push_back(e);
  }

  int create(const Mention& m, int rank, int count) {
    Entity e;
    e.noun = m.noun == "one" ? "vehicle" : m.noun;
    e.adjectives = m.adjectives;
    e.number = m.number;
    e.label = count > 1 ? format("%s %d of '%s'", e.noun.c_str(), rank + 1, m.phrase.c_str()) : m.phrase;
    d_.entities.push_back(e);
    return static_cast<int>(d_.entities.size()) - 1;
  }

  /// Is the first mention of the text (no ego named) the ego? Not when it is plural, placed
  /// relative to someone unnamed, oncoming, crossing, or merely existential.
  bool ego_candidate(const Mention& m, const Clause& c, size_t idx) const {
    if (!ego_candidate_open_ || m.pron != Pron::kNone || m.plural || m.count > 1 || m.existential) return false;
    if (m.number > 1) return false;
    for (const Event& e : m.modifiers) {
      if (e.kind == Ev::kRel || e.kind == Ev::kHeading || e.kind == Ev::kInteraction) return false;
    }
    // A placement in this clause with no reference of its own ("a truck ahead slows down").
    for (size_t k = idx + 1; k < c.items.size(); ++k) {
      const Item& it = c.items[k];
      if (it.type == ItemType::kMention) break;
      if (it.type == ItemType::kEvent &&
          ((it.e.kind == Ev::kRel && !(it.e.wants_object && k + 1 < c.items.size() &&
                                       c.items[k + 1].type == ItemType::kMention)) ||
           (it.e.kind == Ev::kLane && it.e.mode == kLaneOpposite) || it.e.kind == Ev::kHeading)) {
        return false;
      }
      if (it.type == ItemType::kEvent && it.e.kind == Ev::kDistance) return false;
    }
    return true;
  }

  std::vector<int> resolve(const Mention& m, const Clause& c, size_t idx, const std::vector<int>& subject,
                           bool as_object, bool have_mode) {
    std::vector<int> out;
    auto note = [&](const std::string& s) { d_.notes.push_back(s); };
    switch (m.pron) {
      case Pron::kEgo:
        out = {kEgo};
        if (d_.entities[kEgo].label.empty()) d_.entities[kEgo].label = m.phrase;
        ego_candidate_open_ = false;
        return out;
      case Pron::kIt: {
        if (have_mode && !subject.empty()) return {subject.front()};
        if (!as_object && !last_subject_single_.empty()) return last_subject_single_;
        for (auto it = recency_.rbegin(); it != recency_.rend(); ++it) {
          if (std::find(subject.begin(), subject.end(), *it) == subject.end()) return {*it};
        }
        return {kEgo};
      }
      case Pron::kThey:
        if (!last_group_.empty()) return last_group_;
        for (size_t e = 1; e < d_.entities.size(); ++e) out.push_back(static_cast<int>(e));
        return out.empty() ? std::vector<int>{kEgo} : out;
      case Pron::kNone: break;
    }
    // Numbered: "vehicle 1" is the ego.
    if (m.number == 1) {
      d_.entities[kEgo].label = m.phrase;
      ego_candidate_open_ = false;
      return {kEgo};
    }
    if (m.number > 1) {
      for (size_t e = 1; e < d_.entities.size(); ++e) {
        if (d_.entities[e].number == m.number) return {static_cast<int>(e)};
      }
      ego_candidate_open_ = false;
      const int e = create(m, 0, 1);
      touch(e);
      return {e};
    }
    // The first mention of a text that names no ego is the ego.
    if (ego_candidate(m, c, idx)) {
      ego_candidate_open_ = false;
      Entity& ego = d_.entities[kEgo];
      ego.label = m.phrase;
      ego.noun = m.noun;
      ego.adjectives = m.adjectives;
      note(format("took '%s' (the first vehicle mentioned) as the ego", m.phrase.c_str()));
      touch(kEgo);
      return {kEgo};
    }
    ego_candidate_open_ = false;
    // Definite: someone already mentioned.
    if (m.definite && !m.indefinite) {
      std::vector<int> cands;
      for (auto it = recency_.rbegin(); it != recency_.rend(); ++it) {
        const Entity& e = d_.entities[static_cast<size_t>(*it)];
        if (!noun_matches(m.noun, e.noun)) continue;
        bool adj_ok = true;
        for (const auto& a : m.adjectives) {
          if (std::find(e.adjectives.begin(), e.adjectives.end(), a) == e.adjectives.end()) adj_ok = false;
        }
        if (!adj_ok) continue;
        if (m.other && (std::find(subject.begin(), subject.end(), *it) != subject.end() || *it == kEgo)) continue;
        cands.push_back(*it);
      }
      if (m.plural) {
        // "the cars", "both trucks": the last group of that noun, else all of them.
        if (!last_group_.empty() && noun_matches(m.noun, d_.entities[static_cast<size_t>(last_group_[0])].noun)) {
          return last_group_;
        }
        std::vector<int> all;
        for (int e : cands) if (e != kEgo) all.push_back(e);
        std::sort(all.begin(), all.end());
        if (!all.empty()) return all;
      } else if (m.ordinal > 0) {
        std::vector<int> in_order;
        for (size_t e = 1; e < d_.entities.size(); ++e) {
          if (noun_matches(m.noun, d_.entities[e].noun)) in_order.push_back(static_cast<int>(e));
        }
        if (m.ordinal <= static_cast<int>(in_order.size())) return {in_order[static_cast<size_t>(m.ordinal - 1)]};
      } else if (!cands.empty()) {
        // Prefer a vehicle that is not the ego unless the noun names the ego's own noun.
        for (int e : cands) {
          if (e != kEgo) {
            if (cands.front() == kEgo && d_.entities[kEgo].noun == m.noun && !m.other &&
                d_.entities[static_cast<size_t>(e)].noun != m.noun) {
              return {kEgo};
            }
            return {e};
          }
        }
        return {cands.front()};
      }
      if (!m.plural) {
        note(format("'%s' was not introduced before; added it", m.phrase.c_str()));
      }
    }
    const int count = m.count <= 0 ? 2 : m.count;
    const int group = count > 1 ? next_group_++ : -1;
    for (int r = 0; r < count; ++r) {
      const int e = create(m, r, count);
      d_.entities[static_cast<size_t>(e)].group = group;
      d_.entities[static_cast<size_t>(e)].group_rank = r;
      out.push_back(e);
      touch(e);
    }
    return out;
  }

  std::vector<int> last_subject_single_;

  void apply(const Event& e, const std::vector<int>& targets, const std::vector<int>& object, bool& negate,
             const std::vector<int>& subject) {
    auto ents = [&](int i) -> Entity& { return d_.entities[static_cast<size_t>(i)]; };
    const int obj = object.empty() ? -1 : object.front();
    switch (e.kind) {
      case Ev::kMapIntersection:
        d_.map.intersection = true;
        if (e.ival) d_.map.arms = e.ival;
        if (e.distance_m) d_.map.intersection_distance_m = e.distance_m;
        for (int t : targets) ents(t).at_intersection = true;
        return;
      case Ev::kMapNoIntersection: d_.map.no_intersection = true; return;
      case Ev::kMapHighway: d_.map.highway = true; return;
      case Ev::kMapOneWay: d_.map.one_way = true; return;
      case Ev::kMapTwoWay: d_.map.two_way = true; return;
      case Ev::kMapStraightRoad: d_.map.straight_road = true; return;
      case Ev::kMapJam: d_.map.jam = true; return;
      case Ev::kMapLanes: {
        switch (e.mode) {
          case kLanesEach: d_.map.same_lanes = d_.map.opposite_lanes = e.ival; break;
          case kLanesSame: d_.map.same_lanes = e.ival; break;
          case kLanesOpposite: d_.map.opposite_lanes = e.ival; break;
          case kLanesCross: d_.map.cross_lanes = e.ival; break;
          case kLanesMulti: if (!d_.map.same_lanes) d_.map.same_lanes = 2; break;
          default: {
            // "a two-lane road": resolved against one-way / two-way / highway in the planner.
            Event copy = e;
            plain_lanes_.push_back(copy.ival);
          }
        }
        return;
      }
      case Ev::kUnsupported:
        unsupported(e);
        return;
      default: break;
    }
    if (e.kind == Ev::kNegate) {
      negate = true;
      return;
    }
    for (int t : targets) {
      Entity& a = ents(t);
      if (!e.phrase.empty()) a.evidence.push_back(e.phrase);
      switch (e.kind) {
        case Ev::kManeuver: {
          auto m = static_cast<Maneuver>(e.ival);
          if (negate) {
            if (m == Maneuver::kStationary) {
              a.moves = true;
            } else {
              d_.notes.push_back(format("'not %s': %s keeps going straight", e.phrase.c_str(), a.label.c_str()));
              a.maneuver = Maneuver::kStraight;
            }
            break;
          }
          if (m == Maneuver::kStationary && a.maneuver != Maneuver::kUnknown && a.maneuver != Maneuver::kStationary &&
              a.maneuver != Maneuver::kStraight) {
            break;  // "turns left and waits": the turn is the action; the wait shows in the speeds
          }
          if (a.maneuver == Maneuver::kStationary && m != Maneuver::kStationary) a.proceeds_after = true;
          if (!(m == Maneuver::kStraight && a.maneuver != Maneuver::kUnknown && a.maneuver != Maneuver::kStationary)) {
            a.maneuver = m;
          }
          break;
        }
        case Ev::kStopVerb:
          if (negate) {
            a.moves = true;
            break;
          }
          // "stops": a stop. After moving cues ("slows down and stops", "brakes suddenly and
          // stops") it is a deceleration to a standstill instead.
          if (e.sudden) {
            a.trend = Trend::kSuddenBrake;
          } else if (a.trend == Trend::kSlowDown || a.trend == Trend::kSuddenBrake || a.speed_mps || a.moves ||
                     (a.maneuver != Maneuver::kUnknown && a.maneuver != Maneuver::kStationary)) {
            if (a.trend != Trend::kSuddenBrake) a.trend = Trend::kStopping;
          } else if (a.maneuver == Maneuver::kUnknown) {
            a.maneuver = Maneuver::kStationary;
          }
          break;
        case Ev::kTrend: {
          if (negate) break;
          const auto tr = static_cast<Trend>(e.ival);
          if (a.maneuver == Maneuver::kStationary && tr != Trend::kConstant) a.maneuver = Maneuver::kUnknown;
          if (a.trend == Trend::kUnknown || tr == Trend::kStopping || tr == Trend::kSuddenBrake || a.trend == Trend::kConstant) {
            a.trend = tr;
          } else if (a.trend == Trend::kSlowDown && tr == Trend::kSpeedUp) {
            a.proceeds_after = true;  // "slows down, then speeds up"
          }
          break;
        }
        case Ev::kSpeedClass:
          if (!negate) a.speed_class = static_cast<SpeedClass>(e.ival);
          break;
        case Ev::kSpeed:
          a.speed_mps = e.dval;
          a.moves = a.moves || e.dval > 0;
          break;
        case Ev::kFinalSpeed:
          a.final_speed_mps = e.dval;
          break;
        case Ev::kFasterThan: a.faster_than = obj >= 0 ? obj : (t == kEgo ? -1 : kEgo); break;
        case Ev::kSlowerThan: a.slower_than = obj >= 0 ? obj : (t == kEgo ? -1 : kEgo); break;
        case Ev::kSameSpeedAs: a.same_speed_as = obj; break;
        case Ev::kRel: {
          const Rel r = static_cast<Rel>(e.ival);
          const int ref = obj >= 0 ? obj : (have_ref_ >= 0 ? have_ref_ : kEgo);
          if (t == ref) break;
          if (t == kEgo) {
            if (obj < 0) break;  // "the ego drives ahead": nothing to place
            for (int o : object) {
              Entity& b = ents(o);
              b.rel = inverse(r);
              b.ref = kEgo;
              if (e.distance_m) b.distance_m = e.distance_m;
              b.close = b.close || e.close;
              b.far = b.far || e.far;
            }
            break;
          }
          a.rel = r;
          a.ref = ref;
          if (e.distance_m) a.distance_m = e.distance_m;
          a.close = a.close || e.close;
          a.far = a.far || e.far;
          break;
        }
        case Ev::kDistance:
          a.distance_m = e.dval;
          break;
        case Ev::kClose: a.close = true; break;
        case Ev::kFar: a.far = true; break;
        case Ev::kLane:
          if (t == kEgo) {
            switch (e.mode) {
              case kLaneOffset: d_.map.ego_lane_word = e.ival > 0 ? "leftmost" : "rightmost"; break;
              case kLaneAbs: d_.map.ego_lane = e.ival; break;
              case kLaneFromLeft: d_.map.ego_lane_from_left = e.ival; break;
              case kLaneWord: d_.map.ego_lane_word = e.word; break;
              case kLaneOpposite:
                d_.notes.push_back("the ego in the opposite lane: the codes put the ego's own direction first; ignored");
                break;
              default: break;
            }
          } else {
            switch (e.mode) {
              case kLaneOffset: a.lane_offset = e.ival; break;
              case kLaneBesideUnknown: a.beside_unknown_side = true; break;
              case kLaneSame: a.lane_offset = 0; break;
              case kLaneOpposite:
                a.opposite_lane = true;
                if (a.heading == Heading::kUnknown) a.heading = Heading::kOpposite;
                break;
              case kLaneWord:
                if (e.word == "leftmost") a.lane_offset = 99;
                if (e.word == "rightmost") a.lane_offset = -99;
                break;
              case kLaneAbs:
              case kLaneFromLeft:
                d_.notes.push_back(format("'%s' for %s: lanes of other vehicles are read relative to the ego's lane; ignored",
                                          e.phrase.c_str(), a.label.c_str()));
                break;
              default: break;
            }
          }
          break;
        case Ev::kHeading:
          if (t == kEgo && obj < 0) break;
          if (t == kEgo && obj >= 0) {
            for (int o : object) ents(o).heading = static_cast<Heading>(e.ival);
            break;
          }
          if (a.heading == Heading::kUnknown || static_cast<Heading>(e.ival) != Heading::kCrossing ||
              a.heading == Heading::kSame) {
            a.heading = static_cast<Heading>(e.ival);
          }
          break;
        case Ev::kSideFrom: a.side_from = e.ival; break;
        case Ev::kCompass: a.compass_rad = e.dval; break;
        case Ev::kInteraction: {
          if (negate) {
            d_.notes.push_back(format("'not %s': ignored", e.phrase.c_str()));
            break;
          }
          InteractionMention im;
          im.kind = static_cast<Interaction>(e.ival);
          im.phrase = e.phrase;
          im.behind = e.mode == 1;
          if (e.mode == 10) im.side = +1;
          if (e.mode == 11) im.side = -1;
          if (e.mode == 2) im.side = -1;  // merging onto a road from its right
          if (e.passive) {
            for (int o : object) {
              InteractionMention p = im;
              p.actor = o;
              p.other = t;
              d_.interactions.push_back(p);
            }
          } else {
            im.actor = t;
            im.other = obj;
            if (object.size() > 1 && im.kind == Interaction::kYield) {
              for (int o : object) {
                InteractionMention p = im;
                p.other = o;
                d_.interactions.push_back(p);
              }
            } else {
              d_.interactions.push_back(im);
            }
            if (e.mode == 2 && im.kind == Interaction::kMerge) a.side_from = -1;
          }
          if (im.kind == Interaction::kCross && t != kEgo && a.heading == Heading::kUnknown) a.heading = Heading::kCrossing;
          break;
        }
        case Ev::kMoves:
          if (a.maneuver == Maneuver::kStationary && !negate) a.proceeds_after = true;
          a.moves = true;
          break;
        case Ev::kReturnLane: a.returns_to_lane = true; break;
        case Ev::kCause: break;
        case Ev::kFor:
          if (obj >= 0 && (a.maneuver == Maneuver::kStationary || a.trend == Trend::kStopping ||
                           a.trend == Trend::kSlowDown)) {
            InteractionMention im;
            im.kind = Interaction::kYield;
            im.actor = t;
            im.other = obj;
            im.phrase = "for";
            d_.interactions.push_back(im);
          }
          break;
        case Ev::kAtIntersection:
          a.at_intersection = true;
          d_.map.intersection = true;
          break;
        default: break;
      }
    }
    if (e.kind == Ev::kManeuver || e.kind == Ev::kTrend || e.kind == Ev::kInteraction || e.kind == Ev::kStopVerb) {
      negate = false;
    }
    (void)subject;
  }

  void unsupported(const Event& e) {
    if (e.word == "non-vehicle") {
      d_.not_understood.push_back(e.phrase + " (not a vehicle: the codes describe vehicles only)");
    } else if (e.word == "u-turn") {
      d_.not_understood.push_back(e.phrase + " (no trajectory type for a U-turn)");
    } else if (e.word == "reverse") {
      d_.not_understood.push_back(e.phrase + " (no trajectory type for reversing)");
    } else if (e.word == "roundabout") {
      d_.notes.push_back("'" + e.phrase + "': the map code has no roundabout; used an intersection");
    } else if (e.word == "count") {
      d_.notes.push_back(format("'%s' read as %d vehicles", e.phrase.c_str(), e.ival));
    } else if (e.word == "bare-plural") {
      d_.notes.push_back(format("'%s' without a number: read as 2 vehicles", e.phrase.c_str()));
    }
  }

  int have_ref_ = -1;
  std::vector<int> plain_lanes_;

 public:
  const std::vector<int>& plain_lanes() const { return plain_lanes_; }

 private:
  std::vector<int> attach_clause(Clause& c, const std::vector<int>& inherited, bool first_clause) {
    (void)first_clause;
    tidy(c);
    std::vector<int> subject;
    std::vector<const Event*> pending;
    bool negate = false;
    bool joined = false;       // the last item was "and" / ","
    bool any_event = false;    // an event was applied to the subject
    have_ref_ = -1;
    bool have_mode = false;
    bool after_yield = false;
    bool last_mention_is_object = false;
    std::vector<int> last_mention;
    const size_t n = c.items.size();
    bool has_mention = false;
    for (const Item& it : c.items) has_mention = has_mention || it.type == ItemType::kMention;
    if (!has_mention) subject = inherited.empty() ? std::vector<int>{kEgo} : inherited;
    if (c.start == 3 && !inherited.empty()) subject = inherited;

    for (size_t k = 0; k < n; ++k) {
      Item& it = c.items[k];
      if (it.type == ItemType::kAnd || it.type == ItemType::kComma) {
        joined = true;
        continue;
      }
      if (it.type == ItemType::kMention) {
        // A scene count: "there are four vehicles", "three vehicles in total" (the ego included):
        // no vehicles of its own; the planner adds what the rest of the text does not describe.
        if ((it.m.existential || it.m.total_hint) && it.m.count >= 2 && it.m.pron == Pron::kNone) {
          const bool placed = k + 1 < n && c.items[k + 1].type == ItemType::kEvent &&
                              (c.items[k + 1].e.kind == Ev::kRel || c.items[k + 1].e.kind == Ev::kLane ||
                               c.items[k + 1].e.kind == Ev::kDistance || c.items[k + 1].e.kind == Ev::kInteraction ||
                               c.items[k + 1].e.kind == Ev::kManeuver || c.items[k + 1].e.kind == Ev::kStopVerb);
          if (!placed || it.m.total_hint) {
            d_.map.total_vehicles = it.m.count;
            d_.notes.push_back(format("'%s': %d vehicles in all, the ego included", it.m.phrase.c_str(), it.m.count));
            joined = false;
            continue;
          }
        }
        const bool as_object = !subject.empty() && (any_event || have_mode);
        std::vector<int> ents = resolve(it.m, c, k, subject, as_object, have_mode);
        for (int e : ents) touch(e);
        if (ents.size() > 1) last_group_ = ents;
        // Modifiers of the noun phrase ("oncoming", "parked", "slow").
        for (const Event& mod : it.m.modifiers) {
          bool neg = false;
          apply(mod, ents, {}, neg, subject);
        }
        last_mention = ents;
        last_mention_ = ents;
        last_mention_is_object = false;
        if (subject.empty()) {
          subject = ents;
          for (const Event* p : pending) apply(*p, subject, {}, negate, subject);
          if (!pending.empty()) any_event = true;
          pending.clear();
        } else if (joined && !any_event && !have_mode) {
          for (int e : ents) if (std::find(subject.begin(), subject.end(), e) == subject.end()) subject.push_back(e);
        } else if (have_mode) {
          // "the ego has a truck behind it": placements that follow refer to the truck.
        } else if (!any_event || joined) {
          // "... and a truck on the right merges": a new subject.
          subject = ents;
          any_event = false;
        }
        joined = false;
        continue;
      }
      // An event.
      Event& e = it.e;
      joined = false;
      // "waits for the truck to pass": the passing is the yield's, not an overtake.
      if (after_yield && e.kind == Ev::kInteraction && static_cast<Interaction>(e.ival) == Interaction::kOvertake &&
          !(k + 1 < n && c.items[k + 1].type == ItemType::kMention)) {
        after_yield = false;
        continue;
      }
      if (e.kind == Ev::kHave) {
        if (!subject.empty()) {
          have_mode = true;
          have_ref_ = subject.front();
        }
        continue;
      }
      const bool next_is_mention = k + 1 < n && c.items[k + 1].type == ItemType::kMention;
      const std::vector<int> mention_before = last_mention;  // the mention this event follows, if any
      const bool mention_before_is_object = last_mention_is_object;
      std::vector<int> object;
      if (e.wants_object && next_is_mention) {
        Item& next = c.items[k + 1];
        object = resolve(next.m, c, k + 1, subject, true, have_mode);
        for (int x : object) touch(x);
        for (const Event& mod : next.m.modifiers) {
          bool neg = false;
          apply(mod, object, {}, neg, subject);
        }
        last_mention = object;
        last_mention_ = object;
        last_mention_is_object = true;
        if (object.size() > 1) last_group_ = object;
        ++k;
      }
      // Placements right after a mention belong to that mention ("a truck 20 m ahead").
      const bool speed = e.kind == Ev::kSpeed || e.kind == Ev::kSpeedClass;
      const bool placement = e.kind == Ev::kRel || e.kind == Ev::kDistance || e.kind == Ev::kLane ||
                             e.kind == Ev::kHeading || e.kind == Ev::kSideFrom || e.kind == Ev::kCompass ||
                             (speed && !mention_before_is_object);
      std::vector<int> target = subject;
      const bool prev_is_mention = k > 0 && c.items[k - (object.empty() ? 1 : 2)].type == ItemType::kMention;
      if (placement && prev_is_mention && !mention_before.empty() && mention_before != subject) target = mention_before;
      // "follows the ego closely": closeness describes the subject, or the ego's partner.
      if ((e.kind == Ev::kClose || e.kind == Ev::kFar) && target.size() == 1 && target[0] == kEgo &&
          !mention_before.empty() && mention_before != subject) {
        target = mention_before;
      }
      if (target.empty()) {
        pending.push_back(&e);
        continue;
      }
      apply(e, target, object, negate, subject);
      if (e.object_becomes_subject && !object.empty()) {
        subject = object;  // "lets the truck merge": what follows is the truck's
        any_event = false;
        after_yield = e.kind == Ev::kInteraction || e.kind == Ev::kFor;
        continue;
      }
      if (!placement || target == subject) any_event = true;
    }
    for (const Event* p : pending) apply(*p, inherited.empty() ? std::vector<int>{kEgo} : inherited, {}, negate, subject);
    if (subject.size() == 1) last_subject_single_ = subject;
    return subject;
  }
};

}  // namespace

Description parse_description(const std::string& text) {
  Scanner scanner(tokenize(text));
  std::vector<Clause> clauses = scanner.run();
  Description d;
  d.entities.emplace_back();  // the ego
  Attacher attacher(d, clauses);
  attacher.run();
  // "a two-lane road": recorded as plain lane counts for the planner (one-way vs two-way).
  for (int n : attacher.plain_lanes()) {
    MapRequest& m = d.map;
    if (m.one_way) {
      m.same_lanes = n;
      m.opposite_lanes = 0;
    } else if (n == 1) {
      m.same_lanes = 1;
    } else if (n % 2 == 0 && !(m.ego_lane && *m.ego_lane > n / 2) && !m.opposite_lanes) {
      m.same_lanes = n / 2;
      m.opposite_lanes = n / 2;
      d.notes.push_back(format("'%d-lane road' read as %d lanes in each direction", n, n / 2));
    } else {
      m.same_lanes = n;
      d.notes.push_back(format("'%d-lane road' read as %d lanes in the ego's direction", n, n));
    }
  }
  if (d.entities[kEgo].label.empty()) d.entities[kEgo].label = "the ego";

  // Words no rule used.
  std::vector<Token>& toks = scanner.tokens();
  std::string run;
  auto flush = [&] {
    if (!run.empty()) d.not_understood.push_back(run);
    run.clear();
  };
  for (const Token& t : toks) {
    const bool content = !t.used && t.kind != TokenKind::kPunct && !(t.kind == TokenKind::kWord && is_filler(t.lemma));
    if (content) {
      if (!run.empty()) run += ' ';
      run += t.text;
    } else if (t.kind == TokenKind::kPunct || !t.used || t.used) {
      flush();
    }
  }
  flush();
  return d;
}

}  // namespace itraj::text::detail
