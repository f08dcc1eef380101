// The description parser: tokens -> clauses of mentions and events -> entities, interactions and
// the road (description.h). Three passes:
//   1. scan (scanner.cc, rules.cc): at each token try a vehicle mention ("three red cars",
//      "vehicle 2", "it", "the ego"), then the phrase rules (longest match wins); mark what was used;
//   2. tidy each clause: join a distance with its relation ("20 m" + "ahead"), an overtake with
//      its side ("on the left"), a distance with the intersection it belongs to;
//   3. attach: the first mention of a clause is its subject, a mention right after an event that
//      wants an object is that event's object, and every event is applied to its subject (or to
//      the mention it directly follows, for placements), resolving coreference on the way.
// Unused content words are reported in Description::not_understood.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include "interacttraj/core/error.h"
#include "scanner.h"

namespace itraj::text::detail {

const char* to_string(Rel r) {
  switch (r) {
    case Rel::kNone:
      return "unplaced";
    case Rel::kAhead:
      return "ahead";
    case Rel::kBehind:
      return "behind";
    case Rel::kLeft:
      return "left";
    case Rel::kRight:
      return "right";
    case Rel::kFrontLeft:
      return "front left";
    case Rel::kFrontRight:
      return "front right";
    case Rel::kBackLeft:
      return "back left";
    case Rel::kBackRight:
      return "back right";
    case Rel::kBeside:
      return "beside";
  }
  return "?";
}

const char* to_string(Maneuver m) {
  switch (m) {
    case Maneuver::kUnknown:
      return "unknown";
    case Maneuver::kStationary:
      return "stationary";
    case Maneuver::kStraight:
      return "straight";
    case Maneuver::kTurnLeft:
      return "left turn";
    case Maneuver::kTurnRight:
      return "right turn";
    case Maneuver::kTurnAny:
      return "turn";
    case Maneuver::kChangeLeft:
      return "lane change to the left";
    case Maneuver::kChangeRight:
      return "lane change to the right";
    case Maneuver::kChangeAny:
      return "lane change";
  }
  return "?";
}

const char* to_string(Interaction k) {
  switch (k) {
    case Interaction::kOvertake:
      return "overtake";
    case Interaction::kFollow:
      return "follow";
    case Interaction::kMerge:
      return "merge";
    case Interaction::kCutIn:
      return "cut in";
    case Interaction::kYield:
      return "yield";
    case Interaction::kRearEnd:
      return "rear-end";
    case Interaction::kCross:
      return "cross";
  }
  return "?";
}

namespace {

// "The ego is approached from behind by an ambulance (at 90 km/h) and moves over": a passive whose verb no
// rule inverts is its active ("an ambulance at 90 km/h approaches the ego from behind"), and what follows
// "and" is a clause of the subject's, which stays the subject of the clauses after it.
void invert_passives(std::vector<Clause>& clauses) {
  for (size_t ci = 0; ci < clauses.size(); ++ci) {
    auto& it = clauses[ci].items;
    auto is_ev = [&](size_t k, Ev kind) {
      return k < it.size() && it[k].type == ItemType::kEvent && it[k].e.kind == kind;
    };
    size_t p = 0;
    while (p < it.size() && !is_ev(p, Ev::kPassiveBy)) ++p;
    if (p >= it.size()) continue;
    size_t s0 = 0;
    while (s0 < p && it[s0].type != ItemType::kMention) ++s0;
    // (Only for the ego or a vehicle named before as the subject: the first vehicle named stays the ego.)
    const bool known = s0 < p && it[s0].m.pron == Pron::kEgo && !it[s0].m.plural;
    if (!known || p + 1 >= it.size() || it[p + 1].type != ItemType::kMention || s0 + 1 >= p ||
        !(is_ev(s0 + 1, Ev::kMoves) || is_ev(s0 + 1, Ev::kHeading)))
      continue;
    const Item subject = it[s0];
    size_t q = p + 2;  // the agent's own words, to "and"
    while (q < it.size() && it[q].type != ItemType::kAnd && it[q].type != ItemType::kComma) ++q;
    std::vector<Item> out(it.begin(), it.begin() + static_cast<long>(s0));
    out.insert(out.end(), it.begin() + static_cast<long>(p + 1), it.begin() + static_cast<long>(q));
    out.push_back(it[s0 + 1]);
    out.back().e.wants_object = true;
    out.push_back(subject);
    out.insert(out.end(), it.begin() + static_cast<long>(s0 + 2), it.begin() + static_cast<long>(p));
    // The agent named again last, so that it stays the vehicle named last ("... and is then overtaken by it").
    Item agent = it[p + 1];
    if (agent.m.pron == Pron::kNone && !agent.m.plural) {
      agent.m.definite = true;
      agent.m.indefinite = agent.m.existential = agent.m.count_given = agent.m.total_hint = agent.m.other = false;
      agent.m.modifiers.clear();
      agent.m.adjectives.clear();
      out.push_back(agent);
    }
    Clause rest;
    rest.start = 1;
    Item again = subject;
    again.m.modifiers.clear();
    rest.items.push_back(again);
    if (q + 1 < it.size()) rest.items.insert(rest.items.end(), it.begin() + static_cast<long>(q + 1), it.end());
    it = std::move(out);
    clauses[ci].ego_passive = true;
    if (rest.items.size() < 2) continue;
    clauses.insert(clauses.begin() + static_cast<long>(ci + 1), std::move(rest));
    ++ci;
  }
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
  auto is_ev = [&](size_t k, Ev kind) {
    return k < it.size() && it[k].type == ItemType::kEvent && it[k].e.kind == kind;
  };
  for (size_t p = 0; p < it.size(); ++p) {  // (a passive's "by" that invert_passives left)
    if (!is_ev(p, Ev::kPassiveBy)) continue;
    it.erase(it.begin() + static_cast<long>(p));
    --p;
  }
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
    if (k > 0 && (is_ev(k - 1, Ev::kMapIntersection) || is_ev(k - 1, Ev::kAtIntersection)) && !is_ev(k + 1, Ev::kRel) &&
        !it[k - 1].e.distance_m) {
      it[k - 1].e.distance_m = d;  // "an intersection 45 meters away"
      it.erase(it.begin() + static_cast<long>(k));
      --k;
      continue;
    }
    // "Junction just ahead, under 15 m away": the same after a comma, when no vehicle is named before it.
    size_t j = k;  // back over the comma and an "ahead" ("junction just ahead, ...")
    if (j > 0 && it[j - 1].type == ItemType::kComma) --j;
    if (j > 0 && is_ev(j - 1, Ev::kRel) && static_cast<Rel>(it[j - 1].e.ival) == Rel::kAhead &&
        !it[j - 1].e.wants_object)
      --j;
    if (j < k && j > 0 && is_ev(j - 1, Ev::kMapIntersection) && !is_ev(k + 1, Ev::kRel) && !it[j - 1].e.distance_m &&
        std::none_of(it.begin(), it.begin() + static_cast<long>(k),
                     [](const Item& x) { return x.type == ItemType::kMention; })) {
      it[j - 1].e.distance_m = d;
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
    // ("drives through an intersection 20 m ahead": the same for the intersection a manoeuvre names.)
    if ((is_ev(k, Ev::kMapIntersection) || is_ev(k, Ev::kAtIntersection)) && is_ev(k + 1, Ev::kRel) &&
        static_cast<Rel>(it[k + 1].e.ival) == Rel::kAhead) {
      // "the junction is 10 m ahead (of me)": the ego's distance to it.
      const bool of_ego = it[k + 1].e.wants_object && it[k + 1].e.distance_m && k + 2 < it.size() &&
                          it[k + 2].type == ItemType::kMention && it[k + 2].m.pron == Pron::kEgo;
      if (it[k + 1].e.wants_object && !of_ego) continue;
      if (it[k + 1].e.distance_m) it[k].e.distance_m = it[k + 1].e.distance_m;
      it.erase(it.begin() + static_cast<long>(k + 1), it.begin() + static_cast<long>(k + (of_ego ? 3 : 2)));
    }
  }
  // "is followed at 10 m by a pickup": the vehicle after "by" is the passive's object; the placement
  // between them is that vehicle's.
  for (size_t k = 0; k + 2 < it.size(); ++k) {
    if (!is_ev(k, Ev::kInteraction) || !it[k].e.passive || !it[k].e.wants_object ||
        it[k + 1].type == ItemType::kMention)
      continue;
    size_t j = k + 1;
    while (j < it.size() && j <= k + 3 &&
           (is_ev(j, Ev::kDistance) || is_ev(j, Ev::kClose) || is_ev(j, Ev::kFar) ||
            (is_ev(j, Ev::kRel) && !it[j].e.wants_object)))
      ++j;
    if (j == k + 1 || j >= it.size() || it[j].type != ItemType::kMention) continue;
    Item mention = it[j];
    it.erase(it.begin() + static_cast<long>(j));
    it.insert(it.begin() + static_cast<long>(k + 1), std::move(mention));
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
  // "merges into our lane in front of us", "squeezes in ahead of us", "merges into the gap behind
  // us": the vehicle it merges next to (and on which side of it it ends), not a start placement.
  for (size_t k = 0; k + 2 < it.size(); ++k) {
    if (!is_ev(k, Ev::kInteraction)) continue;
    const auto kind = static_cast<Interaction>(it[k].e.ival);
    if (kind != Interaction::kMerge && kind != Interaction::kCutIn) continue;
    // "moves left into our lane, behind us": the same across a comma.
    if (it[k + 1].type == ItemType::kComma && k + 3 < it.size() && is_ev(k + 2, Ev::kRel) && it[k + 2].e.wants_object &&
        it[k + 3].type == ItemType::kMention) {
      const Rel rc = static_cast<Rel>(it[k + 2].e.ival);
      if (rc == Rel::kAhead || rc == Rel::kBehind) it.erase(it.begin() + static_cast<long>(k + 1));
    }
    if (!is_ev(k + 1, Ev::kRel) || !it[k + 1].e.wants_object || it[k + 2].type != ItemType::kMention) continue;
    const Rel r = static_cast<Rel>(it[k + 1].e.ival);
    if (r != Rel::kAhead && r != Rel::kBehind) continue;
    it[k].e.wants_object = true;
    if (r == Rel::kBehind) it[k].e.merge_behind = true;
    it[k].e.phrase += " " + it[k + 1].e.phrase;
    it.erase(it.begin() + static_cast<long>(k + 1));
  }
  // "merges into the ego's lane behind it": the vehicle merged next to is the one just named.
  for (size_t k = 0; k + 3 < it.size(); ++k) {
    if (!is_ev(k, Ev::kInteraction) || static_cast<Interaction>(it[k].e.ival) != Interaction::kMerge) continue;
    if (it[k + 1].type != ItemType::kMention || !is_ev(k + 2, Ev::kRel) || !it[k + 2].e.wants_object ||
        it[k + 3].type != ItemType::kMention || it[k + 3].m.pron != Pron::kIt) {
      continue;
    }
    const Rel r = static_cast<Rel>(it[k + 2].e.ival);
    if (r != Rel::kAhead && r != Rel::kBehind) continue;
    if (r == Rel::kBehind) it[k].e.merge_behind = true;
    it[k].e.phrase += " " + it[k + 2].e.phrase;
    it.erase(it.begin() + static_cast<long>(k + 2), it.begin() + static_cast<long>(k + 4));
  }
  // "turns into a side street on its left": the side of the turn.
  for (size_t k = 0; k + 1 < it.size(); ++k) {
    if (!is_ev(k, Ev::kManeuver) || static_cast<Maneuver>(it[k].e.ival) != Maneuver::kTurnAny) continue;
    for (size_t j = k + 1; j < it.size() && j <= k + 3; ++j) {
      if (it[j].type == ItemType::kMention) break;
      if (is_ev(j, Ev::kRel) && !it[j].e.wants_object) {
        const Rel r = static_cast<Rel>(it[j].e.ival);
        if (r == Rel::kLeft || r == Rel::kRight) {
          it[k].e.ival = static_cast<int>(r == Rel::kLeft ? Maneuver::kTurnLeft : Maneuver::kTurnRight);
          it[k].e.phrase += " " + it[j].e.phrase;
          it.erase(it.begin() + static_cast<long>(j));
        }
        break;
      }
    }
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

// "The whole column of traffic ahead of us, a bus and three cars, pulls away": a group with no count of
// its own, named again by a list between commas, is the vehicles of the list (which take its placement
// and what it does).
void appositive_members(Clause& c) {
  auto& it = c.items;
  const size_t n = it.size();
  for (size_t i = 0; i < n; ++i) {
    if (it[i].type != ItemType::kMention || it[i].m.pron != Pron::kNone) continue;
    const auto& mods = it[i].m.modifiers;
    const bool vague = std::any_of(mods.begin(), mods.end(),
                                   [](const Event& e) { return e.kind == Ev::kUnsupported && e.word == "count"; });
    if (!vague) continue;
    // Its own words up to a comma: events, and the objects of those that take one.
    size_t j = i + 1;
    while (j < n && it[j].type != ItemType::kComma) {
      const bool object =
          it[j].type == ItemType::kMention && it[j - 1].type == ItemType::kEvent && it[j - 1].e.wants_object;
      if (it[j].type != ItemType::kEvent && !object) break;
      ++j;
    }
    if (j >= n || it[j].type != ItemType::kComma) continue;
    // The list: new vehicles joined by "and" / commas, closed by a comma (or the clause's end).
    size_t e = j + 1;
    size_t members = 0;
    while (e < n && it[e].type == ItemType::kMention && it[e].m.pron == Pron::kNone && !it[e].m.definite &&
           !it[e].m.none) {
      ++members;
      ++e;
      if (e + 1 < n && (it[e].type == ItemType::kAnd || it[e].type == ItemType::kComma) &&
          it[e + 1].type == ItemType::kMention)
        ++e;
      else
        break;
    }
    if (members < 2 || (e < n && it[e].type != ItemType::kComma)) continue;
    std::vector<Item> out(it.begin(), it.begin() + static_cast<long>(i));
    for (size_t k = j + 1; k < e; ++k) {
      Item x = it[k];
      if (x.type == ItemType::kMention) {
        for (const Event& mod : mods)
          if (!(mod.kind == Ev::kUnsupported && mod.word == "count")) x.m.modifiers.push_back(mod);
      }
      out.push_back(std::move(x));
    }
    for (size_t k = i + 1; k < j; ++k) out.push_back(it[k]);
    for (size_t k = e < n ? e + 1 : n; k < n; ++k) out.push_back(it[k]);
    it = std::move(out);
    return;
  }
}

// ---- Pass 3: attach ---------------------------------------------------------------------------------

Rel inverse(Rel r) {
  switch (r) {
    case Rel::kAhead:
      return Rel::kBehind;
    case Rel::kBehind:
      return Rel::kAhead;
    case Rel::kLeft:
      return Rel::kRight;
    case Rel::kRight:
      return Rel::kLeft;
    case Rel::kFrontLeft:
      return Rel::kBackRight;
    case Rel::kFrontRight:
      return Rel::kBackLeft;
    case Rel::kBackLeft:
      return Rel::kFrontRight;
    case Rel::kBackRight:
      return Rel::kFrontLeft;
    default:
      return r;
  }
}

bool car_like(const std::string& n) {
  static const std::set<std::string> k = {"car",       "sedan",     "suv",        "taxi",   "cab",         "coupe",
                                          "hatchback", "jeep",      "automobile", "auto",   "convertible", "sportscar",
                                          "limo",      "limousine", "wagon",      "minivan"};
  return k.count(n) > 0;
}

bool noun_matches(const std::string& wanted, const std::string& have) {
  if (wanted == have || wanted == "vehicle" || wanted == "one") return true;
  if (wanted == "car" && car_like(have)) return true;
  if ((wanted == "truck" && have == "lorry") || (wanted == "lorry" && have == "truck")) return true;
  if ((wanted == "motorcycle" && have == "motorbike") || (wanted == "motorbike" && have == "motorcycle")) return true;
  return false;
}

// `word` is a whole word of `phrase` ("pickup" in "a pickup truck").
bool names_word(const std::string& phrase, const std::string& word) {
  if (word.empty()) return false;
  for (size_t p = phrase.find(word); p != std::string::npos; p = phrase.find(word, p + 1)) {
    const size_t q = p + word.size();
    const bool start = p == 0 || !std::isalpha(static_cast<unsigned char>(phrase[p - 1]));
    const bool end = q == phrase.size() || !std::isalpha(static_cast<unsigned char>(phrase[q]));
    if (start && end) return true;
  }
  return false;
}

bool is_turn_or_change(Maneuver m) {
  return m == Maneuver::kTurnLeft || m == Maneuver::kTurnRight || m == Maneuver::kTurnAny ||
         m == Maneuver::kChangeLeft || m == Maneuver::kChangeRight || m == Maneuver::kChangeAny;
}

bool is_rel(const Item& x, Rel r) {
  return x.type == ItemType::kEvent && x.e.kind == Ev::kRel && static_cast<Rel>(x.e.ival) == r;
}

class Attacher {
 public:
  Attacher(Description& d, std::vector<Clause>& clauses, bool possessive_ego)
      : d_(d), clauses_(clauses), possessive_ego_(possessive_ego) {}

  void run() {
    invert_passives(clauses_);
    decide_ego_naming();
    std::vector<int> prev_subject;
    for (size_t ci = 0; ci < clauses_.size(); ++ci) {
      Clause& c = clauses_[ci];
      std::vector<int> inherited = prev_subject;
      if (c.start == 2 && !last_mention_.empty()) inherited = last_mention_;
      prev_clause_subject_ = prev_subject;
      std::vector<int> subject = attach_clause(c, inherited);
      if (c.ego_passive) subject = last_subject_single_ = {kEgo};
      if (!subject.empty()) prev_subject = subject;
    }
    merge_queue_restatements(queue_ahead_, Rel::kAhead);
    merge_queue_restatements(queue_behind_, Rel::kBehind);
  }

 private:
  Description& d_;
  std::vector<Clause>& clauses_;
  std::vector<int> last_mention_;  // entities of the last mention
  std::vector<int> last_group_;    // the last plural mention
  std::vector<int> share_pool_;    // the members of a group not yet given to its parts ("two ... and two ...")
  std::vector<int> recency_;       // entity indices, most recent last
  int next_group_ = 0;
  bool ego_candidate_open_ = false;
  bool possessive_ego_ = false;    // "our lane", "my car": the text speaks as the ego
  bool first_person_ego_ = false;  // the ego is "we" / "I" / "us" / "our car"
  std::vector<int> prev_clause_subject_;

  std::vector<int> queue_ahead_, queue_behind_;  // the vehicles a queue position made (queue_vehicles)

  // "We are third in line ..., with two cars ahead of us and one behind": vehicles the text names later at the
  // place of those a queue position made (ahead of / behind the ego, in its lane or no lane given, no other
  // reference) are those vehicles, not more: as many of the made ones are dropped (none when the text names
  // more than were made, or when anything refers to a made one).
  void merge_queue_restatements(const std::vector<int>& made, Rel rel) {
    if (made.empty()) return;
    const int first_after = *std::max_element(made.begin(), made.end()) + 1;
    std::vector<int> named;
    for (int e = first_after; e < static_cast<int>(d_.entities.size()); ++e) {
      const Entity& x = d_.entities[static_cast<size_t>(e)];
      if (x.rel == rel && x.ref == kEgo && (!x.lane_offset || *x.lane_offset == 0) && !x.opposite_lane &&
          !x.beside_unknown_side && x.number == 0)
        named.push_back(e);
    }
    if (named.empty() || named.size() > made.size()) return;
    const auto refers = [&](int t) {
      for (const Entity& x : d_.entities)
        if ((x.ref == t && x.rel != Rel::kNone) || (x.end_ref == t && x.end_rel != Rel::kNone) || x.faster_than == t ||
            x.slower_than == t || x.same_speed_as == t)
          return true;
      for (const InteractionMention& im : d_.interactions)
        if (im.actor == t || im.other == t) return true;
      return false;
    };
    for (int t : made)
      if (refers(t)) return;
    std::vector<int> drop(made.end() - static_cast<long>(named.size()), made.end());
    std::sort(drop.rbegin(), drop.rend());
    for (int t : drop) {
      d_.entities.erase(d_.entities.begin() + t);
      const auto shift = [t](int& r) {
        if (r > t) --r;
      };
      for (Entity& x : d_.entities) {
        shift(x.ref);
        shift(x.end_ref);
        shift(x.faster_than);
        shift(x.slower_than);
        shift(x.same_speed_as);
      }
      for (InteractionMention& im : d_.interactions) {
        shift(im.actor);
        shift(im.other);
      }
    }
    d_.notes.push_back(
        format("the %zu vehicle(s) named %s the ego are of its queue: dropped as many of those its "
               "place made",
               named.size(), rel == Rel::kAhead ? "ahead of" : "behind"));
  }

  void decide_ego_naming() {
    for (size_t ci = 0; ci < clauses_.size(); ++ci) {
      for (const Item& it : clauses_[ci].items) {
        if (it.type != ItemType::kMention) continue;
        if (it.m.pron == Pron::kEgo || it.m.number == 1) d_.ego_named = true;
        // "we", "I", "us": the text speaks as the ego ("our car", "our AV" are names like "the ego").
        const std::string first = it.m.phrase.substr(0, it.m.phrase.find(' '));
        if (it.m.pron == Pron::kEgo &&
            (first == "we" || first == "us" || first == "i" || first == "me" || first == "ours" || first == "mine" ||
             first == "myself" || first == "ourselves" || first == "both")) {
          first_person_ego_ = true;
        }
      }
    }
    if (possessive_ego_) d_.ego_named = true;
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
    // "A van and a truck approach ...": a joined subject of new vehicles is not the ego and another.
    if (idx + 2 < c.items.size() && c.items[idx + 1].type == ItemType::kAnd &&
        c.items[idx + 2].type == ItemType::kMention && c.items[idx + 2].m.pron == Pron::kNone) {
      return false;
    }
    for (const Event& e : m.modifiers) {
      if (e.kind == Ev::kRel || e.kind == Ev::kHeading || e.kind == Ev::kInteraction) return false;
    }
    // A placement in this clause with no reference of its own ("a truck ahead slows down").
    for (size_t k = idx + 1; k < c.items.size(); ++k) {
      const Item& it = c.items[k];
      if (it.type == ItemType::kMention) break;
      if (it.type == ItemType::kEvent &&
          ((it.e.kind == Ev::kRel &&
            !(it.e.wants_object && k + 1 < c.items.size() && c.items[k + 1].type == ItemType::kMention)) ||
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
    // "Four cars wait ahead of us: two in our lane and two in the left lane": the parts of the group.
    if (m.share) {
      if (share_pool_.empty()) {
        share_pool_ = last_group_;
        share_pool_.erase(std::remove(share_pool_.begin(), share_pool_.end(), kEgo), share_pool_.end());
        if (static_cast<int>(share_pool_.size()) != m.share_of) share_pool_.clear();
      }
      if (static_cast<int>(share_pool_.size()) >= m.count) {
        out.assign(share_pool_.begin(), share_pool_.begin() + m.count);
        share_pool_.erase(share_pool_.begin(), share_pool_.begin() + m.count);
        note(format("'%s' read as %d of the vehicles named before it", m.phrase.c_str(), m.count));
        return out;
      }
      share_pool_.clear();
    }
    switch (m.pron) {
      case Pron::kEgo:
        out = {kEgo};
        if (m.joins_group != 0 && !last_group_.empty()) {  // "plus us at the back": the group's queue, and its action
          const Entity src = d_.entities[static_cast<size_t>(last_group_.front())];
          Entity& ego = d_.entities[kEgo];
          for (int x : last_group_) {
            if (x == kEgo) continue;
            Entity& a = d_.entities[static_cast<size_t>(x)];
            a.rel = m.joins_group > 0 ? Rel::kAhead : Rel::kBehind;
            a.ref = kEgo;
            a.lane_offset = 0;
          }
          if (ego.trend == Trend::kUnknown) ego.trend = src.trend;
          if (ego.maneuver == Maneuver::kUnknown) ego.maneuver = src.maneuver;
          ego.moves = ego.moves || src.moves;
          note(format("'%s': the ego at the %s of the group named before (%s)", m.phrase.c_str(),
                      m.joins_group > 0 ? "back" : "front", src.label.c_str()));
        }
        if (m.plural) {  // "we both": the ego and the vehicle mentioned last
          for (auto it = recency_.rbegin(); it != recency_.rend(); ++it) {
            if (*it != kEgo) {
              out.push_back(*it);
              break;
            }
          }
        }
        if (d_.entities[kEgo].label.empty()) d_.entities[kEgo].label = m.phrase;
        ego_candidate_open_ = false;
        return out;
      case Pron::kIt: {
        if (have_mode && !subject.empty()) return {subject.front()};
        // "I'm behind a truck; it slows down": when the ego speaks as I / we, "it" is another vehicle.
        const bool first_person_subject =
            last_subject_single_.size() == 1 && last_subject_single_[0] == kEgo && first_person_ego_;
        // "The ego cannot merge because a van is beside it, so it brakes": after a cause, "so it" is the
        // subject the cause explains, not the cause's own subject.
        if (!as_object && c.opener == "so" && !before_cause_subject_.empty()) return before_cause_subject_;
        if (!as_object && !last_subject_single_.empty() && !first_person_subject) return last_subject_single_;
        // "They all move off, and so does it": "it" is none of the group the clause before was about.
        std::vector<int> skip = subject;
        if (prev_clause_subject_.size() > 1)
          skip.insert(skip.end(), prev_clause_subject_.begin(), prev_clause_subject_.end());
        const auto free = [&](int e) { return std::find(skip.begin(), skip.end(), e) == skip.end(); };
        if (first_person_ego_) {
          for (auto it = recency_.rbegin(); it != recency_.rend(); ++it) {
            if (*it != kEgo && free(*it)) return {*it};
          }
        }
        for (auto it = recency_.rbegin(); it != recency_.rend(); ++it) {
          if (free(*it)) return {*it};
        }
        for (auto it = recency_.rbegin(); it != recency_.rend(); ++it) {
          if (std::find(subject.begin(), subject.end(), *it) == subject.end()) return {*it};
        }
        return {kEgo};
      }
      case Pron::kAll:
        for (size_t e = 0; e < d_.entities.size(); ++e) out.push_back(static_cast<int>(e));
        return out;
      case Pron::kThey:
        if (m.member != 0 && !last_group_.empty()) {  // "the first of them", "the last of them"
          std::vector<int> g = last_group_;
          g.erase(std::remove(g.begin(), g.end(), kEgo), g.end());
          std::stable_sort(g.begin(), g.end(), [&](int a, int b) {
            return d_.entities[static_cast<size_t>(a)].group_rank < d_.entities[static_cast<size_t>(b)].group_rank;
          });
          if (!g.empty() && (m.member < 0 || m.member <= static_cast<int>(g.size())))
            return {m.member < 0 ? g.back() : g[static_cast<size_t>(m.member - 1)]};
        }
        if (!last_group_.empty()) return last_group_;
        for (size_t e = 1; e < d_.entities.size(); ++e) out.push_back(static_cast<int>(e));
        return out.empty() ? std::vector<int>{kEgo} : out;
      case Pron::kFormer:
      case Pron::kLatter: {
        // The last two vehicles named (in the order they were first named), the ego not among them.
        std::vector<int> named;
        for (size_t e = 1; e < d_.entities.size(); ++e) named.push_back(static_cast<int>(e));
        if (named.empty()) return {kEgo};
        if (named.size() == 1) return {named.back()};
        return {m.pron == Pron::kLatter ? named.back() : named[named.size() - 2]};
      }
      case Pron::kNone:
        break;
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
        // "a pickup truck ... the pickup": a noun of the first mention's compound names it too.
        const bool compound =
            *it != kEgo && m.noun != "car" && m.noun != "vehicle" && m.noun != "one" && names_word(e.label, m.noun);
        if (!noun_matches(m.noun, e.noun) && !compound) continue;
        if (m.bare_name && *it == kEgo) continue;  // "lead vehicle brakes": another vehicle
        // "(the ego drives behind) the lead / following vehicle": named by its place, never the ego.
        if (*it == kEgo &&
            std::any_of(m.modifiers.begin(), m.modifiers.end(), [](const Event& x) { return x.kind == Ev::kRel; }))
          continue;
        // "the ego follows the vehicle ahead", "the test car drives behind the lead vehicle": the object
        // of the subject's verb is another vehicle than the subject.
        // (Not "our car", "my vehicle": the ego's own.)
        if (as_object && m.phrase.rfind("the ", 0) == 0 &&
            std::find(subject.begin(), subject.end(), *it) != subject.end())
          continue;
        bool adj_ok = true;
        for (const auto& a : m.adjectives) {
          if (std::find(e.adjectives.begin(), e.adjectives.end(), a) == e.adjectives.end()) adj_ok = false;
        }
        if (!adj_ok) continue;
        if (m.other && (std::find(subject.begin(), subject.end(), *it) != subject.end() || *it == kEgo)) continue;
        cands.push_back(*it);
      }
      // "the others", "the other two": the last group but the vehicles just singled out of it.
      if (m.other && m.plural && !last_group_.empty()) {
        std::vector<int> rest;
        for (int e : last_group_) {
          if (e != kEgo && std::find(subject.begin(), subject.end(), e) == subject.end() &&
              std::find(prev_clause_subject_.begin(), prev_clause_subject_.end(), e) == prev_clause_subject_.end())
            rest.push_back(e);
        }
        if (!rest.empty() && rest.size() < last_group_.size() &&
            (!m.count_given || static_cast<int>(rest.size()) == m.count))
          return rest;
      }
      // "all three", "the two trucks", "both cars": a group of that size named before, else the vehicles
      // named last (the ego among them for "all three" after "we follow a van, which follows a bus").
      if (m.plural && m.count_given && m.count >= 2 && !m.other) {
        const size_t want = static_cast<size_t>(m.count);
        if (last_group_.size() == want &&
            noun_matches(m.noun, d_.entities[static_cast<size_t>(last_group_.back())].noun))
          return last_group_;
        std::vector<int> recent;
        for (auto it = recency_.rbegin(); it != recency_.rend() && recent.size() < want; ++it) {
          if (*it == kEgo && !m.group_ref) continue;
          const Entity& e = d_.entities[static_cast<size_t>(*it)];
          const bool ok = *it == kEgo ? (m.noun == "vehicle" || m.noun == "one" || m.noun == "car" ||
                                         (!e.noun.empty() && noun_matches(m.noun, e.noun)))
                                      : noun_matches(m.noun, e.noun);
          if (ok) recent.push_back(*it);
        }
        if (recent.size() == want) {
          std::sort(recent.begin(), recent.end());
          note(format("'%s' read as the %d vehicles named before", m.phrase.c_str(), m.count));
          return recent;
        }
      }
      if (m.plural) {
        // "the cars", "both trucks": the last group of that noun, else all of them.
        if (!last_group_.empty() && noun_matches(m.noun, d_.entities[static_cast<size_t>(last_group_[0])].noun)) {
          return last_group_;
        }
        std::vector<int> all;
        for (int e : cands)
          if (e != kEgo) all.push_back(e);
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
    int count = m.count <= 0 ? 2 : m.count;
    if (m.includes_ego) {
      // "four cars, including ours": the ego and three others.
      count -= 1;
      out.push_back(kEgo);
      ego_candidate_open_ = false;
      d_.ego_named = true;
      d_.notes.push_back(format("'%s': %d vehicles, the ego one of them", m.phrase.c_str(), count + 1));
    }
    const int group = count > 1 ? next_group_++ : -1;
    for (int r = 0; r < count; ++r) {
      const int e = create(m, r, count);
      Entity& en = d_.entities[static_cast<size_t>(e)];
      en.group = group;
      en.group_rank = r;
      en.in_group_with_ego = m.includes_ego;
      if (m.ego_in_group != 0) {  // "ours at the back": the others ahead of the ego, in its lane
        en.rel = m.ego_in_group > 0 ? Rel::kAhead : Rel::kBehind;
        en.ref = kEgo;
        en.lane_offset = 0;
      }
      out.push_back(e);
      touch(e);
    }
    return out;
  }

  std::vector<int> last_subject_single_;
  std::vector<int> before_cause_subject_;  ///< the single subject before a "because / since" clause

  /// Is the mention at item k followed by a verb of its own (a manoeuvre, interaction, trend or stop)?
  /// Only for "it", "they" and a new vehicle ("the ego to pass" after "waits for" is an object).
  static bool acts_next(const Clause& c, size_t k) {
    const Mention& m = c.items[k].m;
    if (!(m.pron == Pron::kIt || m.pron == Pron::kThey || (m.indefinite && m.pron == Pron::kNone))) return false;
    if (k + 1 >= c.items.size() || c.items[k + 1].type != ItemType::kEvent) return false;
    const Ev kind = c.items[k + 1].e.kind;
    return kind == Ev::kManeuver || kind == Ev::kInteraction || kind == Ev::kTrend || kind == Ev::kStopVerb;
  }

  /// "a car on each side", "every vehicle around us - four of them": the vehicles `ents` name are
  /// `n`; copies of the last one are added (the ego is never copied).
  std::vector<int> grow_group(std::vector<int> ents, int n) {
    if (ents.empty() || ents.back() == kEgo || static_cast<int>(ents.size()) >= n || n > 32) return ents;
    int group = d_.entities[static_cast<size_t>(ents.back())].group;
    if (group < 0) group = next_group_++;
    for (size_t r = 0; r < ents.size(); ++r) {
      Entity& x = d_.entities[static_cast<size_t>(ents[r])];
      x.group = group;
      x.group_rank = static_cast<int>(r);
    }
    const Entity src = d_.entities[static_cast<size_t>(ents.back())];
    d_.notes.push_back(format("'%s' read as %d vehicles", src.label.c_str(), n));
    while (static_cast<int>(ents.size()) < n) {
      Entity x = src;
      x.number = 0;
      x.group_rank = static_cast<int>(ents.size());
      x.label = format("%s %d of '%s'", src.noun.c_str(), x.group_rank + 1, src.label.c_str());
      d_.entities.push_back(x);
      ents.push_back(static_cast<int>(d_.entities.size()) - 1);
      touch(ents.back());
    }
    last_group_ = ents;
    return ents;
  }

  void apply(const Event& e, const std::vector<int>& targets, const std::vector<int>& object, bool& negate,
             const std::vector<int>& subject) {
    auto ents = [&](int i) -> Entity& { return d_.entities[static_cast<size_t>(i)]; };
    const int obj = object.empty() ? -1 : object.front();
    switch (e.kind) {
      case Ev::kMapIntersection:
        d_.map.intersection = true;
        if (e.ival) d_.map.arms = e.ival;
        if (e.distance_m) d_.map.intersection_distance_m = e.distance_m;
        for (int t : targets) {
          ents(t).at_intersection = true;
          if (e.mode == 1 && t == kEgo) d_.map.ego_at_line = true;  // "at the stop line"
        }
        return;
      case Ev::kMapNoIntersection:
        d_.map.no_intersection = true;
        return;
      case Ev::kMapHighway:
        d_.map.highway = true;
        d_.map.motorway = d_.map.motorway || e.ival == 1;
        return;
      case Ev::kMapOneWay:
        d_.map.one_way = true;
        return;
      case Ev::kMapTwoWay:
        d_.map.two_way = true;
        return;
      case Ev::kMapStraightRoad:
        d_.map.straight_road = true;
        return;
      case Ev::kMapJam:
        d_.map.jam = true;
        return;
      case Ev::kMapLanes: {
        // "two eastbound lanes": the ego's direction, unless the ego (or the lanes named first) head
        // the other way.
        if (e.word == "compass" && e.mode == kLanesSame) {
          const std::optional<double> ref =
              d_.entities.empty() || !d_.entities[0].compass_rad ? lane_compass_ : d_.entities[0].compass_rad;
          if (!ref) lane_compass_ = e.dval;
          if (ref && std::cos(e.dval - *ref) < -0.5) {
            d_.map.opposite_lanes = e.ival;
            return;
          }
        }
        switch (e.mode) {
          case kLanesEach:
            d_.map.same_lanes = d_.map.opposite_lanes = e.ival;
            break;
          case kLanesSame:
            d_.map.same_lanes = e.ival;
            break;
          case kLanesOpposite:
            d_.map.opposite_lanes = e.ival;
            break;
          case kLanesCross:
            if (e.word == "up" || e.word == "down") {
              (e.word == "up" ? d_.map.up_lanes : d_.map.down_lanes) = e.ival;
              d_.map.intersection = true;
              break;
            }
            d_.map.cross_lanes = e.ival;
            break;
          case kLanesMulti:
            if (!d_.map.same_lanes) d_.map.same_lanes = 2;
            break;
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
      case Ev::kEachSide:
        // "two cars, one on each side": alternate sides within the group ("a car on each side of us": beside).
        for (size_t r = 0; r < targets.size(); ++r) {
          Entity& x = ents(targets[r]);
          x.side_hint = r % 2 == 0 ? +1 : -1;
          if (e.mode == 2 && targets[r] != kEgo) x.lane_offset = x.side_hint;  // "one in each neighbouring lane"
          if (e.mode == 1 && e.phrase.rfind("from", 0) != 0 && x.rel == Rel::kNone && x.heading == Heading::kUnknown &&
              targets[r] != kEgo) {
            x.rel = Rel::kBeside;
            x.ref = kEgo;
          }
        }
        return;
      case Ev::kEgoRed:
        d_.map.ego_red_light = true;
        d_.map.intersection = true;
        return;
      case Ev::kQueuePos:
        d_.map.queue_position = e.ival;
        if (e.dval > 0) d_.map.queue_length = static_cast<int>(e.dval);
        d_.map.intersection = d_.map.intersection || e.mode == 1;
        if (!d_.map.queue_in_text && std::find(targets.begin(), targets.end(), kEgo) != targets.end()) queue_vehicles();
        return;
      case Ev::kLaneDrop:
        d_.map.ramp_side = e.ival;
        return;
      case Ev::kRampSide:
        d_.map.ramp_side = e.ival;
        for (int t : targets) ents(t).ramp_side = e.ival;
        return;
      case Ev::kSameAction: {
        if (e.mode == 1) {  // "follows us into the new lane": the followed vehicle's lane change too
          for (int t : targets) ents(t).copies_lane_change = true;
          return;
        }
        // "so do I", "... too", "does the same": the previous subject's action.
        if (prev_clause_subject_.empty()) return;
        const Entity src = ents(prev_clause_subject_.front());
        for (int t : targets) {
          if (std::find(prev_clause_subject_.begin(), prev_clause_subject_.end(), t) != prev_clause_subject_.end())
            continue;
          Entity& a = ents(t);
          if (src.trend != Trend::kUnknown && a.trend == Trend::kUnknown) a.trend = src.trend;
          if (src.maneuver != Maneuver::kUnknown && a.maneuver == Maneuver::kUnknown) a.maneuver = src.maneuver;
          if (src.speed_class != SpeedClass::kUnknown && a.speed_class == SpeedClass::kUnknown)
            a.speed_class = src.speed_class;
          if (src.speed_mps && !a.speed_mps) a.speed_mps = src.speed_mps;  // "We're doing 60 km/h. So is the van."
        }
        return;
      }
      default:
        break;
    }
    if (e.kind == Ev::kNegate) {
      negate = true;
      return;
    }
    for (int t : targets) {
      Entity& a = ents(t);
      switch (e.kind) {
        case Ev::kManeuver: {
          auto m = static_cast<Maneuver>(e.ival);
          // "moves left onto the slip road to leave the motorway": an exit with no side keeps the lane change
          // the vehicle has.
          if (e.word == "ramp?" && (a.maneuver == Maneuver::kChangeLeft || a.maneuver == Maneuver::kChangeRight)) {
            m = a.maneuver;
          }
          if ((e.word == "ramp" || e.word == "ramp?") && t == kEgo && !negate)
            d_.map.ego_exit_ramp_side = m == Maneuver::kChangeLeft ? 1 : -1;
          if (negate) {
            if (m == Maneuver::kStationary) {
              a.moves = true;
            } else {
              d_.notes.push_back(format("'not %s': %s keeps going straight", e.phrase.c_str(), a.label.c_str()));
              a.maneuver = Maneuver::kStraight;
            }
            break;
          }
          // "decelerates until it stands still", "slows down until it is stationary": a standstill after
          // a deceleration is a stop that follows motion (as "slows down and stops").
          if (m == Maneuver::kStationary && a.trend == Trend::kSlowDown && e.phrase.rfind("wait", 0) != 0 &&
              a.maneuver == Maneuver::kUnknown) {
            a.trend = Trend::kStopping;
            break;
          }
          if (m == Maneuver::kStationary && e.mode == 1 && is_turn_or_change(a.maneuver)) {
            a.proceeds_after = true;  // "turns left ...; it waits for them to pass first": waits, then turns
            break;
          }
          if (m == Maneuver::kStationary && a.maneuver != Maneuver::kUnknown && a.maneuver != Maneuver::kStationary &&
              a.maneuver != Maneuver::kStraight) {
            break;  // "turns left and waits": the turn is the action; the wait shows in the speeds
          }
          // "It turns right. Before it turns, ...": a turn or lane change with no side names the one the
          // vehicle already has; it does not replace its side.
          if ((m == Maneuver::kTurnAny && (a.maneuver == Maneuver::kTurnLeft || a.maneuver == Maneuver::kTurnRight)) ||
              (m == Maneuver::kChangeAny &&
               (a.maneuver == Maneuver::kChangeLeft || a.maneuver == Maneuver::kChangeRight))) {
            break;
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
          } else if (a.trend == Trend::kSlowDown || a.trend == Trend::kSuddenBrake || a.trend == Trend::kStopping ||
                     a.speed_mps || a.moves ||
                     (a.maneuver != Maneuver::kUnknown && a.maneuver != Maneuver::kStationary)) {
            if (a.trend != Trend::kSuddenBrake) a.trend = Trend::kStopping;
          } else if (a.maneuver == Maneuver::kUnknown) {
            a.maneuver = Maneuver::kStationary;
          }
          break;
        case Ev::kTrend: {
          if (negate) break;
          auto tr = static_cast<Trend>(e.ival);
          // "a coach doing 25 km/h pulls away (from us)": moving at a stated speed, not stopped, it draws
          // away, a speed-up from that speed (not a start from rest).
          if (tr == Trend::kFromRest && a.speed_mps && *a.speed_mps > 0.5 && a.maneuver != Maneuver::kStationary &&
              a.trend != Trend::kStopping && a.trend != Trend::kSuddenBrake)
            tr = Trend::kSpeedUp;
          if (a.maneuver == Maneuver::kStationary && tr != Trend::kConstant) a.maneuver = Maneuver::kUnknown;
          // "speeds up from a standstill": the speed-up starts at rest.
          if (a.trend == Trend::kUnknown || tr == Trend::kStopping || tr == Trend::kSuddenBrake ||
              a.trend == Trend::kConstant || (tr == Trend::kFromRest && a.trend == Trend::kSpeedUp)) {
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
          if (e.mode == kSpeedOfEgo) {  // "twice our speed of 30 km/h": the ego's
            ents(kEgo).speed_mps = e.dval;
            ents(kEgo).moves = ents(kEgo).moves || e.dval > 0;
            break;
          }
          a.speed_mps = e.dval;
          a.moves = a.moves || e.dval > 0;
          break;
        case Ev::kFinalSpeed:
          a.final_speed_mps = e.dval;
          break;
        case Ev::kFasterThan:
          a.faster_than = obj >= 0 ? obj : (t == kEgo ? -1 : kEgo);
          if (e.dval > 0) a.speed_delta_mps = e.dval;
          break;
        case Ev::kSlowerThan:
          a.slower_than = obj >= 0 ? obj : (t == kEgo ? -1 : kEgo);
          if (e.dval > 0) a.speed_delta_mps = e.dval;
          break;
        case Ev::kSameSpeedAs:
          if (e.dval > 0 && t != kEgo) {  // "twice our speed", "half its speed"
            a.speed_factor = e.dval;
            if (e.mode == kSpeedOfEgo) {
              a.same_speed_as = kEgo;
              break;
            }
          }
          if (obj >= 0) {
            a.same_speed_as = obj;
          } else if (t == kEgo && !last_mention_.empty() && last_mention_.front() != kEgo) {
            // "with a van ahead at the same speed": the van drives at the ego's speed.
            for (int o : last_mention_) ents(o).same_speed_as = kEgo;
          } else {
            for (auto it = recency_.rbegin(); it != recency_.rend(); ++it) {
              if (*it != t) {
                a.same_speed_as = *it;  // "we match its speed"
                break;
              }
            }
          }
          break;
        case Ev::kRel: {
          const Rel r = static_cast<Rel>(e.ival);
          if (r == Rel::kNone) break;  // "around us": near, no side (the planner places it)
          int ref = obj >= 0 ? obj : (have_ref_ >= 0 ? have_ref_ : kEgo);
          // "keeps pace with the sedan in front of it": "it" is not the sedan itself but the subject.
          if (t == ref && subject.size() == 1 && subject[0] != t) ref = subject[0];
          if (t == ref) break;
          if (e.mode == kRelFinal) {  // "ends up in front of it": not where it starts
            a.end_rel = r;
            a.end_ref = ref;
            break;
          }
          if (t == kEgo) {
            if (obj < 0) break;  // "the ego drives ahead": nothing to place
            for (int o : object) {
              Entity& b = ents(o);
              if (r == Rel::kBeside && b.rel != Rel::kNone) continue;  // "next to it": its side is already known
              b.rel = inverse(r);
              b.ref = kEgo;
              if (e.distance_m) b.distance_m = e.distance_m;
              b.close = b.close || e.close;
              b.far = b.far || e.far;
            }
            break;
          }
          if (r == Rel::kBeside && a.rel != Rel::kNone && a.ref == ref) break;
          // "a car on the cross street to our right turns ... ahead of us", "a truck on our left, 20 m
          // ahead": the side stays, with ahead / behind a diagonal.
          if ((r == Rel::kAhead || r == Rel::kBehind) && a.ref == ref &&
              (a.rel == Rel::kLeft || a.rel == Rel::kRight)) {
            const bool left = a.rel == Rel::kLeft;
            a.rel = r == Rel::kAhead ? (left ? Rel::kFrontLeft : Rel::kFrontRight)
                                     : (left ? Rel::kBackLeft : Rel::kBackRight);
            if (e.distance_m) a.distance_m = e.distance_m;
            a.close = a.close || e.close;
            a.far = a.far || e.far;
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
        case Ev::kClose:
          a.close = true;
          break;
        case Ev::kFar:
          a.far = true;
          break;
        case Ev::kLane:
          // "(it changes lanes ...) After that it stays in the left lane": the lane it ends in, not where
          // it starts.
          if (e.word == "stay" && (a.maneuver == Maneuver::kChangeLeft || a.maneuver == Maneuver::kChangeRight ||
                                   a.maneuver == Maneuver::kChangeAny))
            break;
          if (e.word == "target") {  // "moves into lane 2": where its lane change ends
            a.target_lane_number = e.ival;
            a.target_lane_from_left = e.mode == kLaneFromLeft;
            break;
          }
          // "we and the truck ahead are both in the right lane", "all three are in lane 2": the others in the
          // ego's lane.
          if (t != kEgo && targets.size() > 1 && std::find(targets.begin(), targets.end(), kEgo) != targets.end() &&
              (e.mode == kLaneOffset || e.mode == kLaneWord || e.mode == kLaneAbs || e.mode == kLaneFromLeft)) {
            a.lane_offset = 0;
            break;
          }
          if (t == kEgo) {
            switch (e.mode) {
              case kLaneOffset:
                d_.map.ego_lane_word = e.ival > 0 ? "leftmost" : "rightmost";
                d_.map.ego_lane_side_stated = true;
                break;
              case kLaneAbs:
                d_.map.ego_lane = e.ival;
                break;
              case kLaneFromLeft:
                d_.map.ego_lane_from_left = e.ival;
                break;
              case kLaneWord:
                d_.map.ego_lane_word = e.word;
                break;
              case kLaneOpposite:
                d_.notes.push_back(
                    "the ego in the opposite lane: the codes put the ego's own direction first; ignored");
                break;
              default:
                break;
            }
          } else {
            switch (e.mode) {
              case kLaneOffset:
                a.lane_offset = e.ival;
                break;
              case kLaneBesideUnknown:
                a.beside_unknown_side = true;
                break;
              case kLaneSame:
                a.lane_offset = 0;
                break;
              case kLaneOpposite:
                a.opposite_lane = true;
                if (a.heading == Heading::kUnknown) a.heading = Heading::kOpposite;
                break;
              case kLaneWord:
                if (e.word == "leftmost") a.lane_offset = kOutermostLeftLane;
                if (e.word == "rightmost") a.lane_offset = kOutermostRightLane;
                break;
              case kLaneAbs:
              case kLaneFromLeft:
                // Read against the ego's numbered lane after the text (parse_description); noted there
                // when the ego's lane has no number.
                a.lane_number = e.ival;
                a.lane_number_from_left = e.mode == kLaneFromLeft;
                a.lane_number_phrase = e.phrase;
                break;
              default:
                break;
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
        case Ev::kSideFrom:
          a.side_from = e.ival;
          if (e.mode == 2) a.on_ramp = true;
          if (e.mode == 1 || (a.on_ramp && e.mode == 0)) a.ramp_side = e.ival;  // on a ramp on that side
          break;
        case Ev::kCompass:
          a.compass_rad = e.dval;
          break;
        case Ev::kSignalSide:
          a.signal_side = e.ival;
          break;
        case Ev::kInteraction: {
          // "Following a motorbike ..., we both go straight": the object does not act on itself.
          if (std::find(object.begin(), object.end(), t) != object.end()) break;
          if (negate) {
            d_.notes.push_back(format("'not %s': ignored", e.phrase.c_str()));
            break;
          }
          InteractionMention im;
          int obj_override = -1;
          im.kind = static_cast<Interaction>(e.ival);
          im.phrase = e.phrase;
          im.behind = e.mode == 1 || e.merge_behind;
          if (e.mode == 10) im.side = +1;
          if (e.mode == 11) im.side = -1;
          // "merges left into ...": the direction of the move; for another vehicle the side it comes
          // from is the other one.
          if (e.mode == 20 || e.mode == 21) im.side = (e.mode == 20 ? 1 : -1) * (t == kEgo || e.passive ? 1 : -1);
          if ((e.mode == 20 || e.mode == 21) && !e.passive) im.move_dir = e.mode == 20 ? 1 : -1;
          // "moves left into our lane": the vehicle merged next to is the ego.
          if ((e.mode == 20 || e.mode == 21) && e.word == "ego lane" && obj < 0 && t != kEgo && !e.passive)
            obj_override = kEgo;
          if (e.mode == 2) {  // merging onto a road: from the side of its ramp (default: the right)
            im.onto_road = true;
            im.side = a.ramp_side != 0 ? a.ramp_side : a.side_from != 0 ? a.side_from : -1;
          }
          if (e.passive && e.no_agent && object.empty()) {
            im.actor = t;
            im.no_agent = true;  // the planner picks who acts on t
            d_.interactions.push_back(im);
          } else if (e.passive) {
            for (int o : object) {
              InteractionMention p = im;
              p.actor = o;
              p.other = t;
              d_.interactions.push_back(p);
            }
          } else {
            im.actor = t;
            im.other = obj_override >= 0 ? obj_override : obj;
            if (e.mode == 3 && obj < 0 && t != kEgo) im.other = kEgo;  // "moves into our lane"
            // "yields to two cars", "overtakes three parked cars": one interaction per vehicle.
            if (object.size() > 1 && (im.kind == Interaction::kYield || im.kind == Interaction::kOvertake)) {
              for (int o : object) {
                InteractionMention p = im;
                p.other = o;
                d_.interactions.push_back(p);
              }
            } else {
              d_.interactions.push_back(im);
            }
            if (e.mode == 2 && im.kind == Interaction::kMerge && a.side_from == 0) a.side_from = im.side;
          }
          if (im.kind == Interaction::kCross && t != kEgo && a.heading == Heading::kUnknown)
            a.heading = Heading::kCrossing;
          break;
        }
        case Ev::kMoves:
          // "nobody is moving", "none of them moves", "no car drives on": a negated motion is a standstill.
          if (negate && !e.wants_object && (a.maneuver == Maneuver::kUnknown || a.maneuver == Maneuver::kStraight)) {
            a.maneuver = Maneuver::kStationary;
            break;
          }
          if (a.maneuver == Maneuver::kStationary && !negate) a.proceeds_after = true;
          a.moves = true;
          break;
        case Ev::kReturnLane:
          a.returns_to_lane = true;
          break;
        case Ev::kCause:
          break;
        case Ev::kFor:
          if (obj >= 0 &&
              (a.maneuver == Maneuver::kStationary || a.trend == Trend::kStopping || a.trend == Trend::kSlowDown)) {
            InteractionMention im;
            im.kind = Interaction::kYield;
            im.actor = t;
            im.other = obj;
            if (e.mode == 3 && obj < 0 && t != kEgo) im.other = kEgo;  // "moves into our lane"
            im.phrase = "for";
            d_.interactions.push_back(im);
          }
          break;
        case Ev::kAtIntersection:
          a.at_intersection = true;
          d_.map.intersection = true;
          if (e.distance_m) d_.map.intersection_distance_m = e.distance_m;
          break;
        default:
          break;
      }
    }
    if (e.kind == Ev::kManeuver || e.kind == Ev::kTrend || e.kind == Ev::kInteraction || e.kind == Ev::kStopVerb) {
      negate = false;
    }
    (void)subject;
  }

  /// "We're fourth in the queue", "third of five cars": the vehicles of the ego's queue ahead of and behind
  /// it, in its lane, as vehicles the text can name afterwards ("the three cars in front of it", "the queue
  /// moves off").
  void queue_vehicles() {
    const MapRequest& m = d_.map;
    d_.map.queue_in_text = true;
    const auto add = [&](int k, Rel rel, int group, int rank, int count) {
      Mention q;
      q.noun = "car";
      q.phrase = format("vehicle %d of the queue %s the ego", k, rel == Rel::kAhead ? "ahead of" : "behind");
      const int e = create(q, 0, 1);
      Entity& x = d_.entities[static_cast<size_t>(e)];
      x.rel = rel;
      x.ref = kEgo;
      x.lane_offset = 0;
      x.group = count > 1 ? group : -1;
      x.group_rank = rank;
      touch(e);
      return e;
    };
    std::vector<int> ahead, behind;
    if (m.queue_position > 1) {
      const int g = next_group_++;
      for (int k = 1; k < m.queue_position; ++k) ahead.push_back(add(k, Rel::kAhead, g, k - 1, m.queue_position - 1));
      d_.notes.push_back(
          format("the ego is car %d of a queue: %d ahead of it", m.queue_position, m.queue_position - 1));
    }
    if (m.queue_position >= 1 && m.queue_length > m.queue_position) {
      const int g = next_group_++;
      for (int k = m.queue_position + 1; k <= m.queue_length; ++k)
        behind.push_back(add(k, Rel::kBehind, g, k - m.queue_position - 1, m.queue_length - m.queue_position));
      d_.notes.push_back(format("the ego is car %d of a queue of %d: %d behind it", m.queue_position, m.queue_length,
                                m.queue_length - m.queue_position));
    }
    if (ahead.size() > 1) last_group_ = ahead;
    queue_ahead_ = ahead;
    queue_behind_ = behind;
  }

  void unsupported(const Event& e) {
    if (e.word == "non-vehicle") {
      d_.not_understood.push_back(e.phrase + " (not a vehicle: the codes describe vehicles only)");
    } else if (e.word == "u-turn") {
      d_.not_understood.push_back(e.phrase + " (no trajectory type for a U-turn: coded as the turn it starts with)");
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
  std::optional<double> lane_compass_;  ///< the heading of the first lanes named by compass

 public:
  const std::vector<int>& plain_lanes() const { return plain_lanes_; }

 private:
  // "joins the back of a queue that stands": a vehicle with no motion of its own comes up behind it and stops.
  void join_standing_group(const std::vector<int>& who) {
    bool standing = !last_group_.empty();
    for (int x : last_group_)
      standing = standing && (x == kEgo || d_.entities[static_cast<size_t>(x)].maneuver == Maneuver::kStationary);
    if (!standing) return;
    for (int x : who) {
      Entity& a = d_.entities[static_cast<size_t>(x)];
      if (a.trend == Trend::kUnknown && (a.maneuver == Maneuver::kUnknown || a.maneuver == Maneuver::kStationary)) {
        a.trend = Trend::kStopping;
        a.maneuver = Maneuver::kUnknown;
      }
    }
  }

  std::vector<int> attach_clause(Clause& c, const std::vector<int>& inherited) {
    tidy(c);
    appositive_members(c);
    std::vector<int> subject;
    std::vector<std::pair<const Event*, std::vector<int>>> pending;  // events before the subject, with their objects
    bool negate = false;
    bool joined = false;     // the last item was "and" / ","
    bool any_event = false;  // an event was applied to the subject
    have_ref_ = -1;
    bool have_mode = false;
    std::vector<int> have_ents;  // "with a bus behind it at 9 m/s": the vehicles "with" / "has" names
    bool after_yield = false;
    bool last_mention_is_object = false;
    const Event* last_object_event = nullptr;  // the last event that took an object, and whom it applied to
    std::vector<int> last_object_targets;
    std::vector<int> last_mention;
    std::vector<int> chain;   // the mentions of the clause joined by "and" / ","
    std::vector<int> waiter;  // the subject before a yield's object became the subject ("waits for X to pass")
    const size_t n = c.items.size();
    bool has_mention = false;
    for (const Item& it : c.items) has_mention = has_mention || it.type == ItemType::kMention;
    if (!has_mention) subject = inherited.empty() ? std::vector<int>{kEgo} : inherited;
    if (c.start == 3 && !inherited.empty()) subject = inherited;
    // "a taxi, which cuts in front of it": the relative pronoun is the subject when a verb follows it
    // (so "it" after the verb is an object); "a van that we overtake" keeps its own subject.
    if (c.start == 2 && !inherited.empty() && !c.items.empty() && c.items[0].type == ItemType::kEvent)
      subject = inherited;

    for (size_t k = 0; k < n; ++k) {
      Item& it = c.items[k];
      if (it.type == ItemType::kAnd || it.type == ItemType::kComma) {
        joined = true;
        continue;
      }
      if (it.type == ItemType::kMention) {
        // A scene count: "there are four vehicles", "three vehicles in total" (the ego included):
        // no vehicles of its own; the planner adds what the rest of the text does not describe.
        if (it.m.none) {
          d_.map.no_other_vehicles = true;
          d_.notes.push_back(format("'%s': no vehicle besides those described", it.m.phrase.c_str()));
          joined = false;
          continue;
        }
        const bool generic = it.m.noun == "vehicle" || it.m.noun == "car" || it.m.other;
        if (((it.m.existential && generic) || it.m.total_hint) && it.m.count >= 2 && it.m.pron == Pron::kNone &&
            !it.m.includes_ego) {
          const bool placed = k + 1 < n && c.items[k + 1].type == ItemType::kEvent &&
                              (c.items[k + 1].e.kind == Ev::kRel || c.items[k + 1].e.kind == Ev::kLane ||
                               c.items[k + 1].e.kind == Ev::kDistance || c.items[k + 1].e.kind == Ev::kInteraction ||
                               c.items[k + 1].e.kind == Ev::kManeuver || c.items[k + 1].e.kind == Ev::kStopVerb ||
                               c.items[k + 1].e.kind == Ev::kClose || c.items[k + 1].e.kind == Ev::kFar);
          // "a scene with ten vehicles around / behind the ego": placed by the ego, so besides it.
          const bool by_ego = placed && c.items[k + 1].e.kind == Ev::kRel && k + 2 < n &&
                              c.items[k + 2].type == ItemType::kMention && c.items[k + 2].m.pron == Pron::kEgo;
          if (!placed || (it.m.total_hint && !by_ego)) {
            // "three other vehicles": three besides the ego.
            const int total = it.m.count + (it.m.other ? 1 : 0);
            d_.map.total_vehicles = total;
            d_.notes.push_back(format("'%s': %d vehicles in all, the ego included", it.m.phrase.c_str(), total));
            joined = false;
            continue;
          }
        }
        // "A couple of trucks ahead of me and that's it, three vehicles counting mine": a generic count with the
        // ego in it, after other vehicles were named and with nothing of its own after it, is the scene's total.
        if (it.m.includes_ego && (it.m.noun == "vehicle" || it.m.noun == "car") && it.m.count >= 2 &&
            it.m.pron == Pron::kNone && it.m.modifiers.empty() && it.m.adjectives.empty() && d_.entities.size() > 1 &&
            static_cast<int>(d_.entities.size()) <= it.m.count &&
            (k + 1 >= n || c.items[k + 1].type == ItemType::kComma)) {
          d_.map.total_vehicles = it.m.count;
          d_.notes.push_back(format("'%s': %d vehicles in all, the ego included", it.m.phrase.c_str(), it.m.count));
          joined = false;
          continue;
        }
        // "stuck behind a bus and a taxi": a second object of the same event (the clause ends, or a
        // comma or a place follows), not a new subject.
        if (joined && last_mention_is_object && last_object_event && !subject.empty() && !it.m.share) {
          const bool ends =
              k + 1 >= n || c.items[k + 1].type == ItemType::kComma ||
              (c.items[k + 1].type == ItemType::kEvent &&
               (c.items[k + 1].e.kind == Ev::kMapIntersection || c.items[k + 1].e.kind == Ev::kAtIntersection));
          if (ends && it.m.pron == Pron::kNone) {
            std::vector<int> more = resolve(it.m, c, k, subject, true, have_mode);
            for (int x : more) touch(x);
            for (const Event& mod : it.m.modifiers) {
              bool neg = false;
              apply(mod, more, {}, neg, subject);
            }
            apply(*last_object_event, last_object_targets, more, negate, subject);
            last_mention = more;
            last_mention_ = more;
            joined = false;
            continue;
          }
        }
        // "One of them is a bus", "the car ahead is a taxi": the subject named again, not another vehicle.
        // (Not "it is a bus that ..." with nothing named before: "it" is then no vehicle of the text.)
        if (it.m.predicate && subject.size() == 1 && !any_event && !have_mode && !joined && k > 0 &&
            ((c.items[k - 1].type == ItemType::kMention &&
              !(c.items[k - 1].m.pron == Pron::kIt && subject[0] == kEgo)) ||
             (c.items[k - 1].type == ItemType::kEvent && c.items[k - 1].e.kind == Ev::kGroupCount))) {
          Entity& x = d_.entities[static_cast<size_t>(subject[0])];
          if (x.noun.empty() || x.noun == "vehicle") x.noun = it.m.noun;
          for (const auto& a : it.m.adjectives) x.adjectives.push_back(a);
          for (const Event& mod : it.m.modifiers) {
            bool neg = false;
            apply(mod, subject, {}, neg, subject);
          }
          d_.notes.push_back(format("'%s' read as %s itself", it.m.phrase.c_str(), x.label.c_str()));
          last_mention = subject;
          last_mention_ = subject;
          last_mention_is_object = false;
          continue;
        }
        bool as_object = !subject.empty() && (any_event || have_mode);
        // "As it reaches the junction(,) it slows down", "When they arrive, they stop": a pronoun with a
        // verb of its own after a comma, or after a clause whose subject was the same pronoun, is the
        // subject of the main clause, not an object.
        if (as_object && (it.m.pron == Pron::kIt || it.m.pron == Pron::kThey) && acts_next(c, k) && !have_mode) {
          bool same_pronoun_subject = false;
          for (size_t q = 0; q < k; ++q) {
            if (c.items[q].type != ItemType::kMention) continue;
            same_pronoun_subject = c.items[q].m.pron == it.m.pron;
            break;
          }
          const bool after_break =
              k > 0 && (c.items[k - 1].type == ItemType::kComma || c.items[k - 1].type == ItemType::kAnd);
          if (same_pronoun_subject || after_break) as_object = false;
        }
        std::vector<int> ents;
        // "A lorry is ahead of us, and it changes lanes": "it" with a verb of its own is the clause's own
        // subject when that is one vehicle other than the ego.
        if (!as_object && it.m.pron == Pron::kIt && subject.size() == 1 && subject[0] != kEgo && any_event)
          ents = subject;
        else
          ents = resolve(it.m, c, k, subject, as_object, have_mode);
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
        if (!joined) chain.clear();
        for (int x : ents)
          if (std::find(chain.begin(), chain.end(), x) == chain.end()) chain.push_back(x);
        if (subject.empty()) {
          subject = ents;
          for (const auto& p : pending) apply(*p.first, subject, p.second, negate, subject);
          if (!pending.empty()) any_event = true;
          pending.clear();
        } else if (it.m.pron == Pron::kAll && joined && have_mode) {
          // "with six cars around me and nobody is moving", "with a queue ahead and everyone stopped": a
          // clause about every vehicle after "and" is a new subject, not one more vehicle "with" names.
          if (any_event) prev_clause_subject_ = subject;
          subject = ents;
          have_mode = false;
          any_event = false;
        } else if (it.m.partitive && joined) {
          subject = ents;  // "the ego and seven others, two of which are oncoming": the part, a subject of its own
          any_event = false;
        } else if (joined && !any_event && !have_mode) {
          for (int e : ents)
            if (std::find(subject.begin(), subject.end(), e) == subject.end()) subject.push_back(e);
        } else if (have_mode) {
          // "the ego has a truck behind it": placements that follow refer to the truck.
          if (!last_mention_is_object) have_ents = ents;
          // "moves off together with the cars in front of it": they do what the subject does.
          if (k >= 2 && c.items[k - 1].type == ItemType::kEvent && c.items[k - 1].e.kind == Ev::kHave &&
              c.items[k - 2].type == ItemType::kEvent && c.items[k - 2].e.kind == Ev::kGroupMark &&
              (c.items[k - 2].e.phrase == "together" || c.items[k - 2].e.phrase == "along")) {
            const Entity src = d_.entities[static_cast<size_t>(subject.front())];
            for (int x : ents) {
              Entity& a = d_.entities[static_cast<size_t>(x)];
              if (a.trend == Trend::kUnknown) a.trend = src.trend;
              if (a.maneuver == Maneuver::kUnknown) a.maneuver = src.maneuver;
              if (a.speed_class == SpeedClass::kUnknown) a.speed_class = src.speed_class;
              a.moves = a.moves || src.moves;
            }
          }
        } else if (!any_event || joined || (!after_yield && acts_next(c, k))) {
          // "... and a truck on the right merges": a new subject ("... does the same": the old one's action);
          // also with no "and" ("when we change lanes it follows us": a run-on clause).
          if (any_event) prev_clause_subject_ = subject;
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
      if (e.kind == Ev::kGroupMark) {
        if (chain.size() > 1) subject = chain;  // "X and Y both wait"
        continue;
      }
      // ("a car in each neighbouring lane": one per lane, two in all, as "a car on each side")
      if (e.kind == Ev::kGroupCount ||
          (e.kind == Ev::kEachSide && (e.mode == 1 || (e.mode == 2 && last_mention != std::vector<int>{kEgo})) &&
           last_mention.size() == 1)) {
        // "- four of them -", "a car on each side of it": the mention before is that many.
        std::vector<int> before = last_mention;
        if (before.size() == 1 && before[0] == kEgo) before = subject;  // "every car around us - three of them"
        // "ten vehicles ..., four of them coming the other way", "Three cars wait. Two of them turn":
        // fewer than the group named before are a part of it, the subject of what follows.
        {
          std::vector<int> group = before.size() > 1 ? before : last_group_;
          group.erase(std::remove(group.begin(), group.end(), kEgo), group.end());
          if (e.kind == Ev::kGroupCount && e.ival >= 1 && static_cast<int>(group.size()) > e.ival) {
            group.resize(static_cast<size_t>(e.ival));
            subject = group;
            chain = group;
            last_mention = group;
            last_mention_ = group;
            continue;
          }
        }
        const std::vector<int> grown = grow_group(before, e.kind == Ev::kGroupCount ? e.ival : 2);
        if (subject == before) subject = grown;
        for (int x : grown)
          if (std::find(chain.begin(), chain.end(), x) == chain.end()) chain.push_back(x);
        last_mention = grown;
        last_mention_ = grown;
        if (e.kind == Ev::kGroupCount) continue;
      }
      if (e.to_last_group && !last_group_.empty()) {
        if (e.kind == Ev::kRel && have_mode && !last_mention.empty() && last_mention != last_group_ &&
            last_mention != subject && k > 0 && c.items[k - 1].type == ItemType::kMention) {
          // "a queue of five cars, with the ego joining the back": the vehicle "with" names joins the group.
          apply(e, last_mention, last_group_, negate, subject);
          join_standing_group(last_mention);
        } else if (e.kind == Ev::kRel) {
          // "slows down to join the back of it": behind the group (it ahead of the subject).
          apply(e, subject.empty() ? std::vector<int>{kEgo} : subject, last_group_, negate, subject);
          join_standing_group(subject.empty() ? std::vector<int>{kEgo} : subject);
        } else {
          apply(e, last_group_, {}, negate, subject);  // "none of them moving"
        }
        continue;
      }
      if (e.kind == Ev::kHave) {
        // "has a truck behind it"; not the auxiliary of "has passed".
        if (!subject.empty() && k + 1 < n && c.items[k + 1].type == ItemType::kMention) {
          have_mode = true;
          have_ref_ = subject.front();
        }
        continue;
      }
      const bool next_is_mention = k + 1 < n && c.items[k + 1].type == ItemType::kMention;
      const std::vector<int> mention_before = last_mention;  // the mention this event follows, if any
      const bool mention_before_is_object = last_mention_is_object;
      std::vector<int> object;
      // "stops for a pedestrian": no vehicle to interact with (the pedestrian is reported).
      if (e.kind == Ev::kInteraction && e.wants_object) {
        size_t q = k + 1;
        while (q < n && c.items[q].type == ItemType::kEvent && c.items[q].e.phrase == e.phrase) ++q;  // same phrase
        if (q < n && c.items[q].type == ItemType::kEvent && c.items[q].e.kind == Ev::kUnsupported &&
            c.items[q].e.word == "non-vehicle") {
          d_.notes.push_back(
              format("'%s %s': not a vehicle, so no interaction", e.phrase.c_str(), c.items[q].e.phrase.c_str()));
          continue;
        }
      }
      if (e.wants_object && next_is_mention) {
        Item& next = c.items[k + 1];
        object = resolve(next.m, c, k + 1, subject, true, have_mode);
        for (int x : object) touch(x);
        for (const Event& mod : next.m.modifiers) {
          bool neg = false;
          apply(mod, object, {}, neg, subject);
        }
        ++k;
        // "overtakes two trucks and a bus": new vehicles joined by "and" are objects too (unless the one
        // after "and" has a verb of its own).
        if (e.kind == Ev::kInteraction && static_cast<Interaction>(e.ival) == Interaction::kOvertake && !e.passive) {
          while (k + 2 < n && (c.items[k + 1].type == ItemType::kAnd || c.items[k + 1].type == ItemType::kComma) &&
                 c.items[k + 2].type == ItemType::kMention && c.items[k + 2].m.pron == Pron::kNone &&
                 !c.items[k + 2].m.definite) {
            if (k + 3 < n && c.items[k + 3].type == ItemType::kEvent) {
              const Ev v = c.items[k + 3].e.kind;
              if (v == Ev::kManeuver || v == Ev::kInteraction || v == Ev::kTrend || v == Ev::kStopVerb ||
                  v == Ev::kMoves || v == Ev::kSpeed || v == Ev::kSpeedClass)
                break;
            }
            Item& more = c.items[k + 2];
            const std::vector<int> extra = resolve(more.m, c, k + 2, subject, true, have_mode);
            for (int x : extra) touch(x);
            for (const Event& mod : more.m.modifiers) {
              bool neg = false;
              apply(mod, extra, {}, neg, subject);
            }
            object.insert(object.end(), extra.begin(), extra.end());
            k += 2;
          }
        }
        last_mention = object;
        last_mention_ = object;
        last_mention_is_object = true;
        if (object.size() > 1) last_group_ = object;
      }
      // Placements right after a mention belong to that mention ("a truck 20 m ahead").
      const bool speed = e.kind == Ev::kSpeed || e.kind == Ev::kSpeedClass;
      // "with two vehicles stopped behind us": a state after the vehicles "with" / "has" names is theirs.
      const bool have_state =
          have_mode && (e.kind == Ev::kStopVerb ||
                        (e.kind == Ev::kManeuver && static_cast<Maneuver>(e.ival) == Maneuver::kStationary));
      // "passes a van parked in the right lane", "overtakes a bus stationary at the stop": a state
      // participle right after the object describes the object.
      const std::string first_word = e.phrase.substr(0, e.phrase.find(' '));
      const bool object_state = mention_before_is_object && e.kind == Ev::kManeuver &&
                                static_cast<Maneuver>(e.ival) == Maneuver::kStationary &&
                                (first_word == "parked" || first_word == "stationary" || first_word == "stopped" ||
                                 first_word == "idle" || first_word == "motionless" || first_word == "immobile");
      const bool placement = e.kind == Ev::kRel || e.kind == Ev::kDistance || e.kind == Ev::kLane || object_state ||
                             e.kind == Ev::kHeading || e.kind == Ev::kSideFrom || e.kind == Ev::kCompass ||
                             (speed && (!mention_before_is_object || e.participle)) || have_state;
      std::vector<int> target = subject;
      // "a bus coming from the right": a motion participle between the mention and its placement.
      size_t back = k >= (object.empty() ? 1u : 2u) ? k - (object.empty() ? 1 : 2) : 0;
      // ... or a state or manoeuvre participle ("a van waiting behind me", "three cars stopped behind us").
      // ... or a crossing participle and its side ("a car crossing from left to right at 9 m/s").
      const auto crossing_participle = [](const Event& x) {
        const std::string w = x.phrase.substr(0, x.phrase.find(' '));
        if (x.kind == Ev::kSideFrom) return true;  // "... crossing from the left at 9 m/s"
        return w == "crossing" && (x.kind == Ev::kHeading || (x.kind == Ev::kInteraction &&
                                                              static_cast<Interaction>(x.ival) == Interaction::kCross));
      };
      while (back > 0 && c.items[back].type == ItemType::kEvent &&
             (c.items[back].e.kind == Ev::kMoves || c.items[back].e.kind == Ev::kStopVerb ||
              c.items[back].e.kind == Ev::kManeuver || crossing_participle(c.items[back].e)))
        --back;
      const bool prev_is_mention = k > 0 && c.items[back].type == ItemType::kMention;
      // ... unless that mention is the ego as the object of a placement ("an SUV beside us on the
      // right": the SUV is on the right), or the last of a joined subject ("two SUVs and a sedan
      // ahead of us": all three are ahead).
      const bool ego_object = mention_before_is_object && mention_before.size() == 1 && mention_before[0] == kEgo &&
                              !(subject.size() == 1 && subject[0] == kEgo);
      bool part_of_subject = subject.size() > mention_before.size() && !mention_before.empty();
      for (int x : mention_before) {
        part_of_subject = part_of_subject && std::find(subject.begin(), subject.end(), x) != subject.end();
      }
      // "we stay behind it in the rightmost lane": in that lane both; the subject's is what it says.
      bool same_lane_pair = false;
      if (e.kind == Ev::kLane && mention_before_is_object && back >= 1 && c.items[back - 1].type == ItemType::kEvent &&
          c.items[back - 1].e.kind == Ev::kRel) {
        const Rel pr = static_cast<Rel>(c.items[back - 1].e.ival);
        same_lane_pair = pr == Rel::kAhead || pr == Rel::kBehind;
      }
      if (e.kind == Ev::kLane && mention_before_is_object && back >= 1 && c.items[back - 1].type == ItemType::kEvent &&
          c.items[back - 1].e.kind == Ev::kInteraction &&
          static_cast<Interaction>(c.items[back - 1].e.ival) == Interaction::kFollow) {
        same_lane_pair = true;  // "we stay behind it in the rightmost lane"
      }
      if (placement && prev_is_mention && !mention_before.empty() && mention_before != subject && !ego_object &&
          !part_of_subject && !same_lane_pair) {
        target = mention_before;
      }
      // "... with a bus right behind it at 9 m/s": the speed after the placement's object is the speed of
      // the vehicle "with" names.
      if (speed && have_mode && mention_before_is_object && !have_ents.empty() && !e.participle && target == subject &&
          prev_is_mention) {
        target = have_ents;
      }
      // "with two cars queued behind it", "has a van tailgating it": a participle after the vehicles that
      // "with" / "has" names is theirs.
      if (have_mode && !placement && prev_is_mention && !mention_before.empty() && mention_before != subject &&
          (e.kind == Ev::kInteraction || e.kind == Ev::kManeuver || e.kind == Ev::kTrend || e.kind == Ev::kStopVerb)) {
        const std::string w = e.phrase.substr(0, e.phrase.find(' '));
        const auto ends = [&](const char* x) {
          const std::string t(x);
          return w.size() > t.size() + 2 && w.compare(w.size() - t.size(), t.size(), t) == 0;
        };
        if (ends("ing") || ends("ed")) target = mention_before;
      }
      // "is passed by cross traffic coming from the right": a motion participle right after the object is
      // the object's (the subject's own state stays).
      if (e.kind == Ev::kMoves && k > 0 && c.items[k - 1].type == ItemType::kMention &&
          c.items[k - 1].m.pron == Pron::kNone && mention_before_is_object && !mention_before.empty() &&
          mention_before != subject &&
          std::find(mention_before.begin(), mention_before.end(), kEgo) == mention_before.end()) {
        const std::string w = e.phrase.substr(0, e.phrase.find(' '));
        if (w.size() > 5 && w.compare(w.size() - 3, 3, "ing") == 0) target = mention_before;
      }
      // "flanked by two cars, one on each side": the group just named.
      if (e.kind == Ev::kEachSide && (mention_before.size() > 1 || (e.mode >= 1 && !mention_before.empty())))
        target = mention_before;
      // "follows the ego closely": closeness describes the subject, or the ego's partner.
      if ((e.kind == Ev::kClose || e.kind == Ev::kFar) && target.size() == 1 && target[0] == kEgo &&
          !mention_before.empty() && mention_before != subject) {
        target = mention_before;
      }
      if (target.empty()) {
        pending.emplace_back(&e, object);  // "Following a motorbike ..., we ..."
        continue;
      }
      // "we roll up behind them and stop", "pulls in behind the bus and stops": a stop after coming up
      // behind a vehicle is a halt from motion.
      // (Not "the bus behind us stops": a placement right after the noun describes it.)
      bool behind_before = false;
      for (size_t q = 1; q < k && e.kind == Ev::kStopVerb && !e.sudden; ++q) {
        if (!is_rel(c.items[q], Rel::kBehind) || !c.items[q].e.wants_object || c.items[q].e.after_noun) continue;
        size_t p = q - 1;
        while (p > 0 && c.items[p].type == ItemType::kEvent) --p;
        behind_before = behind_before || c.items[p].type == ItemType::kMention;
      }
      if (behind_before && target == subject && subject.size() == 1) {
        Event halt = e;
        halt.kind = Ev::kTrend;
        halt.ival = static_cast<int>(Trend::kStopping);
        apply(halt, target, object, negate, subject);
      } else {
        apply(e, target, object, negate, subject);
      }
      last_object_event = object.empty() ? nullptr : &e;
      last_object_targets = target;
      if (e.object_becomes_subject && !object.empty()) {
        if (e.kind == Ev::kInteraction && waiter.empty()) waiter = subject;
        subject = object;  // "lets the truck merge": what follows is the truck's
        any_event = false;
        after_yield = e.kind == Ev::kInteraction || e.kind == Ev::kFor;
        continue;
      }
      if (!placement || target == subject) any_event = true;
    }
    for (const auto& p : pending) {
      apply(*p.first, inherited.empty() ? std::vector<int>{kEgo} : inherited, p.second, negate, subject);
    }
    if (subject.size() == 1) {
      if (c.opener == "because" || c.opener == "since")
        before_cause_subject_ = last_subject_single_;
      else
        before_cause_subject_.clear();
      last_subject_single_ = subject;
    }
    // "She waited for a gap, then turned", "we let the bus go and then pulled out": the clauses after are the
    // waiter's again.
    if (!waiter.empty()) return waiter;
    return subject;
  }
};

}  // namespace

namespace {
// The ego changes lanes itself (so "a two-lane road" has both lanes in its direction).
bool ego_changes_lanes(const Description& d) {
  const Maneuver m = d.entities[kEgo].maneuver;
  return m == Maneuver::kChangeLeft || m == Maneuver::kChangeRight || m == Maneuver::kChangeAny;
}
// Whether the text needs two lanes in the ego's direction: the ego changes lanes, is in "the left /
// right lane", or another vehicle going our way is in a lane beside the ego's ("a lorry in the left
// lane ... we overtake it in the right lane").
bool needs_two_same_lanes(const Description& d) {
  if (ego_changes_lanes(d) || d.map.ego_lane_side_stated) return true;
  for (size_t i = 1; i < d.entities.size(); ++i) {
    const Entity& e = d.entities[i];
    if (e.opposite_lane || e.heading == Heading::kOpposite || e.heading == Heading::kCrossing ||
        e.heading == Heading::kCrossFromLeft || e.heading == Heading::kCrossFromRight)
      continue;
    if (e.lane_offset && *e.lane_offset != 0) return true;
  }
  return false;
}
}  // namespace

namespace {
bool rel_back_of(Rel r) { return r == Rel::kBehind || r == Rel::kBackLeft || r == Rel::kBackRight; }
bool rel_side_of(Rel r) {
  return r == Rel::kLeft || r == Rel::kRight || r == Rel::kFrontLeft || r == Rel::kFrontRight || r == Rel::kBackLeft ||
         r == Rel::kBackRight || r == Rel::kBeside;
}
}  // namespace

Description parse_description(const std::string& text) {
  Scanner scanner(tokenize(text));
  Description d;
  d.corrected = correct_spelling(scanner.tokens(), scanner.rule_words());
  std::vector<Clause> clauses = scanner.run();
  d.entities.emplace_back();  // the ego
  bool possessive_ego = false;
  const std::vector<Token>& stoks = scanner.tokens();
  for (const Token& t : stoks) {
    possessive_ego = possessive_ego || t.lemma == "our" || t.lemma == "my" || t.lemma == "ours" || t.lemma == "mine";
    // "into the ego's lane" read by a phrase rule: the ego is named all the same.
    possessive_ego = possessive_ego || is_ego_acronym(t.lemma);
  }
  // "in the host vehicle's lane" read by a phrase rule: the same.
  for (size_t k = 0; k + 2 < stoks.size(); ++k) {
    const std::string& w = stoks[k].lemma;
    possessive_ego = possessive_ego ||
                     ((w == "host" || w == "subject" || w == "test" || w == "autonomous" || w == "automated") &&
                      (stoks[k + 1].lemma == "vehicle" || stoks[k + 1].lemma == "car") && stoks[k + 2].text == "'s");
  }
  Attacher attacher(d, clauses, possessive_ego);
  attacher.run();
  // "signals right and turns", "indicates left, then changes lanes": the side of a turn or lane change the
  // text leaves open.
  for (Entity& e : d.entities) {
    if (e.signal_side == 0) continue;
    if (e.maneuver == Maneuver::kTurnAny) e.maneuver = e.signal_side > 0 ? Maneuver::kTurnLeft : Maneuver::kTurnRight;
    if (e.maneuver == Maneuver::kChangeAny)
      e.maneuver = e.signal_side > 0 ? Maneuver::kChangeLeft : Maneuver::kChangeRight;
  }
  // Ramps. A merge onto the road comes from the side of the actor's ramp, else of the scene's ("joining
  // from a slip road on the left"); a vehicle on a ramp that "merges into the right lane" from a ramp on
  // the right moves away from the ramp, into the road's outermost lane on that side.
  for (InteractionMention& im : d.interactions) {
    if (!im.onto_road || im.actor < 0 || im.actor >= static_cast<int>(d.entities.size())) continue;
    Entity& a = d.entities[static_cast<size_t>(im.actor)];
    if (a.ramp_side == 0 && d.map.ramp_side != 0) {
      im.side = d.map.ramp_side;
      a.side_from = d.map.ramp_side;
    }
  }
  for (size_t i = 0; i < d.entities.size(); ++i) {
    Entity& e = d.entities[i];
    if (e.ramp_side == 0) continue;
    const int dir = e.maneuver == Maneuver::kChangeLeft ? 1 : e.maneuver == Maneuver::kChangeRight ? -1 : 0;
    if (dir == e.ramp_side) {
      e.maneuver = dir > 0 ? Maneuver::kChangeRight : Maneuver::kChangeLeft;
      d.notes.push_back(format("%s is on a ramp on the %s: its merge into the %s lane is a lane change to the %s",
                               e.label.c_str(), dir > 0 ? "left" : "right", dir > 0 ? "left" : "right",
                               dir > 0 ? "right" : "left"));
      if (i == static_cast<size_t>(kEgo) && d.map.ego_lane_word.empty() && !d.map.ego_lane &&
          !d.map.ego_lane_from_left) {
        d.map.ego_lane_word = dir > 0 ? "leftmost" : "rightmost";
      }
    }
  }
  // "a two-lane road": recorded as plain lane counts for the planner (one-way vs two-way).
  for (int n : attacher.plain_lanes()) {
    MapRequest& m = d.map;
    if (m.same_lanes && m.opposite_lanes && *m.same_lanes + *m.opposite_lanes == n)
      continue;                                // "six-lane, three each way"
    if (m.same_lanes && !m.one_way) continue;  // "four lanes going our way" says more than "a 4-lane road"
    if (m.one_way) {
      m.same_lanes = n;
      m.opposite_lanes = 0;
    } else if (n == 1) {
      m.same_lanes = 1;
    } else if (m.motorway && !m.two_way && !m.opposite_lanes) {
      m.same_lanes = n;
      d.notes.push_back(
          format("'%d-lane motorway' read as %d lanes in the ego's direction (a carriageway's lanes)", n, n));
    } else if (n == 2 && m.highway && !m.two_way && !m.opposite_lanes &&
               std::none_of(d.entities.begin() + 1, d.entities.end(),
                            [](const Entity& e) { return e.opposite_lane || e.heading == Heading::kOpposite; })) {
      // "ego 22 m/s, two-lane highway": a highway with no oncoming traffic named has both lanes our way
      // (a rural road with one lane each way says so: "undivided", "one lane each way").
      m.same_lanes = n;
      d.notes.push_back(format("'%d-lane highway' read as %d lanes in the ego's direction", n, n));
    } else if (n % 2 == 0 && !(m.ego_lane && *m.ego_lane > n / 2) && !m.opposite_lanes &&
               !(n / 2 == 1 && needs_two_same_lanes(d))) {
      m.same_lanes = n / 2;
      m.opposite_lanes = n / 2;
      d.notes.push_back(format("'%d-lane road' read as %d lane(s) in each direction", n, n / 2));
    } else {
      m.same_lanes = n;
      d.notes.push_back(format("'%d-lane road' read as %d lanes in the ego's direction (an odd count)", n, n));
    }
  }
  // Numbered lanes of other vehicles ("a car in lane 3", "moves into lane 2"): relative to the ego's lane when
  // the ego's lane has a number (or is the rightmost / leftmost of a known count); a target lane gives the
  // side of the lane change.
  {
    const MapRequest& m = d.map;
    auto from_right = [&](int n, bool from_left) -> std::optional<int> {
      if (!from_left) return n;
      if (m.same_lanes) return *m.same_lanes + 1 - n;
      return std::nullopt;
    };
    std::optional<int> ego;
    if (m.ego_lane) {
      ego = *m.ego_lane;
    } else if (m.ego_lane_from_left && m.same_lanes) {
      ego = *m.same_lanes + 1 - *m.ego_lane_from_left;
    } else if (m.ego_lane_word == "rightmost") {
      ego = 1;
    } else if (m.ego_lane_word == "leftmost" && m.same_lanes) {
      ego = *m.same_lanes;
    }
    for (size_t i = 0; i < d.entities.size(); ++i) {
      Entity& e = d.entities[i];
      std::optional<int> start;  // from the right
      if (i == static_cast<size_t>(kEgo)) {
        start = ego;
      } else if (e.lane_number) {
        start = from_right(*e.lane_number, e.lane_number_from_left);
        if (start && ego && !e.lane_offset) {
          e.lane_offset = *start - *ego;
        } else if (!e.lane_offset) {
          d.notes.push_back(format("'%s' for %s: lanes of other vehicles are read relative to the ego's lane; ignored",
                                   e.lane_number_phrase.c_str(), e.label.c_str()));
        }
      } else if (ego && e.lane_offset && !is_outermost_lane(*e.lane_offset)) {
        start = *ego + *e.lane_offset;
      } else if (e.lane_offset && *e.lane_offset == kOutermostRightLane) {
        start = 1;
      } else if (e.lane_offset && *e.lane_offset == kOutermostLeftLane && m.same_lanes) {
        start = *m.same_lanes;
      } else if (ego && !e.lane_offset && (e.rel == Rel::kAhead || e.rel == Rel::kBehind) && e.ref == kEgo) {
        start = ego;  // ahead or behind the ego: in its lane
      }
      // "a police car behind us pulls out and comes alongside on the left": it starts in the ego's lane and
      // ends beside it, so it changes lanes to that side.
      if (i != static_cast<size_t>(kEgo) && (e.end_rel == Rel::kLeft || e.end_rel == Rel::kRight) &&
          e.end_ref == kEgo && (e.maneuver == Maneuver::kUnknown || e.maneuver == Maneuver::kChangeAny) &&
          (!e.lane_offset || *e.lane_offset == 0) && !rel_side_of(e.rel)) {
        e.maneuver = e.end_rel == Rel::kLeft ? Maneuver::kChangeLeft : Maneuver::kChangeRight;
        e.lane_offset = 0;
        // From behind it catches up to come level.
        bool follows = false;
        for (const InteractionMention& im : d.interactions)
          follows = follows || (im.kind == Interaction::kFollow && im.actor == static_cast<int>(i) && im.other == kEgo);
        if ((rel_back_of(e.rel) || follows) && e.trend == Trend::kUnknown && !e.speed_mps &&
            e.speed_class == SpeedClass::kUnknown) {
          e.trend = Trend::kSpeedUp;
        }
        d.notes.push_back(format("%s ends beside the ego on the %s: a lane change to the %s", e.label.c_str(),
                                 e.end_rel == Rel::kLeft ? "left" : "right",
                                 e.end_rel == Rel::kLeft ? "left" : "right"));
      }
      // "the van in the lane to our right moves over to the left, ending up ahead of us": a vehicle in a lane
      // beside the ego that changes lanes towards the ego's lane and ends ahead of it merges in front of the
      // ego (from its side), not an overtake.
      if (i != static_cast<size_t>(kEgo) && e.end_rel == Rel::kAhead && e.end_ref == kEgo &&
          e.heading != Heading::kOpposite && e.heading != Heading::kCrossing) {
        int side = 0;  // the side of the ego it starts on
        if (e.lane_offset && (*e.lane_offset == 1 || *e.lane_offset == -1)) side = *e.lane_offset;
        if (!e.lane_offset && (e.rel == Rel::kLeft || e.rel == Rel::kFrontLeft || e.rel == Rel::kBackLeft)) side = 1;
        if (!e.lane_offset && (e.rel == Rel::kRight || e.rel == Rel::kFrontRight || e.rel == Rel::kBackRight))
          side = -1;
        const bool towards =
            (side > 0 && e.maneuver == Maneuver::kChangeRight) || (side < 0 && e.maneuver == Maneuver::kChangeLeft);
        bool named = false;
        for (const InteractionMention& im : d.interactions)
          named = named || im.actor == static_cast<int>(i) || im.other == static_cast<int>(i);
        if (towards && !named) {
          InteractionMention im;
          im.kind = Interaction::kMerge;
          im.actor = static_cast<int>(i);
          im.other = kEgo;
          im.side = side;
          im.phrase = "ends ahead of the ego";
          d.interactions.push_back(im);
          d.notes.push_back(
              format("%s changes lanes from the ego's %s into its lane and ends ahead of it: it merges "
                     "in front of the ego",
                     e.label.c_str(), side > 0 ? "left" : "right"));
        }
      }
      // "approaches from behind, changes into the left lane and gets ahead of us": a vehicle that starts
      // behind or beside the ego and ends ahead of it passes it, an overtake (its side the lane change's).
      if (i != static_cast<size_t>(kEgo) && e.end_rel == Rel::kAhead && e.end_ref == kEgo &&
          (rel_back_of(e.rel) || e.rel == Rel::kLeft || e.rel == Rel::kRight) && e.heading != Heading::kOpposite &&
          e.heading != Heading::kCrossing) {
        bool passes = false;
        for (const InteractionMention& im : d.interactions)
          passes = passes || (im.kind == Interaction::kOvertake &&
                              (im.actor == static_cast<int>(i) || im.other == static_cast<int>(i)));
        if (!passes) {
          InteractionMention im;
          im.kind = Interaction::kOvertake;
          im.actor = static_cast<int>(i);
          im.other = kEgo;
          im.side = e.maneuver == Maneuver::kChangeLeft ? 1 : e.maneuver == Maneuver::kChangeRight ? -1 : 0;
          im.phrase = "ends ahead of the ego";
          d.interactions.push_back(im);
          d.notes.push_back(
              format("%s starts behind or beside the ego and ends ahead of it: it overtakes the ego", e.label.c_str()));
        }
      }
      if (!e.target_lane_number) continue;
      const std::optional<int> target = from_right(*e.target_lane_number, e.target_lane_from_left);
      if (!start || !target || *start == *target) continue;
      if (e.maneuver != Maneuver::kUnknown && e.maneuver != Maneuver::kChangeAny && e.maneuver != Maneuver::kStraight)
        continue;
      e.maneuver = *target > *start ? Maneuver::kChangeLeft : Maneuver::kChangeRight;
      if (i != static_cast<size_t>(kEgo) && !e.lane_offset && ego) e.lane_offset = *start - *ego;
      d.notes.push_back(format("%s moves from lane %d to lane %d (from the right): a lane change to the %s",
                               e.label.c_str(), *start, *target, *target > *start ? "left" : "right"));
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
