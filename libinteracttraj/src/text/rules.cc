// The phrase rules of the parser: every phrase the interpreter understands, with the events it
// emits (docs/interpreter.md has the same vocabulary as tables). Patterns match lemmas (or the
// text as written); the longest match at a token wins, ties go to the rule added first.
#include <algorithm>
#include <set>

#include "interacttraj/core/error.h"
#include "interacttraj/geometry/vec2.h"
#include "scanner.h"

namespace itraj::text::detail {

namespace {

using geometry::kPi;

Event maneuver_event(Scanner& s, const Match& m, Maneuver man) {
  Event e = s.ev(Ev::kManeuver, m);
  e.ival = static_cast<int>(man);
  return e;
}

int lane_numbering_side(std::vector<Token>& T);

// Whether the sentence around tokens [b, e) numbers its lanes from the left: "from the left" right after
// the lane ("lane three, numbering lanes from the left,") or after a word of counting anywhere in the
// sentence ("Numbering the lanes from the left, we are in lane 2"). Marks the words it read.
bool lanes_from_left(std::vector<Token>& T, size_t b, size_t e) {
  auto stop = [&](size_t k) { return T[k].kind == TokenKind::kPunct && T[k].text != "," && T[k].text != "-"; };
  size_t first = b;
  while (first > 0 && !stop(first - 1)) --first;
  size_t last = e;
  while (last < T.size() && !stop(last)) ++last;
  for (size_t k = first; k + 2 < last; ++k) {
    if (T[k].lemma != "from" || T[k + 1].lemma != "the" || (T[k + 2].lemma != "left" && T[k + 2].lemma != "right"))
      continue;
    bool counting = k >= e && k <= e + 6;
    for (size_t q = k >= 4 ? k - 4 : 0; q < k && !counting; ++q) {
      const std::string& w = T[q].lemma;
      counting = w == "counting" || w == "counted" || w == "count" || w == "numbering" || w == "numbered" ||
                 w == "number" || T[q].text == "counting" || T[q].text == "numbering" || T[q].text == "numbered";
      if (counting)
        for (size_t z = q; z <= k + 2; ++z)
          if (T[z].kind == TokenKind::kWord) T[z].used = true;
    }
    if (!counting) continue;
    for (size_t z = k; z <= k + 2; ++z) T[z].used = true;
    // "from the right-hand kerb / side / edge"
    for (size_t z = k + 3; z < last && z < k + 6; ++z) {
      const std::string& w = T[z].lemma;
      if (w == "hand" || w == "side" || w == "curb" || w == "edge" || w == "shoulder" || w == "verge")
        T[z].used = true;
      else
        break;
    }
    return T[k + 2].lemma == "left";
  }
  return lane_numbering_side(T) > 0;
}

}  // namespace

// The text says its traffic drives on the left ("driving on the left", "left-hand traffic", a UK
// road).
static bool left_hand_traffic(const std::vector<Token>& T) {
  for (size_t k = 0; k < T.size(); ++k) {
    const std::string& w = T[k].lemma;
    if (w == "uk" || w == "britain" || w == "british" || w == "england" || w == "scotland" || w == "wales") return true;
    if ((w == "drive" || w == "keep" || T[k].text == "driving") && k + 3 < T.size() && T[k + 1].lemma == "on" &&
        T[k + 2].lemma == "the" && T[k + 3].lemma == "left")
      return true;
    // "left-hand traffic" (the tokenizer reads "left-hand" as "left").
    if (w == "left" && k + 1 < T.size() && T[k + 1].lemma == "traffic" && (k == 0 || T[k - 1].lemma != "the"))
      return true;
    if (w == "left" && k + 2 < T.size() && T[k + 1].lemma == "hand" &&
        (T[k + 2].lemma == "traffic" || T[k + 2].lemma == "drive"))
      return true;
  }
  return false;
}

namespace {

// The side lane 1 is on when the text says how its lanes are numbered: +1 the left, -1 the right, 0 not
// said. "numbered / counted from the median / the central reservation / the kerb / the left", "lane 1
// is next to the central reservation", "lane 1, the nearside lane", "lane 1 = rightmost", "(lane 1 on
// the right)"; the median, the centre line and the offside / fast lane are on the left (on the right
// when driving on the left), the kerb, the nearside and the slow lane on the right (the left). With no
// such words, a text that drives on the left numbers from the kerb (lane 1 the leftmost, as on UK
// motorways). Marks the words it read.
int lane_numbering_side(std::vector<Token>& T) {
  const bool lht = left_hand_traffic(T);
  auto side_word = [lht](const std::string& w) {
    if (w == "left" || w == "leftmost") return 1;
    if (w == "right" || w == "rightmost") return -1;
    if (w == "median" || w == "central" || w == "centre" || w == "center" || w == "middle" || w == "offside" ||
        w == "outside" || w == "fast" || w == "passing" || w == "overtaking" || w == "reservation")
      return lht ? -1 : 1;
    if (w == "curb" || w == "kerbside" || w == "curbside" || w == "nearside" || w == "inside" || w == "slow" ||
        w == "shoulder" || w == "verge" || w == "edge")
      return lht ? 1 : -1;
    return 0;
  };
  auto filler = [](const Token& t) {
    const std::string& w = t.lemma;
    return w == "be" || w == "the" || w == "," || w == "being" || w == "on" || w == "at" || w == "next" || w == "to" ||
           w == "nearest" || w == "closest" || w == "adjacent" || w == "beside" || w == "by" || w == "of" || w == "a" ||
           t.kind == TokenKind::kNumber;
  };
  int side = 0;
  for (size_t k = 0; k + 2 < T.size(); ++k) {
    const std::string& w = T[k].lemma;
    const bool counting = w == "numbered" || w == "counted" || T[k].text == "numbered" || T[k].text == "counted" ||
                          T[k].text == "counting" || T[k].text == "numbering";
    if (counting) {
      size_t q = k + 1;
      while (q < T.size() && q < k + 4 &&
             (T[q].lemma == "from" || T[q].lemma == "the" || T[q].lemma == "lane" || T[q].lemma == "outward" ||
              T[q].lemma == "up"))
        ++q;
      // ("from the left" in another sentence or clause: "Counting from the left, ...; a van in lane 2 ...")
      // "numbered left to right", "numbering right-to-left": the side it starts from, with no "from the".
      const bool to_side = q == k + 1 && q + 2 < T.size() && T[q + 1].lemma == "to" && side_word(T[q].lemma) != 0 &&
                           side_word(T[q + 2].lemma) == -side_word(T[q].lemma);
      if (to_side) T[q + 1].used = T[q + 2].used = true;
      if (q < T.size() && (q > k + 1 || to_side) && T[q - 1].lemma != "lane" && side_word(T[q].lemma) != 0) {
        for (size_t z = k; z <= q; ++z) T[z].used = true;
        if (q + 1 < T.size() && T[q + 1].lemma == "reservation") T[q + 1].used = true;
        if (side == 0) side = side_word(T[q].lemma);
      }
    }
    // "lane 1 is next to the central reservation", "lane 1, the nearside lane", "lane 1 = rightmost".
    if (w == "lane" && T[k + 1].kind == TokenKind::kNumber && T[k + 1].number == 1) {
      size_t q = k + 2;
      // "lane 1 of 2 (rightmost)": "of" and its count, then the word.
      while (q < T.size() && q < k + 9 && T[q].kind != TokenKind::kPunct && filler(T[q]) &&
             !(T[q].kind == TokenKind::kNumber && T[q - 1].lemma != "of"))
        ++q;
      while (q < T.size() && q < k + 9 && T[q].text == ",") ++q;
      while (q < T.size() && q < k + 9 && filler(T[q]) && T[q].kind != TokenKind::kNumber) ++q;
      if (q < T.size() && side_word(T[q].lemma) != 0 && T[q].lemma != "middle") {
        for (size_t z = k; z <= q; ++z) T[z].used = true;
        // "the nearside (leftmost) lane": the second word says the same.
        if (q + 1 < T.size() && side_word(T[q + 1].lemma) != 0) T[q + 1].used = true;
        if (q + 1 < T.size() && T[q + 1].lemma == "reservation") T[q + 1].used = true;
        if (side == 0) side = side_word(T[q].lemma);
      }
    }
  }
  return side != 0 ? side : lht ? 1 : 0;
}

}  // namespace

void Scanner::build_rules() {
  auto& T = toks_;
  auto emit_maneuver = [](Maneuver man) {
    return [man](Scanner& s, const Match& m) { s.emit(maneuver_event(s, m, man)); };
  };
  // Standing, at a junction ("stuck at the lights", "waiting at the stop line", "waiting to turn").
  auto standing_at_junction = [&T](Scanner& s, const Match& m) {
    s.emit(maneuver_event(s, m, Maneuver::kStationary));
    Event e = s.ev(Ev::kMapIntersection, m);
    // "waits at / on the stop line", "sits at its give-way line": right at the junction (as "at the stop line").
    bool at = false, line = false;
    for (size_t k = m.begin; k < m.end; ++k) {
      at = at || T[k].lemma == "at" || T[k].lemma == "on";
      line = line || T[k].lemma == "line";
    }
    if (at && line) e.mode = 1;
    s.emit(e);
  };
  auto turn = [&T](Scanner& s, const Match& m) {
    const int side = side_of(T, m);
    s.emit(maneuver_event(s, m, side > 0 ? Maneuver::kTurnLeft : side < 0 ? Maneuver::kTurnRight : Maneuver::kTurnAny));
  };
  auto change = [&T](Scanner& s, const Match& m) {
    const int side = side_of(T, m);
    s.emit(maneuver_event(s, m,
                          side > 0   ? Maneuver::kChangeLeft
                          : side < 0 ? Maneuver::kChangeRight
                                     : Maneuver::kChangeAny));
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
      // "directly behind it", "right behind the bus": like "behind", the next mention when there is one.
      if (s.tokens()[m.end - 1].lemma == "behind") e.wants_object = true;
      s.emit(e);
    };
  };
  // "gets undertaken, passed on the right, by X", "is overtaken, on the left, by X": a passive verb's "by" after
  // an apposition between commas (no vehicle in it); its side is the verb's. Returns where "by" is (else q).
  auto apposition_by = [&T](Scanner& s, size_t q, int& side) -> size_t {
    if (!s.in_range(q) || T[q].text != ",") return q;
    for (size_t r = q + 1; r < q + 8 && s.in_range(r + 1); ++r) {
      if (T[r].kind == TokenKind::kPunct && T[r].text != ",") return q;
      if (T[r].kind == TokenKind::kWord && is_vehicle_noun(T[r].lemma)) return q;
      if (T[r].text != "," || T[r + 1].lemma != "by" || T[r + 1].used) continue;
      for (size_t z = q + 1; z < r; ++z) {
        if (T[z].lemma == "left") side = 1;
        if (T[z].lemma == "right") side = -1;
      }
      for (size_t z = q; z <= r; ++z) T[z].used = true;
      return r + 1;
    }
    return q;
  };
  auto interaction = [&T, apposition_by](Interaction k, bool wants_object) {
    return [&T, k, wants_object, apposition_by](Scanner& s, const Match& m) {
      Event e = s.ev(Ev::kInteraction, m);
      e.ival = static_cast<int>(k);
      e.wants_object = wants_object;
      // Passive: "is overtaken by X", "followed by X"; also with the side between ("gets
      // overtaken on the left by X", "passed on the right by X").
      int side = 0;
      size_t q = apposition_by(s, m.end, side);
      if (s.in_range(q + 2) && T[q].lemma == "on" && !T[q].used) {
        size_t r = q + 1;
        if (T[r].lemma == "the" || T[r].lemma == "our" || T[r].lemma == "my" || T[r].lemma == "its") ++r;
        // "on its right side by", "on the left flank by": the side named with its noun.
        const size_t n = s.in_range(r + 2) && (T[r + 1].lemma == "side" || T[r + 1].lemma == "flank") ? 1 : 0;
        if (s.in_range(r + 1 + n) && (T[r].lemma == "left" || T[r].lemma == "right") && T[r + 1 + n].lemma == "by" &&
            !T[r + 1 + n].used) {
          side = T[r].lemma == "left" ? 1 : -1;
          for (size_t z = q; z <= r + n; ++z) T[z].used = true;
          q = r + 1 + n;
        }
      }
      // "hit from behind by a van", "struck from the rear by X".
      if (side == 0 && s.in_range(q + 2) && T[q].lemma == "from" && !T[q].used) {
        size_t r = q + 1;
        if (T[r].lemma == "the") ++r;
        if (s.in_range(r + 1) && (T[r].lemma == "behind" || T[r].lemma == "rear" || T[r].lemma == "back") &&
            T[r + 1].lemma == "by" && !T[r + 1].used) {
          for (size_t z = q; z <= r; ++z) T[z].used = true;
          q = r + 1;
        }
      }
      // "is (itself) followed at 10 m by X", "gets closely tailed from 5 metres by X": a placement between
      // the participle and "by" (the placement stays the scanner's, for X).
      size_t by = q;
      if (side == 0 && s.in_range(q) && T[q].lemma != "by" && m.begin >= 1) {
        const size_t b1 = m.begin - 1;
        const bool aux =
            T[b1].lemma == "be" || T[b1].lemma == "get" || T[b1].lemma == "being" ||
            (b1 >= 1 && (T[b1 - 1].lemma == "be" || T[b1 - 1].lemma == "get") && T[b1].kind == TokenKind::kWord);
        static const std::set<std::string> kBetween = {
            "at", "a",     "an",   "distance", "of",      "about", "around", "some",   "roughly", "just", "only",
            "m",  "meter", "foot", "yard",     "closely", "close", "from",   "behind", "the",     "rear", "#"};
        for (size_t r = q; aux && r < q + 6 && s.in_range(r) && T[r].kind != TokenKind::kPunct; ++r) {
          if (T[r].lemma == "by") {
            by = r;
            break;
          }
          if (T[r].used || !(T[r].kind == TokenKind::kNumber || kBetween.count(T[r].lemma))) break;
        }
      }
      if (by != q && !T[by].used) {
        T[by].used = true;
        e.passive = true;
        e.wants_object = true;
      } else if (s.in_range(q) && T[q].lemma == "by" && !T[q].used) {
        T[q].used = true;
        s.extra_end = q + 1;
        e.passive = true;
        e.wants_object = true;
        if (side != 0) e.mode = side > 0 ? 10 : 11;
      } else if (m.begin >= 1) {
        // "we were overtaken", "the ego got rear-ended", "it was struck from behind": a participle after
        // "be" / "get" with no "by X"; someone not named acts on the subject.
        const size_t b1 = m.begin - 1;
        const bool aux = T[b1].lemma == "be" || T[b1].lemma == "get" ||
                         (b1 >= 1 && (T[b1 - 1].lemma == "be" || T[b1 - 1].lemma == "get") &&
                          T[b1].kind == TokenKind::kWord && !T[b1].used);
        bool participle = false;
        for (size_t z = m.begin; z < m.end; ++z) {
          const std::string& w = T[z].text;
          const bool ed =
              w.size() > 3 && (w.compare(w.size() - 2, 2, "ed") == 0 || w.compare(w.size() - 2, 2, "en") == 0);
          participle = participle || ed || w == "hit" || w == "struck" || w == "cut";
        }
        // (", by us,": a "by" the parser inverts later.)
        bool by_later = false;
        for (size_t z = q; z < q + 3 && s.in_range(z); ++z) by_later = by_later || T[z].lemma == "by";
        // ("is trapped behind a lorry", "got stuck in front of us": the participle has its object after it.)
        static const std::set<std::string> kObjectStart = {
            "behind", "a",  "an",   "the",  "our", "my",   "his",    "her",       "their", "its",     "us", "me",
            "him",    "it", "them", "into", "to",  "with", "beside", "alongside", "next",  "between", "#"};
        const bool object_after =
            s.in_range(q) && (kObjectStart.count(T[q].lemma) > 0 || is_vehicle_noun(T[q].lemma) ||
                              (T[q].lemma == "in" && s.in_range(q + 1) && T[q + 1].lemma == "front"));
        if (aux && participle && !by_later && !object_after) {
          e.passive = true;
          e.no_agent = true;
          e.wants_object = false;
          // "struck from behind", "hit from the rear": where the one who acts comes from (it is behind).
          if (side == 0 && s.in_range(q + 1) && T[q].lemma == "from" && !T[q].used) {
            size_t r = q + 1;
            if (T[r].lemma == "the") ++r;
            if (s.in_range(r) && (T[r].lemma == "behind" || T[r].lemma == "rear" || T[r].lemma == "back"))
              for (size_t z = q; z <= r; ++z) T[z].used = true;
          }
        }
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
  // A count of lanes of one kind: the number the pattern starts with ("three same-direction lanes").
  auto lanes_of = [&T](int mode) {
    return [&T, mode](Scanner& s, const Match& m) {
      Event e = s.ev(Ev::kMapLanes, m);
      e.ival = static_cast<int>(T[m.begin].number);
      e.mode = mode;
      s.emit(e);
    };
  };
  // A lane by its word: leftmost (inner) / rightmost (outer) / middle (center, central).
  auto lane_word = [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kLane, m);
    e.mode = kLaneWord;
    for (size_t k = m.begin; k < m.end; ++k) {
      const std::string& w = T[k].lemma;
      if (w == "leftmost" || w == "inner") e.word = "leftmost";
      if (w == "rightmost" || w == "outer") e.word = "rightmost";
      if (w == "middle" || w == "center" || w == "central") e.word = "middle";
    }
    s.emit(e);
    // "Rightmost lane of five,": the lanes of the ego's direction, the word "lanes" left out.
    const size_t n = m.end;
    if (T[n - 1].lemma == "of" && s.in_range(n) && T[n].kind == TokenKind::kNumber && T[n].number >= 1 &&
        T[n].number <= 8 && (n + 1 >= T.size() || T[n + 1].kind == TokenKind::kPunct)) {
      Event l = s.ev(Ev::kMapLanes, m);
      l.ival = static_cast<int>(T[n].number);
      l.mode = kLanesSame;
      s.emit(l);
      T[n].used = true;
      s.extra_end = n + 1;
    }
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
    static const std::set<std::string> kSudden = {"suddenly", "sudden",    "hard",    "sharply",  "abruptly", "harshly",
                                                  "heavily",  "emergency", "quickly", "urgently", "violently"};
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
  // "a left-turn queue / arrow / signal": a turn naming a place or a signal (a noun's modifier) is no turn
  // of its own; a junction.
  auto turn_unless_modifier = [&T, turn](Scanner& s, const Match& m) {
    static const std::set<std::string> kPlaces = {"queue", "arrow",  "signal", "light", "pocket", "bay",
                                                  "phase", "filter", "line",   "only",  "box"};
    if (m.end < T.size() && kPlaces.count(T[m.end].lemma)) {
      s.emit(s.ev(Ev::kMapIntersection, m));
      return;
    }
    turn(s, m);
  };
  add("left|right turn|turning", turn_unless_modifier);
  add("turn|turning to? @det? left|right", turn);
  add("take|hang @det? left|right", turn);
  // "makes a right on red", "did a quick left": the noun "a left / a right" is a turn (not "a right lane").
  add("make|do @det? quick|sharp|wide|hard|tight|fast|slow? left|right", [&T, turn](Scanner& s, const Match& m) {
    if (m.end < T.size() && (T[m.end].lemma == "lane" || T[m.end].lemma == "side" || T[m.end].lemma == "turn")) {
      for (size_t k = m.begin + 1; k < m.end; ++k) T[k].used = false;  // "makes a right lane change"
      s.extra_end = m.begin + 1;
      return;
    }
    turn(s, m);
  });
  // "a right on red": at a red light.
  add("on red", [&T](Scanner& s, const Match& m) {
    const std::string& w = m.begin > 0 ? T[m.begin - 1].lemma : std::string();
    if (w == "left" || w == "right" || w == "turn") s.emit(s.ev(Ev::kMapIntersection, m));
  });
  // "swings right into a side road", "pulls left onto the cross street": a turn there.
  add("swing|pull|veer|head|cut|go|swerve|dart|nip|turn left|right? into|onto @det? side|cross road|street", turn);
  add("swing|pull|veer|head|cut|go|swerve|dart|nip|turn left|right? into|onto @det? driveway|sidestreet", turn);
  // "swings left at the crossroads", "veers right at the junction", "bears left at the lights": a sideways verb
  // with a side at a junction is a turn there (not a lane change).
  add("swing|swings|swung|swinging|pull|veer|head|cut|swerve|bear|bears|bore|bearing|go|hang left|right "
      "at|into|through @det? junction|crossroad|crossroads|intersection|corner|light|lights|signal|signals",
      [turn](Scanner& s, const Match& m) {
        turn(s, m);
        s.emit(s.ev(Ev::kAtIntersection, m));
      });
  // "an unprotected left (across oncoming traffic)", "a protected right turn": a turn at a junction.
  add("unprotected|protected left|right turn?", [turn](Scanner& s, const Match& m) {
    turn(s, m);
    s.emit(s.ev(Ev::kMapIntersection, m));
  });
  add("take|hang|hangs|hung|hanging|make @det? first|second|third|next left|right", turn);
  add("hangs|hung|hanging @det? left|right", turn);
  add("turn", turn_unless_modifier);
  // A U-turn has no type of its own; Psi reads its heading change as a turn to its side (the left
  // unless the text says), so it is that turn, and still reported as not understood.
  auto u_turn = [&T](Scanner& s, const Match& m) {
    s.emit(maneuver_event(s, m, side_of(T, m) < 0 ? Maneuver::kTurnRight : Maneuver::kTurnLeft));
    Event e = s.ev(Ev::kUnsupported, m);
    e.word = "u-turn";
    s.emit(e);
  };
  add("u turn|turning", u_turn);
  add("u turn|turning to|towards @det? left|right", u_turn);
  add("left|right u turn", u_turn);
  add("turn around", u_turn);

  // -- Lane changes --
  add("change|switch lane further|over|back? to|toward|towards? @det? left|right", change);
  // "moves across two lanes to the left": one lane change in the code book (its side).
  add("change|move|shift|switch|cut|go|swing|drift|veer|swerve across|over # lane to|toward|towards @det? left|right",
      change);
  // "moves one lane left", "swings one lane right"; "... one lane over to the right" after its verb.
  add("change|switch|move|shift|swerve|veer|drift|steer|pull|cut|go|get|step|swing one|a lane over|further|farther? "
      "left|right",
      change);
  // "shifts ... one lane over to the right" after its verb; "a van two lanes over to my right" right after a
  // vehicle is where that vehicle is.
  add("# lane over to|toward|towards @det? left|right", [&T, change](Scanner& s, const Match& m) {
    if (m.begin > 0 && is_vehicle_noun(T[m.begin - 1].lemma)) {
      Event e = s.ev(Ev::kLane, m);
      e.mode = kLaneOffset;
      e.ival = side_of(T, m) * static_cast<int>(T[m.begin].number);
      s.emit(e);
      return;
    }
    change(s, m);
  });
  // "moves one lane over to the right", "shifts one lane to the left", "changes one lane to the left".
  add("change|switch|move|shift|swerve|veer|drift|steer|pull|cut|go|get|step one|a lane over|further|farther? "
      "to|toward|towards @det? left|right",
      change);
  // "moves right into the exit lane", "pulls left into the next lane".
  add("change|switch|move|shift|swerve|veer|drift|steer|pull|cut|go|get left|right into|onto|over", change);
  add("make|do|perform|execute? @det? quick|fast|sudden|slow|late|smooth|gentle? lane change|changing "
      "to|toward|towards @det? left|right",
      change);
  add("change|switch|move|shift|swerve|veer|pull|go|steer|drift|get|swing|duck|nip over|out|across into|to|onto @det? "
      "left|right lane",
      change);
  // The lane a vehicle starts in (lane a, numbered from the left or the right) and its change to lane b.
  auto from_lane_to_lane = [](Scanner& s, const Match& m, int a, int b, bool from_left) {
    Event e = s.ev(Ev::kLane, m);
    e.mode = from_left ? kLaneFromLeft : kLaneAbs;
    e.ival = a;
    s.emit(e);
    if (a != b) {
      const bool left = from_left ? b < a : b > a;
      s.emit(maneuver_event(s, m, left ? Maneuver::kChangeLeft : Maneuver::kChangeRight));
    }
  };
  // "from lane 3 to lane 2" (lanes counted from the right unless the text says from the left).
  // "from lane 1 (the rightmost) to lane 2": the lane word says which side lane 1 is on.
  add("from lane # @det? leftmost|rightmost? lane|one? to lane #", [&T, from_lane_to_lane](Scanner& s, const Match& m) {
    const int a = static_cast<int>(T[m.begin + 2].number), b = static_cast<int>(T[m.end - 1].number);
    bool from_left = false;
    for (size_t k = m.begin + 3; k + 3 < m.end; ++k)
      if (T[k].lemma == "leftmost" && a == 1) from_left = true;
    for (size_t k = m.end; k < std::min(T.size(), m.end + 6); ++k) {
      if (T[k].lemma == "left" && k > 0 && (T[k - 1].lemma == "the" || T[k - 1].lemma == "from")) from_left = true;
    }
    from_lane_to_lane(s, m, a, b, from_left);
  });
  // "lane 1 -> 2 of 2", "from lane 2 to lane 3 of 3": the lane it starts in, the change and the lanes (numbered
  // as the text says, else from the right).
  add("from? lane # to lane? # out? of #", [&T, from_lane_to_lane](Scanner& s, const Match& m) {
    std::vector<int> nums;
    for (size_t k = m.begin; k < m.end; ++k)
      if (T[k].kind == TokenKind::kNumber) nums.push_back(static_cast<int>(T[k].number));
    if (nums.size() != 3) return;
    const int a = nums[0], b = nums[1];
    const bool from_left = lanes_from_left(T, m.begin, m.end);
    from_lane_to_lane(s, m, a, b, from_left);
    Event l = s.ev(Ev::kMapLanes, m);
    l.ival = nums[2];
    l.mode = kLanesSame;
    s.emit(l);
  });
  // "takes the off-ramp (on the left)", "leaves the motorway by the exit ramp": a lane change onto the
  // ramp, to its side (the right unless the text says).
  auto off_ramp = [&T](Scanner& s, const Match& m) {
    int side = 0;
    for (size_t k = m.end; k + 2 < T.size() && k < m.end + 2; ++k) {
      if ((T[k].lemma == "on" || T[k].lemma == "to") && T[k + 1].lemma == "the" &&
          (T[k + 2].lemma == "left" || T[k + 2].lemma == "right") && !T[k].used) {
        side = T[k + 2].lemma == "left" ? 1 : -1;
        for (size_t z = k; z <= k + 2; ++z) T[z].used = true;
        s.extra_end = k + 3;
        break;
      }
    }
    for (size_t k = m.begin; k < m.end; ++k) {
      if (T[k].lemma == "left") side = 1;
      if (T[k].lemma == "right") side = -1;
    }
    Event e = maneuver_event(s, m, side > 0 ? Maneuver::kChangeLeft : Maneuver::kChangeRight);
    e.word = side != 0 ? "ramp" : "ramp?";  // onto a ramp (parser: the ego's ramp side; "?": the side a default)
    s.emit(e);
  };
  for (const char* ramp : {"off|exit ramp|road|lane", "offramp"}) {
    add(std::string("take|use|enter|follow|exit|leave|head|go|move|pull|steer|drive|turn|peel by|via|onto|into|at|"
                    "down|for|towards|toward|off|along? @det? left|right? ") +
            ramp,
        off_ramp);
    add(std::string("by|via @det? left|right? ") + ramp, off_ramp);
    // "moves from the right lane onto the off-ramp": the ramp after the lane it leaves.
    add(std::string("onto|into|toward|towards @det? left|right? ") + ramp, off_ramp);
  }
  // "exits the freeway (to the right)", "leaves the motorway", "takes the (next) exit": onto an off-ramp.
  add("exit|exits|exiting|exited|leave|leaves|leaving|left @det? highway|freeway|motorway|interstate|expressway|"
      "carriageway|turnpike|parkway",
      [off_ramp](Scanner& s, const Match& m) {
        off_ramp(s, m);
        s.emit(s.ev(Ev::kMapHighway, m));
      });
  add("take|takes|taking|took|taken @det? next|first|second? exit", off_ramp);
  add("stay|keep|remain|hold|sit in @det? left|right lane", [&T](Scanner& s, const Match& m) {
    s.emit(maneuver_event(s, m, Maneuver::kStraight));
    Event e = s.ev(Ev::kLane, m);
    e.mode = kLaneOffset;
    e.ival = side_of(T, m);
    e.word = "stay";  // after a lane change of its own: where it ends (parser)
    s.emit(e);
  });
  // "moves into our lane", "changes into ours": a merge into the ego's lane.
  add("change|switch|move|shift|swerve|veer|pull|cut|come|get|go|steer|drift|squeeze over|across|back? into|in "
      "our|my|ours|mine lane?",
      [](Scanner& s, const Match& m) {
        Event e = s.ev(Ev::kInteraction, m);
        e.ival = static_cast<int>(Interaction::kMerge);
        e.mode = 3;  // into the ego's lane
        s.emit(e);
      });
  add("change|switch|move|shift|merge|swerve|veer|pull|cut|go|steer|drift|squeeze over? to|into|onto|toward @det? "
      "left|right lane",
      change);
  add("change|switch|move|shift|merge|swerve|veer|pull|cut|go|steer|drift over? into|to|onto @det? lane to|on @det? "
      "left|right",
      change);
  add("change|switch|move|shift|swerve|veer|drift|steer over? to|toward @det? left|right side?", change);
  add("left|right lane change|changing", change);
  add("move|moves|moved|moving over|across", change);  // "moves over" (the side from the text, a signal or the road)
  add("change|switch lane", change);
  add("lane change|changing", change);
  add("lane change|changing to|towards? @det? left|right", change);  // "SUT: lane change left"
  // "changes from the middle lane into the right lane", "moves from the left lane over to the middle
  // one": the lane it starts in and a change towards the other.
  // The lanes by their traffic words too ("from the inside lane into the outside lane", "from the slow lane to
  // the fast one"): the fast / overtaking / offside / outside lane is next to the oncoming traffic (the
  // left, the right when driving on the left), the slow / inside / nearside / kerb lane at the kerb.
  add("from @det? middle|centre|center|central|left|right|leftmost|rightmost|fast|slow|passing|overtaking|outside|"
      "offside|nearside|inside|kerb|curb lane into|to|onto|over|across to? @det? "
      "middle|centre|center|central|left|right|leftmost|rightmost|fast|slow|passing|overtaking|outside|offside|"
      "nearside|inside|kerb|curb lane|one",
      [&T](Scanner& s, const Match& m) {
        const bool lht = left_hand_traffic(T);
        auto word = [lht](const std::string& w) {
          if (w == "left" || w == "leftmost") return std::string("leftmost");
          if (w == "right" || w == "rightmost") return std::string("rightmost");
          if (w == "fast" || w == "passing" || w == "overtaking" || w == "outside" || w == "offside")
            return std::string(lht ? "rightmost" : "leftmost");
          if (w == "slow" || w == "nearside" || w == "inside" || w == "kerb" || w == "curb")
            return std::string(lht ? "leftmost" : "rightmost");
          return std::string("middle");
        };
        std::vector<std::string> lanes;
        for (size_t k = m.begin; k < m.end; ++k) {
          // ("passing", "overtaking": by their text, the lemmas are the verbs)
          const std::string& w =
              T[k].text == "passing" || T[k].text == "overtaking" || T[k].text == "inside" ? T[k].text : T[k].lemma;
          if (w == "middle" || w == "centre" || w == "center" || w == "central" || w == "left" || w == "right" ||
              w == "leftmost" || w == "rightmost" || w == "fast" || w == "slow" || w == "passing" ||
              w == "overtaking" || w == "outside" || w == "offside" || w == "nearside" || w == "inside" ||
              w == "kerb" || w == "curb")
            lanes.push_back(word(w));
        }
        if (lanes.size() != 2 || lanes[0] == lanes[1]) return;
        const bool left = lanes[1] == "leftmost" || (lanes[1] == "middle" && lanes[0] == "rightmost");
        Event e = s.ev(Ev::kLane, m);
        e.mode = kLaneWord;
        e.word = lanes[0];
        s.emit(e);
        s.emit(maneuver_event(s, m, left ? Maneuver::kChangeLeft : Maneuver::kChangeRight));
      });
  add("pull over", [](Scanner& s, const Match& m) {
    s.emit(maneuver_event(s, m, Maneuver::kChangeRight));
    Event e = s.ev(Ev::kTrend, m);
    e.ival = static_cast<int>(Trend::kStopping);
    s.emit(e);
  });
  // A return needs "back" or "return" or the lane's own word: "merges into our lane" is a merge.
  add("return to|into @det? original|own|previous|former|old|initial? lane", map_event(Ev::kReturnLane));
  add("go|move|merge|cut|pull|come|get|swerve back to|into @det? original|own|previous|former|old|initial? lane",
      map_event(Ev::kReturnLane));
  add("go|move|merge|cut|pull|come|get|swerve to|into @det? original|own|previous|former|old|initial lane",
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
  add("go|drive|continue|keep|proceed|head|move|travel|cruise|ride|run|carry straight ahead|on?",
      emit_maneuver(Maneuver::kStraight));
  add("straight ahead|on|through?", emit_maneuver(Maneuver::kStraight));
  add("keep|stay|remain|maintain|hold|stick in|to|within? @det? current|own|same|original|present? lane|course",
      emit_maneuver(Maneuver::kStraight));
  add("go|drive|pass|continue|proceed|cross|move|travel|head|cruise straight? through|across|into @det? "
      "intersection|junction|crossroad",
      [](Scanner& s, const Match& m) {
        s.emit(maneuver_event(s, m, Maneuver::kStraight));
        s.emit(s.ev(Ev::kAtIntersection, m));
      });

  // -- Stops --
  add("come|bring|slow|brake|decelerate|roll|coast|glide|ease|drift down? "
      "hard|sharply|suddenly|quickly|abruptly|heavily|gently|gentle|gradually|slowly|smoothly|smooth? to @det? "
      "complete|full|gradual|gentle|smooth|sudden? stop|halt|standstill",
      [mark_sudden](Scanner& s, const Match& m) {
        Event e = s.ev(Ev::kTrend, m);
        e.ival = static_cast<int>(Trend::kStopping);
        mark_sudden(s, m, e);
        if (e.sudden) e.ival = static_cast<int>(Trend::kSuddenBrake);
        s.emit(e);
      });
  // A stop that follows motion: "stop behind it", "have to stop", "stops at the line", "pulls up",
  // "is stopped by the end".
  auto stopping = [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kTrend, m);
    e.ival = static_cast<int>(Trend::kStopping);
    s.emit(e);
  };
  // "has to stop", "must stop" (a stop to come); "has stopped" is the state (below).
  add("have|need|must to stop|halt|brake", stopping);
  add("need|must stop|halt|brake", stopping);
  add("stop|halt behind", [&T](Scanner& s, const Match& m) {
    // "three cars stopped behind us": a state of the vehicles just named; "we stop behind it": a halt.
    const std::string& w = T[m.begin].text;
    const bool state =
        w.size() > 2 && w.compare(w.size() - 2, 2, "ed") == 0 && m.begin > 0 && is_vehicle_noun(T[m.begin - 1].lemma);
    Event e = s.ev(state ? Ev::kManeuver : Ev::kTrend, m);
    e.ival = state ? static_cast<int>(Maneuver::kStationary) : static_cast<int>(Trend::kStopping);
    s.emit(e);
    Event r = s.ev(Ev::kRel, m);
    r.ival = static_cast<int>(Rel::kBehind);
    r.wants_object = true;
    s.emit(r);
  });
  add("stop|halt at @det? stop? line|lights|light|signal|junction|intersection|crossroad",
      [&T](Scanner& s, const Match& m) {
        // "stops at the line": comes to a stop; "stopped at the lights" (a state): waits.
        const std::string& w = T[m.begin].text;
        const bool state = w.size() > 2 && w.compare(w.size() - 2, 2, "ed") == 0;
        Event e = s.ev(state ? Ev::kManeuver : Ev::kTrend, m);
        e.ival = state ? static_cast<int>(Maneuver::kStationary) : static_cast<int>(Trend::kStopping);
        s.emit(e);
        s.emit(s.ev(Ev::kMapIntersection, m));
      });
  add("pull|draw up", stopping);
  // "the straight-through lane", "the straight-ahead lane": a lane's name, not a manoeuvre.
  add("straight through|ahead|on lane|lanes", [](Scanner& s, const Match& m) {
    (void)s;
    (void)m;
  });
  add("bus stop|shelter|lane", [&T](Scanner& s, const Match& m) {  // a place, not a vehicle
    (void)s;
    (void)T;
    (void)m;
  });
  add("be stop|stationary|halted by @det? end", stopping);
  add("stop|halt", [mark_sudden](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kStopVerb, m);
    mark_sudden(s, m, e);
    s.emit(e);
  });
  // "the car in front is stopping (suddenly)", "we are halting": a progressive is a stop under way, not the state.
  add("be stopping|halting", [mark_sudden](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kTrend, m);
    e.ival = static_cast<int>(Trend::kStopping);
    mark_sudden(s, m, e);
    if (e.sudden) e.ival = static_cast<int>(Trend::kSuddenBrake);
    s.emit(e);
  });
  add("be|remain|stay|sit|stand stop|park|stationary|idle|still|motionless|immobile|waiting|standing",
      emit_maneuver(Maneuver::kStationary));
  add("park|stationary|standstill|motionless|idle|immobile", emit_maneuver(Maneuver::kStationary));
  add("stand still", emit_maneuver(Maneuver::kStationary));
  add("at rest", emit_maneuver(Maneuver::kStationary));
  add("not move|moving", emit_maneuver(Maneuver::kStationary));
  add("hold|held at|back", emit_maneuver(Maneuver::kStationary));
  add("stay put", emit_maneuver(Maneuver::kStationary));
  add("break down", emit_maneuver(Maneuver::kStationary));  // "a lorry broke down ahead", "has broken down"
  add("stall", emit_maneuver(Maneuver::kStationary));       // "stalls at the green light"
  // "a lorry is blocking our lane": standing in it.
  add("block|blocks|blocking|blocked @det? lane|road|way|carriageway|street|junction",
      emit_maneuver(Maneuver::kStationary));
  // "we're sat behind a bus", "a van is stood in the road": the British state forms.
  add("be sat|stood", emit_maneuver(Maneuver::kStationary));
  // "stuck at the lights", "queued at the signal": waiting there.
  add("stuck|queued|queuing|waiting|sitting|held|stopped|stationary|idling|idle at @det? red? "
      "light|lights|signal|signals|stoplight|stoplights",
      standing_at_junction);
  add("not move|moving at all", emit_maneuver(Maneuver::kStationary));
  // "sitting at the stop line", "waits at its give-way line", "idling at the junction": standing
  // there, at a junction.
  add("stuck|queued|queuing|waiting|wait|waits|waited|sitting|sits|sit|held|stopped|stationary|idling|idles|idle "
      "at|on|behind @det? stop|give|giveway? way? line|junction|crossroad|crossroads|intersection",
      standing_at_junction);
  // "cross traffic has stopped", "the queue had stopped": the perfect is the state (standing).
  add("have|has|had already? stopped|halted|stalled", emit_maneuver(Maneuver::kStationary));
  // "a van opposite", "the lorry opposite us": a vehicle facing us (oncoming).
  add("opposite", [&T](Scanner& s, const Match& m) {
    if (m.begin == 0 || !is_vehicle_noun(T[m.begin - 1].lemma)) return;
    Event e = s.ev(Ev::kHeading, m);
    e.ival = static_cast<int>(Heading::kOpposite);
    s.emit(e);
  });
  // "the light turns green", "it goes amber": the signal changes (no vehicle turns); a junction.
  add("turn|go|change|switch|flick to? green|amber|yellow|red", map_event(Ev::kMapIntersection));
  // "when the lights change", "as the signal changes": a signal, so a junction.
  add("light|lights|signal|signals|stoplight change|changes|changed|changing", map_event(Ev::kMapIntersection));
  add("light|lights|signal|signals|stoplight be|stay|remain|stays|remains red",
      [](Scanner& s, const Match& m) { s.emit(s.ev(Ev::kEgoRed, m)); });
  // "ego second in a line of three cars", "we're the third vehicle in a queue of five": the position
  // and the queue's length (the ego one of them).
  add("be? @det? first|second|third|fourth|fifth|sixth|seventh|eighth|ninth|tenth car|vehicle|one? in @det? "
      "queue|line|row|convoy|column|string|platoon of # car|vehicle|truck|lorry|van|bus|suv|taxi|one?",
      [&T](Scanner& s, const Match& m) {
        Event e = s.ev(Ev::kQueuePos, m);
        for (size_t k = m.begin; k < m.end; ++k) {
          e.ival = std::max(e.ival, T[k].ordinal);
          if (T[k].kind == TokenKind::kNumber) e.dval = T[k].number;
        }
        if (e.dval < e.ival) e.dval = 0;
        s.emit(e);
      });
  // "our car is the third of five cars queued", "we're the second of four vehicles waiting at the light":
  // the ego's place in a queue of that many (the ego one of them); standing when they wait.
  add("be? @det? first|second|third|fourth|fifth|sixth|seventh|eighth|ninth|tenth|last of # "
      "car|vehicle|truck|lorry|van|bus|suv|taxi queued|queuing|queueing|waiting|stopped|stationary|standing|lined?",
      [&T](Scanner& s, const Match& m) {
        Mention* who = s.last_mention_item();
        if (!who || who->pron != Pron::kEgo) {
          for (size_t k = m.begin; k < m.end; ++k) T[k].used = false;
          s.extra_end = m.begin;
          return;
        }
        Event e = s.ev(Ev::kQueuePos, m);
        for (size_t k = m.begin; k < m.end; ++k) {
          e.ival = std::max(e.ival, T[k].ordinal);
          if (T[k].kind == TokenKind::kNumber) e.dval = T[k].number;
        }
        for (size_t k = m.begin; k < m.end; ++k)
          if (T[k].lemma == "last") e.ival = static_cast<int>(e.dval);
        if (e.dval < e.ival || e.ival < 1) return;
        s.emit(e);
        const std::string& state = T[m.end - 1].text;
        if (state != "car" && T[m.end - 1].kind == TokenKind::kWord && !is_vehicle_noun(T[m.end - 1].lemma))
          s.emit(maneuver_event(s, m, Maneuver::kStationary));
      });
  // "(a queue of six waits at the lights and) the ego is the last one in line": at the back of the queue
  // named before, standing with it.
  add("be? @det? last car|vehicle|one? in @det? queue|line", [](Scanner& s, const Match& m) {
    Event r = s.ev(Ev::kRel, m);
    r.ival = static_cast<int>(Rel::kBehind);
    r.to_last_group = true;
    s.emit(r);
    s.emit(maneuver_event(s, m, Maneuver::kStationary));
  });
  // "we are the fourth car in the queue", "is first in line".
  add("be? @det? first|second|third|fourth|fifth|sixth|seventh|eighth|ninth|tenth car|vehicle|one? in @det? queue|line",
      [&T](Scanner& s, const Match& m) {
        Event e = s.ev(Ev::kQueuePos, m);
        for (size_t k = m.begin; k < m.end; ++k) e.ival = std::max(e.ival, T[k].ordinal);
        s.emit(e);
      });
  // "the ego is the fifth vehicle in the left-turn lane", "I'm the third car in the right lane": the ego's place
  // in the line of its lane (the lane left to the lane rules).
  add("be @det? first|second|third|fourth|fifth|sixth|seventh|eighth|ninth|tenth car|vehicle|one",
      [&T](Scanner& s, const Match& m) {
        Mention* who = s.last_mention_item();
        bool lane = false;
        for (size_t k = m.end + 1; k < T.size() && k < m.end + 6 && T[k].kind == TokenKind::kWord; ++k)
          lane = lane || T[k].lemma == "lane";
        if (!who || who->pron != Pron::kEgo || m.end >= T.size() || T[m.end].lemma != "in" || !lane) {
          for (size_t k = m.begin; k < m.end; ++k) T[k].used = false;
          s.extra_end = m.begin;
          return;
        }
        Event e = s.ev(Ev::kQueuePos, m);
        for (size_t k = m.begin; k < m.end; ++k) e.ival = std::max(e.ival, T[k].ordinal);
        s.emit(e);
      });
  // "we're the third car waiting at the red light": a queue position at a junction.
  add("be @det? first|second|third|fourth|fifth|sixth|seventh|eighth|ninth|tenth car|vehicle|one "
      "waiting|stopped|queued|queuing|standing|stationary|sitting at|in|before",
      [&T](Scanner& s, const Match& m) {
        Event e = s.ev(Ev::kQueuePos, m);
        for (size_t k = m.begin; k < m.end; ++k) e.ival = std::max(e.ival, T[k].ordinal);
        e.mode = 1;
        s.emit(e);
        s.emit(maneuver_event(s, m, Maneuver::kStationary));
      });
  add("stay|stays|stayed|staying put in|within @det? own|current|same? lane", emit_maneuver(Maneuver::kStraight));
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
  // Speed as a thing lost: "loses speed", "shedding pace", "bleeds off momentum", "scrubs off speed".
  add("lose|shed|bleed|scrub off|away? @det? speed|velocity|pace|momentum", trend(Trend::kSlowDown));
  // "the AV coasts", "freewheeling": rolling off the throttle, so losing speed (not "to a stop": a stop;
  // not "the coast road").
  add("coast|freewheel|freewheels|freewheeling|freewheeled", [&T](Scanner& s, const Match& m) {
    if (m.begin > 0 && (T[m.begin - 1].lemma == "the" || T[m.begin - 1].lemma == "a")) return;
    if (s.in_range(m.end) && (T[m.end].lemma == "road" || is_vehicle_noun(T[m.end].lemma))) return;
    Event e = s.ev(Ev::kTrend, m);
    e.ival = static_cast<int>(Trend::kSlowDown);
    s.emit(e);
  });
  add("hit|slam|apply on? @det? brake", [mark_sudden](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kTrend, m);
    mark_sudden(s, m, e);
    e.ival = static_cast<int>(e.sudden || s.tok(static_cast<int>(m.begin)).lemma == "slam" ? Trend::kSuddenBrake
                                                                                           : Trend::kSlowDown);
    s.emit(e);
  });
  add("emergency|hard|sudden brake|braking|stop", trend(Trend::kSuddenBrake));
  add("speed up", trend(Trend::kSpeedUp));
  add("accelerate|acceleration", trend(Trend::kSpeedUp));
  add("pick up @det? speed|pace", trend(Trend::kSpeedUp));
  add("gain|increase|raise @det? speed|velocity", trend(Trend::kSpeedUp));
  add("at? @det? constant|steady|stable|uniform|consistent|fixed|unchanged speed|velocity|pace",
      trend(Trend::kConstant));
  add("maintain|keep|hold @det? speed|velocity|pace", trend(Trend::kConstant));
  // "maintaining 60 km/h", "holding 50 mph": a constant speed (the speed is read by its own rule).
  add("maintain|maintaining|maintains|maintained|holding|sustain|sustaining", [&T](Scanner& s, const Match& m) {
    if (!s.in_range(m.end) || T[m.end].kind != TokenKind::kNumber) return;
    Event e = s.ev(Ev::kTrend, m);
    e.ival = static_cast<int>(Trend::kConstant);
    s.emit(e);
  });
  // "I was doing 10 mph, and the car in front was doing the same": the same speed as the vehicle before
  // (only after a speed in the text: "the bus does the same" after a turn is not a speed).
  add("be? do|doing|go|going|travel|travelling|traveling|drive|driving the same|likewise",
      [&T](Scanner& s, const Match& m) {
        bool speed_before = false;
        for (size_t k = m.begin >= 30 ? m.begin - 30 : 0; k + 1 < m.begin; ++k) {
          const std::string& u = T[k + 1].lemma;
          speed_before = speed_before || (T[k].kind == TokenKind::kNumber && (u == "mps" || u == "kmh" || u == "kph" ||
                                                                              u == "mph" || u == "km" || u == "mile"));
        }
        // "going the same way", "doing the same speed": other rules read those; the same action without a
        // speed before it ("the truck behind us does the same").
        const std::string next = m.end < T.size() ? T[m.end].lemma : std::string();
        const bool noun_after = next == "way" || next == "direction" || next == "route" || next == "lane" ||
                                next == "speed" || next == "pace" || next == "velocity" || next == "road" ||
                                next == "thing" || next == "manoeuvre" || next == "maneuver";
        if (!speed_before || noun_after) {
          size_t verb = m.begin;
          if (T[verb].lemma == "be" && verb + 1 < m.end) ++verb;
          if (!noun_after && T[verb].lemma == "do") {
            s.emit(s.ev(Ev::kSameAction, m));
            return;
          }
          for (size_t k = verb; k < m.end; ++k) T[k].used = false;
          s.extra_end = verb > m.begin ? verb : m.begin;
          if (s.extra_end == m.begin) {
            T[m.begin].used = true;  // consume at least the first word; the rest is read again
            s.extra_end = m.begin + 1;
          }
          return;
        }
        s.emit(s.ev(Ev::kSameSpeedAs, m));
      });
  add("cruise", trend(Trend::kConstant));
  // "keeps pace with us", "stays level with the bus", "keeping abreast of the truck": the same speed as
  // the object.
  add("keep|stay|remain|hold|hang pace|level|abreast|even with|of|alongside", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kSameSpeedAs, m);
    e.wants_object = true;
    s.emit(e);
  });
  add("at? @det? same speed|velocity|pace as", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kSameSpeedAs, m);
    e.wants_object = true;
    s.emit(e);
  });
  add("crawl|creep|dawdle|trundle|trundles|trundling|trundled|amble|plod|plods|plodding|potter|pottering",
      speed_class(SpeedClass::kSlow));
  // "waiting to turn right": standing (the turn is after the window); at a junction.
  add("wait|waiting|waits|waited to turn|make|take @det? left|right turn?", standing_at_junction);
  add("inch forward|along?", speed_class(SpeedClass::kVerySlow));
  add("barely|hardly move|moving|crawl|creep", speed_class(SpeedClass::kVerySlow));
  add("at|doing? @det? walking|snail 's? pace|speed", speed_class(SpeedClass::kVerySlow));
  add("at|doing? @det? leisurely|gentle|relaxed|sedate pace|speed", speed_class(SpeedClass::kSlow));
  // "at a moderate / normal / medium / average speed": a town's ordinary speed (8.5-12 m/s).
  add("at|doing? @det? moderate|normal|medium|average|middling|regular|ordinary|reasonable pace|speed",
      speed_class(SpeedClass::kModerate));
  // "at normal city speed", "at a typical town pace", "at urban speed": a town's ordinary speed.
  add("at|doing? @det? moderate|normal|usual|typical|regular|ordinary? city|town|urban|suburban|residential "
      "pace|speed|speeds",
      speed_class(SpeedClass::kModerate));
  add("at @det? crawl|snail pace?", speed_class(SpeedClass::kVerySlow));
  // "flat out", "at top speed": the top speed bin (at least 20 m/s).
  auto top_speed = [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kSpeed, m);
    e.dval = 22.5;
    s.emit(e);
  };
  add("flat out", top_speed);
  // "doing a ton", "at over a ton": a hundred miles an hour (British).
  add("do|doing|at|over|past a|the ton", [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kSpeed, m);
    e.dval = to_mps(100, "mph");
    e.participle = T[m.begin].text == "doing";
    s.emit(e);
  });
  add("at @det? top|maximum speed", top_speed);
  add("at? full pelt|throttle|tilt", speed_class(SpeedClass::kFast));
  add("at @det? breakneck|reckless|excessive speed", speed_class(SpeedClass::kFast));
  add("at|doing? @det? highway|motorway|freeway|cruising speed|speeds", speed_class(SpeedClass::kHighway));
  add("match|matching @det? its|their|his|her|our speed|pace",
      [](Scanner& s, const Match& m) { s.emit(s.ev(Ev::kSameSpeedAs, m)); });
  add("at @det? same speed|velocity|pace", [](Scanner& s, const Match& m) { s.emit(s.ev(Ev::kSameSpeedAs, m)); });
  // "doing the same speed", "at about the same speed (as us)", "going roughly the same speed": the same
  // speed with an approximation or a motion verb before it (with "as": its object).
  add("at|doing|going|travelling|traveling|driving|moving|cruising|go|do|drive|travel|move|cruise "
      "about|roughly|approximately|nearly|almost|"
      "around|much|pretty|more|basically? @det? same speed|velocity|pace as?",
      [&T](Scanner& s, const Match& m) {
        Event e = s.ev(Ev::kSameSpeedAs, m);
        e.wants_object = T[m.end - 1].lemma == "as";
        s.emit(e);
      });
  add("do|does|did|is|are|was|were|am", [&T](Scanner& s, const Match& m) {  // "so do I", "so is the car on our left"
    if (m.begin > 0 && T[m.begin - 1].lemma == "so") s.emit(s.ev(Ev::kSameAction, m));
  });
  add("too|also|likewise|as well", [](Scanner& s, const Match& m) { s.emit(s.ev(Ev::kSameAction, m)); });
  // "the lorry in the next lane and our car both wait": every vehicle joined by "and" acts.
  add("both|all|together|along", [&T](Scanner& s, const Match& m) {
    // "along" only before "with" ("moves off along with the cars ahead").
    if (T[m.begin].lemma == "along" && !(s.in_range(m.end) && T[m.end].lemma == "with")) return;
    s.emit(s.ev(Ev::kGroupMark, m));
  });
  add("at? @det? low|slow|reduced speed", speed_class(SpeedClass::kSlow));
  add("fast|rapidly|speeding|speedily", speed_class(SpeedClass::kFast));
  add("at? @det? high|great|full speed", speed_class(SpeedClass::kFast));
  // "10 km/h faster than the ego": the difference before it.
  auto speed_difference = [&T](size_t b) -> double {
    if (b < 2 || T[b - 2].kind != TokenKind::kNumber) return 0;
    const std::string& u = T[b - 1].lemma;
    if (u != "mps" && u != "kmh" && u != "kph" && u != "mph") return 0;
    return to_mps(T[b - 2].number, u);
  };
  add("faster|quicker than?", [speed_difference](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kFasterThan, m);
    e.wants_object = true;
    e.dval = speed_difference(m.begin);
    s.emit(e);
  });
  add("slower than?", [speed_difference](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kSlowerThan, m);
    e.wants_object = true;
    e.dval = speed_difference(m.begin);
    s.emit(e);
  });
  // "twice our speed", "nearly double its speed", "half the ego's speed": a multiple of another's speed
  // (ours: the ego's).
  add("nearly|almost|about|roughly|approximately|around|over|more? than? twice|double|triple|half @det? our|my|its|"
      "their|ego|av 's? speed|pace|velocity",
      [&T](Scanner& s, const Match& m) {
        Event e = s.ev(Ev::kSameSpeedAs, m);
        for (size_t k = m.begin; k < m.end; ++k) {
          const std::string& w = T[k].lemma;
          if (w == "twice" || w == "double") e.dval = 2;
          if (w == "triple") e.dval = 3;
          if (w == "half") e.dval = 0.5;
          if (w == "our" || w == "my" || w == "ego" || w == "av") e.mode = kSpeedOfEgo;
        }
        if (T[m.begin].lemma == "nearly" || T[m.begin].lemma == "almost") e.dval *= 0.9;
        s.emit(e);
      });
  // Numeric speeds.
  // "a van doing 60 km/h", "a sedan going 30 mph", "an ambulance travelling at 90 km/h": the speed
  // of the noun before the participle, also when that noun is an object ("overtakes a van doing
  // 60 km/h", "hit by a sedan doing 30 km/h"), where a bare "at 50 km/h" stays the subject's.
  auto after_participle = [&T](size_t begin) {
    size_t q = begin;
    if (q > 0 && (T[q - 1].lemma == "at" || T[q - 1].lemma == "about" || T[q - 1].lemma == "around")) --q;
    if (q == 0) return false;
    const std::string& w = T[q - 1].text;
    return w == "doing" || w == "going" || w == "travelling" || w == "traveling" || w == "driving" || w == "moving" ||
           w == "cruising" || w == "running";
  };
  // "our speed of 30 km/h": the ego's speed, in any clause.
  auto of_ego_speed = [&T](size_t b) {
    return b >= 3 && T[b - 1].lemma == "of" &&
           (T[b - 2].lemma == "speed" || T[b - 2].lemma == "pace" || T[b - 2].lemma == "velocity") &&
           (T[b - 3].lemma == "our" || T[b - 3].lemma == "my");
  };
  add("# @vunit", [&T, after_participle, of_ego_speed](Scanner& s, const Match& m) {
    // "10 km/h faster than X": the difference, read by "faster".
    if (s.in_range(m.end) && (T[m.end].lemma == "faster" || T[m.end].lemma == "quicker" || T[m.end].lemma == "slower"))
      return;
    bool to = m.begin > 0 && (T[m.begin - 1].lemma == "to" || T[m.begin - 1].lemma == "until");
    // "set its initial speed to 9 m/s (and the lead vehicle's to 6 m/s)": a speed given, not reached.
    if (to && T[m.begin - 1].lemma == "to") {
      for (size_t k = m.begin - 1; k > 0 && k + 20 > m.begin && T[k - 1].text != "." && T[k - 1].text != ";"; --k) {
        const std::string& w = T[k - 1].lemma;
        const bool speed_noun = w == "speed" || w == "velocity";
        if (speed_noun && k >= 2 &&
            (T[k - 2].lemma == "initial" || T[k - 2].lemma == "starting" || T[k - 2].lemma == "start")) {
          to = false;
          T[k - 2].used = true;
        }
        if (T[k - 1].text == "set" || T[k - 1].text == "sets" || T[k - 1].text == "setting") {
          to = false;
          T[k - 1].used = true;
        }
        if (w == "accelerate" || w == "decelerate" || w == "slow" || w == "increase" || w == "reduce" || w == "drop" ||
            w == "raise" || w == "lower" || w == "brake" || w == "up" || w == "down")
          break;  // "accelerates to", "speeds up to", "raises its speed to": a speed reached
      }
    }
    Event e = s.ev(to ? Ev::kFinalSpeed : Ev::kSpeed, m);
    e.dval = to_mps(T[m.begin].number, T[m.begin + 1].lemma);
    e.participle = !to && after_participle(m.begin);
    if (!to && of_ego_speed(m.begin)) e.mode = kSpeedOfEgo;
    s.emit(e);
  });
  // "an oncoming lorry at 60 km/h, ego at 50": a bare speed after "at" / "doing" is in the unit
  // the text states for the other speeds (the one unit it uses; none or two: not a speed).
  // "Lane numbering left to right: 1, 2, 3, 4", "lanes numbered 1, 2 and 3": the numbers of the lanes, listed
  // from 1, are the lanes of the ego's direction (when the text names lanes just before the list).
  auto lane_list = [&T](Scanner& s, const Match& m) {
    if (T[m.begin].number != 1 || !s.in_range(m.begin + 2) || T[m.begin + 1].text != ",") return false;
    size_t k = m.begin, end = m.begin + 1;
    int n = 0;
    while (s.in_range(k) && T[k].kind == TokenKind::kNumber && (!T[k].used || k == m.begin) && T[k].number == n + 1 &&
           n < 8) {
      ++n;
      end = k + 1;
      if (!s.in_range(k + 2) || (T[k + 1].text != "," && T[k + 1].lemma != "and")) break;
      k += 2;
    }
    bool lanes_before = false;
    for (size_t q = m.begin; q > 0 && q + 8 > m.begin; --q) {
      if (T[q - 1].text == "." || T[q - 1].text == ";") break;
      lanes_before = lanes_before || T[q - 1].lemma == "lane";
    }
    if (n < 2 || !lanes_before) return false;
    for (size_t q = m.begin; q < end; ++q) T[q].used = true;
    s.extra_end = end;
    Event l = s.ev(Ev::kMapLanes, m);
    l.ival = n;
    l.mode = kLanesSame;
    s.emit(l);
    return true;
  };
  add("#", [&T, lane_list](Scanner& s, const Match& m) {
    if (lane_list(s, m)) return;
    const size_t n = m.begin;
    T[n].used = false;  // only the speed below takes the number
    if (n == 0 || T[n].number <= 0 || T[n].number > 200) return;
    // "at 50", "doing about 50", "at a sluggish six", "at roughly 60": up to two words of a
    // determiner, an approximation or an adjective between the verb and the number.
    auto is_lead = [](const Token& t) {
      const std::string& w = t.lemma;
      // ("do": "while we do 70", "I did about 50", "the truck does 60")
      return w == "at" || w == "doing" || w == "going" || w == "about" || w == "around" || t.text == "doing" ||
             t.text == "going" || w == "do" || w == "to";
    };
    size_t q = n - 1;
    for (int skip = 0; skip < 2 && !is_lead(T[q]) && q > 0; ++skip) {
      const Token& w = T[q];
      if (w.kind != TokenKind::kWord || is_vehicle_noun(w.lemma) || w.lemma == "and" || w.lemma == "than" ||
          w.lemma == "lane" || w.lemma == "exit" || w.lemma == "junction" || w.lemma == "intersection" ||
          w.lemma == "road" || w.lemma == "street" || w.lemma == "number" || w.lemma == "row") {
        return;
      }
      --q;
    }
    if (!is_lead(T[q])) return;
    if (n + 1 < T.size() && T[n + 1].kind == TokenKind::kWord) {  // "at 50 m", "at 30 degrees"
      // (A linking word after it is no unit: "drop to 20 for the roadworks", "up to about 60 and ...".)
      static const std::set<std::string> kLinks = {"and", "but", "then", "for",   "when",   "while", "as",
                                                   "so",  "in",  "on",   "until", "before", "after", "because"};
      if (!kLinks.count(T[n + 1].lemma)) return;
    }
    std::string unit;
    for (size_t k = 0; k + 1 < T.size(); ++k) {
      if (T[k].kind != TokenKind::kNumber) continue;
      std::string u = T[k + 1].lemma;
      // A unit written out: "thirty miles an hour", "12 metres per second", "40 km per hour".
      if ((u == "meter" || u == "kilometer" || u == "km" || u == "mile") && k + 3 < T.size() &&
          (T[k + 2].lemma == "per" || T[k + 2].lemma == "an" || T[k + 2].lemma == "a") &&
          (T[k + 3].lemma == "second" || T[k + 3].lemma == "hour")) {
        u = u == "meter" ? "mps" : u == "mile" ? "mph" : "kmh";
      }
      if (u == "kph") u = "kmh";
      if (u != "mps" && u != "kmh" && u != "mph") continue;
      if (!unit.empty() && unit != u) return;
      unit = u;
    }
    // No unit anywhere: "sitting at a steady seventy" on a motorway, "doing well over eighty" on the
    // interstate. Roads (and vehicles) named only where speeds are in miles an hour say the unit: mph.
    if (unit.empty()) {
      for (size_t k = 0; k < T.size() && unit.empty(); ++k) {
        const std::string& w = T[k].lemma;
        if (w == "motorway" || w == "carriageway" || w == "lorry" || w == "freeway" || w == "interstate" ||
            (w == "slip" && k + 1 < T.size() && T[k + 1].lemma == "road"))
          unit = "mph";
      }
    }
    if (unit.empty()) return;
    // "had to drop to 20", "built my speed up to about 60": a speed reached, after a verb of a speed
    // change in the clause ("to" alone is no speed: "lane 2 to 3", "close to 40").
    const size_t to_at = T[q].lemma == "to" ? q : q > 0 && T[q - 1].lemma == "to" ? q - 1 : T.size();
    bool to = false;
    if (to_at < T.size()) {
      for (size_t k = to_at; k > 0 && k + 8 > to_at && T[k - 1].text != "." && T[k - 1].text != ";"; --k) {
        const std::string& w = T[k - 1].lemma;
        if (w == "accelerate" || w == "decelerate" || w == "slow" || w == "increase" || w == "reduce" || w == "drop" ||
            w == "raise" || w == "lower" || w == "brake" || w == "up" || w == "down" || w == "build" || w == "built" ||
            w == "speed" || w == "fall" || w == "ease") {
          to = true;
          if (w == "drop" || w == "build" || w == "built" || w == "fall" || w == "ease") T[k - 1].used = true;
          break;
        }
      }
      if (!to && T[q].lemma == "to") return;
    }
    T[n].used = true;
    Event e = s.ev(to ? Ev::kFinalSpeed : Ev::kSpeed, m);
    e.dval = to_mps(T[n].number, unit);
    // "a van doing a steady 40": the speed of the noun before the participle.
    e.participle = T[q].text == "doing" || T[q].text == "going" ||
                   (q > 0 && (T[q - 1].text == "doing" || T[q - 1].text == "going"));
    s.emit(e);
    for (size_t k = q + 1; k < n; ++k) {
      if (T[k].lemma != "steady" && T[k].lemma != "constant") continue;
      T[k].used = true;  // "a steady 40": a constant speed
      Event c = s.ev(Ev::kTrend, m);
      c.ival = static_cast<int>(Trend::kConstant);
      s.emit(c);
    }
  });
  add("# meter|kilometer|km|mile per|an|a second|hour", [&T, of_ego_speed](Scanner& s, const Match& m) {
    const bool to = m.begin > 0 && (T[m.begin - 1].lemma == "to" || T[m.begin - 1].lemma == "until");
    Event e = s.ev(to ? Ev::kFinalSpeed : Ev::kSpeed, m);
    const std::string u = T[m.begin + 1].lemma;
    if (!to && of_ego_speed(m.begin)) e.mode = kSpeedOfEgo;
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
  // "at the ego's front-right", "in our rear left", "on the AV's back right": a region of the ego named by
  // the possessive (the ego the reference).
  add("at|to|on|in|off @det? ego|av|sut|vut|sv|hv 's? front left|right",
      rel_side(Rel::kFrontLeft, Rel::kFrontRight, false));
  add("at|to|on|in|off our|my front left|right", rel_side(Rel::kFrontLeft, Rel::kFrontRight, false));
  add("at|to|on|in|off @det? ego|av|sut|vut|sv|hv 's? rear|back left|right",
      rel_side(Rel::kBackLeft, Rel::kBackRight, false));
  add("at|to|on|in|off our|my rear|back left|right", rel_side(Rel::kBackLeft, Rel::kBackRight, false));
  add("to|on|in|at? @det? back|rear left|right of", rel_side(Rel::kBackLeft, Rel::kBackRight, true));
  // "... and ends up in front of it": where the vehicle is at the END of the window, not where it
  // starts (Event::mode kRelFinal; Entity::end_rel).
  auto final_rel = [](Rel r) {
    return [r](Scanner& s, const Match& m) {
      Event e = s.ev(Ev::kRel, m);
      e.ival = static_cast<int>(r);
      e.mode = kRelFinal;
      e.wants_object = true;
      s.emit(e);
    };
  };
  // "comes alongside on the left", "draws level on our right": where it ends, beside (the parser makes a
  // vehicle that starts in the ego's lane change lanes to that side).
  add("come|comes|came|coming|draw|draws|drew|drawing|pull|move|get|gets|got up? alongside|level|beside on|to @det? "
      "left|right",
      [&T](Scanner& s, const Match& m) {
        Event e = s.ev(Ev::kRel, m);
        e.ival = static_cast<int>(side_of(T, m) > 0 ? Rel::kLeft : Rel::kRight);
        e.mode = kRelFinal;
        s.emit(e);
      });
  add("end|ends|ended|ending|finish|finishes|finished|finishing up? directly|right|just|immediately|squarely? in front "
      "of",
      final_rel(Rel::kAhead));
  add("end|ends|ended|ending|finish|finishes|finished|finishing up? directly|right|just|immediately|squarely? ahead of",
      final_rel(Rel::kAhead));
  add("end|ends|ended|ending|finish|finishes|finished|finishing up? directly|right|just|immediately|squarely? behind",
      final_rel(Rel::kBehind));
  // "accelerates and pulls ahead of us", "draws ahead of the truck", "drops back behind us": where it
  // ends, by the motion that takes it there.
  add("pull|pulls|pulled|pulling|draw|draws|drew|drawing|edge|edges|edged|edging|surge|surges|surged|surging "
      "ahead of|past",
      final_rel(Rel::kAhead));
  add("drop|drops|dropped|dropping|fall|falls|fell|falling back behind", final_rel(Rel::kBehind));
  // "gets ahead of us", "noses in front of the bus", "slips behind the lorry": a verb of getting somewhere
  // with a placement is where the vehicle ends.
  add("get|gets|got|getting|nose|noses|nosed|nosing|slip|slips|slipped|slipping ahead of", final_rel(Rel::kAhead));
  add("get|gets|got|getting|nose|noses|nosed|nosing|slip|slips|slipped|slipping in front of", final_rel(Rel::kAhead));
  add("get|gets|got|getting|slip|slips|slipped|slipping behind", final_rel(Rel::kBehind));
  // "a wrong-way driver", "going the wrong way", "on the wrong side of the road": oncoming.
  add("wrong way|direction", heading(Heading::kOpposite));
  add("on @det? wrong side of? @det? road|carriageway?", heading(Heading::kOpposite));
  add("come|comes|came|coming|head|heads|headed|heading|drive|drives|drove|driving straight|directly|right? at",
      [&T](Scanner& s, const Match& m) {
        // Only at a vehicle ("straight at us"), not "at a constant speed" / "at 50 km/h" / "at the lights".
        const std::string n1 = m.end < T.size() ? T[m.end].lemma : std::string();
        const bool pron = n1 == "us" || n1 == "me" || n1 == "it" || n1 == "them" || n1 == "him" || n1 == "her";
        bool vehicle = false;
        for (size_t k = m.end; k < T.size() && k < m.end + 3 && !vehicle; ++k) {
          const std::string& w = T[k].lemma;
          vehicle = is_vehicle_noun(w) || w == "ego" || w == "av" || w == "sut";
        }
        if (!pron && !vehicle) {
          for (size_t k = m.begin + 1; k < m.end; ++k) T[k].used = false;
          s.extra_end = m.begin + 1;
          return;
        }
        Event e = s.ev(Ev::kHeading, m);
        e.ival = static_cast<int>(Heading::kOpposite);
        e.wants_object = true;
        s.emit(e);
      });
  add("in front of", rel(Rel::kAhead, true));
  add("ahead of", rel(Rel::kAhead, true));
  add("ahead|forward", rel(Rel::kAhead, false));
  add("in front", rel(Rel::kAhead, false));
  add("in|at @det? front", rel(Rel::kAhead, false));
  add("behind", rel(Rel::kBehind, true));  // takes the next mention when there is one
  add("in|at|to @det? back|rear of", rel(Rel::kBehind, true));
  // "waiting at the front / head of the queue": ahead of it (the counterpart of "at the back of").
  add("at|in @det? front|head of", rel(Rel::kAhead, true));
  add("at|in|to @det? back|rear", rel(Rel::kBehind, false));
  add("from behind", rel(Rel::kBehind, false));
  add("to|on|at|by @det? left|right side? of", rel_side(Rel::kLeft, Rel::kRight, true));
  add("left|right of", rel_side(Rel::kLeft, Rel::kRight, true));
  add("to|on|at|by @det? left|right side?", rel_side(Rel::kLeft, Rel::kRight, false));
  add("on|to its|his|her|their left|right side?", rel_side(Rel::kLeft, Rel::kRight, false));
  // "parked along the right kerb", "stopped at the kerb", "a row of cars by the curb": beside the road's
  // edge, the side stated, else the kerb's (the right; the left when the traffic drives on the left).
  auto at_kerb = [&T](Scanner& s, const Match& m) {
    int side = 0;
    for (size_t k = m.begin; k < m.end; ++k) {
      if (T[k].lemma == "left") side = 1;
      if (T[k].lemma == "right") side = -1;
    }
    if (side == 0) side = left_hand_traffic(T) ? 1 : -1;
    Event e = s.ev(Ev::kRel, m);
    e.ival = static_cast<int>(side > 0 ? Rel::kLeft : Rel::kRight);
    s.emit(e);
  };
  add("along|at|by|against|beside|alongside|on @det? left|right? curb|roadside|verge|shoulder side?", at_kerb);
  add("next to @det? left|right? curb|roadside|verge|shoulder side?", at_kerb);
  add("beside|alongside", rel(Rel::kBeside, true));
  add("flank by?", rel(Rel::kBeside, true));
  add("next to", rel(Rel::kBeside, true));
  // "(we are) approached from behind by X": the agent of a passive (the parser makes it the active).
  add("by", [&T](Scanner& s, const Match& m) {
    for (size_t r = m.begin; r >= 2 && r + 7 > m.begin; --r) {
      const Token& v = T[r - 1];
      if (v.kind != TokenKind::kWord || v.lemma == "and" || is_vehicle_noun(v.lemma)) return;
      const std::string& aux = T[r - 2].lemma;
      if (aux == "be" || aux == "get" || aux == "being" || aux == "been") {
        s.emit(s.ev(Ev::kPassiveBy, m));
        return;
      }
    }
  });
  // "pulls up beside us", "draws up alongside the bus": comes alongside (a place), not a stop.
  // At a light or line later in the clause it still stops there ("pulls up beside us at the lights").
  auto up_beside = [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kRel, m);
    e.ival = static_cast<int>(Rel::kBeside);
    e.wants_object = true;
    s.emit(e);
    for (size_t k = m.end; k < T.size() && T[k].kind != TokenKind::kPunct && T[k].lemma != "then"; ++k) {
      const std::string& w = T[k].lemma;
      if (w == "light" || w == "lights" || w == "signal" || w == "line" || w == "junction" || w == "intersection" ||
          w == "kerb" || w == "curb" || w == "crossroad") {
        Event t = s.ev(Ev::kTrend, m);
        t.ival = static_cast<int>(Trend::kStopping);
        s.emit(t);
        break;
      }
    }
  };
  add("pull|draw|come|roll up beside|alongside", up_beside);
  add("pull|draw|come|roll up next to", up_beside);
  add("adjacent to", rel(Rel::kBeside, true));
  add("level|abreast with|of", rel(Rel::kBeside, true));  // "drew level with us", "abreast of the truck"
  // "signals left and turns", "indicating right, it moves over", "with its left indicator on": the side of
  // the vehicle's turn or lane change when the text does not give it there.
  auto signal_side = [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kSignalSide, m);
    e.ival = side_of(T, m);
    s.emit(e);
  };
  add("signal|indicate|blink left|right", signal_side);
  add("with|put|puts|putting|switch|switches @det? left|right indicator|blinker|indicators|blinkers|signal on?",
      signal_side);
  add("@det? left|right indicator|blinker|indicators|blinkers on|flash|flashing|blinking|blink|come", signal_side);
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
  // "under 15 m", "less than 20 metres", "within 30 ft": a distance inside the bound; "more than / over 40 m":
  // beyond it.
  add("under|below|within|inside|less|fewer|more|over|beyond than? # @dunit", [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kDistance, m);
    const std::string& b = T[m.begin].lemma;
    const bool above = b == "more" || b == "over" || b == "beyond";
    e.dval = to_m(T[m.end - 2].number, T[m.end - 1].lemma) * (above ? 1.2 : 0.7);
    s.emit(e);
  });
  add("a|an|some? distance of # @dunit", [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kDistance, m);
    e.dval = to_m(T[m.end - 2].number, T[m.end - 1].lemma);
    s.emit(e);
  });

  // -- Lanes (of the ego: absolute; of the others: relative to the ego's lane) --
  // A lane after "into" / "onto" in a clause whose vehicle has no action yet is where it goes, whatever
  // the verb ("ducks into the right lane", "hops onto the fast lane", "eases into the leftmost of the three
  // lanes"): a lane change towards it (side +1 left / -1 right / 0 unknown), not the lane it starts in.
  auto lane_word_side = [](const std::string& w) { return w == "leftmost" ? 1 : w == "rightmost" ? -1 : 0; };
  auto into_lane = [&T](Scanner& s, const Match& m, int side) {
    if (T[m.begin].lemma != "into" && T[m.begin].lemma != "onto") return false;
    if (!s.clause_has_mention() || s.clause_has_action()) return false;
    s.emit(maneuver_event(s, m,
                          side > 0   ? Maneuver::kChangeLeft
                          : side < 0 ? Maneuver::kChangeRight
                                     : Maneuver::kChangeAny));
    return true;
  };
  add("in|into|on|from? @det? left|right lane", [&T, into_lane](Scanner& s, const Match& m) {
    if (into_lane(s, m, side_of(T, m))) return;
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
  // "into the lane to its left": where a lane change ends (into_lane); otherwise the lane it is in.
  add("into|onto @det? lane to|on @det? left|right", [&T, into_lane](Scanner& s, const Match& m) {
    if (into_lane(s, m, side_of(T, m))) return;
    Event e = s.ev(Ev::kLane, m);
    e.mode = kLaneOffset;
    e.ival = side_of(T, m);
    s.emit(e);
  });
  // A sideways move whose verb no rule knows ("hops over to the left", "shuffles over one lane to the right",
  // "scoots across a lane"): "over" / "across" / "out" with a side or a lane right after a word no rule read
  // is a lane change (the verb itself is still reported as not understood).
  auto after_unknown_verb = [&T](Scanner& s, const Match& m) {
    if (m.begin == 0 || !s.clause_has_mention() || s.clause_has_action()) return false;
    const Token& v = T[m.begin - 1];
    return v.kind == TokenKind::kWord && !v.used && !is_filler(v.lemma) && !is_vehicle_noun(v.lemma);
  };
  add("out|over|across one|a? lane? to|toward|towards @det? left|right side|lane?",
      [&T, after_unknown_verb](Scanner& s, const Match& m) {
        if (!after_unknown_verb(s, m)) {
          for (size_t k = m.begin; k < m.end; ++k) T[k].used = false;
          s.extra_end = m.begin + 1;
          return;
        }
        const int side = side_of(T, m);
        s.emit(maneuver_event(s, m, side > 0 ? Maneuver::kChangeLeft : Maneuver::kChangeRight));
      });
  add("over|across one|a lane", [&T, after_unknown_verb](Scanner& s, const Match& m) {
    if (!after_unknown_verb(s, m)) {
      for (size_t k = m.begin; k < m.end; ++k) T[k].used = false;
      s.extra_end = m.begin + 1;
      return;
    }
    s.emit(maneuver_event(s, m, Maneuver::kChangeAny));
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
  // "in the subject vehicle's lane at 16 m/s": the ego's other names; the lane is a place (what follows
  // is the subject's).
  add("in|on|into @det? av|sut|vut|sv|hv 's lane", lane(kLaneSame));
  add("in|on|into @det? host|subject|test|autonomous|automated vehicle|car 's lane", lane(kLaneSame));
  add("in|on|into @det? opposite|oncoming|opposing|other lane", [&T](Scanner& s, const Match& m) {
    // "passes the parked van by swinging into the oncoming lane": the way the overtaker goes (round on the
    // side of the oncoming traffic, as an overtake does), not a place of the vehicle passed.
    if ((T[m.begin].lemma == "into" || T[m.begin].lemma == "onto") && T[m.end - 2].lemma != "other" &&
        s.clause_has_interaction(Interaction::kOvertake))
      return;
    Event e = s.ev(Ev::kLane, m);
    e.mode = kLaneOpposite;
    s.emit(e);
  });
  add("in|on @det? opposite|oncoming|opposing lane of @det? road", lane(kLaneOpposite));
  add("in|on|occupy|use lane #", [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kLane, m);
    e.mode = kLaneAbs;
    e.ival = static_cast<int>(T[m.end - 1].number);
    // "lane three, counting from the left"
    for (size_t k = m.end; k < std::min(T.size(), m.end + 5); ++k) {
      if (T[k].kind == TokenKind::kPunct && T[k].text != ",") break;
      if (T[k].lemma == "left" && T[k - 1].lemma == "the" && k >= 2 && T[k - 2].lemma == "from") {
        e.mode = kLaneFromLeft;
        for (size_t z = m.end; z <= k; ++z)
          if (T[z].kind == TokenKind::kWord) T[z].used = true;
        break;
      }
    }
    if (e.mode == kLaneAbs && lanes_from_left(T, m.begin, m.end)) e.mode = kLaneFromLeft;
    s.emit(e);
  });
  // British: the outside / offside lane is the fast one (next to the oncoming traffic), the nearside /
  // inside / kerb lane the slow one.
  add("in|on|from|into|onto|to|occupy|use|uses|using @det? "
      "leftmost|rightmost|middle|center|central|inner|outer|fast|slow|"
      "passing|overtaking|outside|offside|nearside|inside|kerbside|curbside|kerb|curb lane",
      [&T, into_lane, lane_word_side](Scanner& s, const Match& m) {
        Event e = s.ev(Ev::kLane, m);
        e.mode = kLaneWord;
        // Driving on the left (a UK road), the kerb is on the left: the nearside lane is the leftmost.
        const bool lht = left_hand_traffic(T);
        const char* kerb = lht ? "leftmost" : "rightmost";
        const char* off = lht ? "rightmost" : "leftmost";
        for (size_t k = m.begin; k < m.end; ++k) {
          const std::string& w = T[k].lemma;
          if (w == "leftmost" || w == "inner") e.word = "leftmost";
          if (w == "rightmost" || w == "outer") e.word = "rightmost";
          // ("passing", "overtaking": participles, their lemmas "pass" and "overtake")
          const std::string& x = T[k].text;
          if (w == "fast" || x == "passing" || x == "overtaking" || w == "outside" || w == "offside") e.word = off;
          if (w == "slow" || w == "nearside" || w == "inside" || w == "kerbside" || w == "curbside" || w == "kerb" ||
              w == "curb")
            e.word = kerb;
          if (w == "middle" || w == "center" || w == "central") e.word = "middle";
        }
        if (into_lane(s, m, lane_word_side(e.word))) return;
        s.emit(e);
      });
  add("in|on|into @det? left|right turn|turning lane", [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kLane, m);
    e.mode = kLaneOffset;
    e.ival = side_of(T, m);
    s.emit(e);
  });
  // "five lanes heading our way; we're in the middle one", "the second one from the left": "one" is a lane
  // when the text has named lanes before it.
  auto lanes_named_before = [&T](size_t b) {
    for (size_t k = 0; k < b; ++k)
      if (T[k].lemma == "lane") return true;
    return false;
  };
  add("in|on|from|occupy|use|take @det? leftmost|rightmost|middle|center|central|inner|outer one",
      [&T, lane_word, lanes_named_before](Scanner& s, const Match& m) {
        if (!lanes_named_before(m.begin)) return;
        lane_word(s, m);
      });
  add("in|on|from @det? left|right one", [&T](Scanner& s, const Match& m) {  // "two lanes ... we're in the left one"
    Event e = s.ev(Ev::kLane, m);
    e.mode = kLaneOffset;
    e.ival = side_of(T, m);
    s.emit(e);
  });
  add("in|on|occupy|use|take lane # from|counted|counting|numbered from? @det? left|right",
      [&T](Scanner& s, const Match& m) {
        Event e = s.ev(Ev::kLane, m);
        int n = 0;
        for (size_t k = m.begin; k < m.end; ++k)
          if (T[k].kind == TokenKind::kNumber) n = static_cast<int>(T[k].number);
        e.ival = n;
        e.mode = side_of(T, m) > 0 ? kLaneFromLeft : kLaneAbs;
        s.emit(e);
      });
  add("in|on @det? far left|right lane", [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kLane, m);
    e.mode = kLaneWord;
    e.word = side_of(T, m) > 0 ? "leftmost" : "rightmost";
    s.emit(e);
  });
  // A lane by its ordinal, counted from the right unless the words say "from the left".
  const auto ordinal_lane = [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kLane, m);
    int ord = 0;
    for (size_t k = m.begin; k < m.end; ++k) ord = std::max(ord, T[k].ordinal);
    e.ival = ord;
    e.mode = side_of(T, m) > 0 || (side_of(T, m) == 0 && lanes_from_left(T, m.begin, m.end)) ? kLaneFromLeft : kLaneAbs;
    s.emit(e);
  };
  add("in|on|occupy|use|take @det? first|second|third|fourth|fifth|sixth|1st|2nd|3rd|4th|5th|6th lane "
      "counting|counted|numbered|from? from? @det? left|right?",
      ordinal_lane);
  // "Second lane from the left, that's where the AV is", "the third lane from the right is ours": the
  // lane with no verb of place before it (the side said).
  add("@det? first|second|third|fourth|fifth|sixth|1st|2nd|3rd|4th|5th|6th lane counting|counted|numbered? from "
      "@det? left|right",
      ordinal_lane);
  add("in|on|occupy|use|take @det? first|second|third|fourth|fifth|sixth|1st|2nd|3rd|4th|5th|6th one "
      "counting|counted|numbered|from? from? @det? left|right",
      [ordinal_lane, lanes_named_before](Scanner& s, const Match& m) {
        if (lanes_named_before(m.begin)) ordinal_lane(s, m);
      });

  // -- Heading --
  add("oncoming|opposing", heading(Heading::kOpposite));
  add("head on", heading(Heading::kOpposite));
  add("in|from @det? opposite|other|reverse direction", heading(Heading::kOpposite));
  add("opposite direction", heading(Heading::kOpposite));
  add("come|drive|move|head|travel|go|ride|run|proceed toward|towards", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kHeading, m);
    e.ival = static_cast<int>(Heading::kOpposite);
    e.wants_object = true;
    s.emit(e);
  });
  add("in @det? same direction", heading(Heading::kSame));
  add("approach|come|drive|head from @det? front", heading(Heading::kOpposite));
  add("come|go|drive|travel|head|move? @det? other|opposite way", heading(Heading::kOpposite));
  add("head|heading|go|going to|toward|towards our|my left|right", [&T](Scanner& s, const Match& m) {
    // moving to our right = crossing from the left
    Event e = s.ev(Ev::kHeading, m);
    e.ival = static_cast<int>(side_of(T, m) < 0 ? Heading::kCrossFromLeft : Heading::kCrossFromRight);
    s.emit(e);
  });
  add("cross|across|crossing @det? our|my|ego 's? path|way|lane|road", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kHeading, m);
    e.ival = static_cast<int>(Heading::kCrossing);
    s.emit(e);
    Event c = s.ev(Ev::kInteraction, m);
    c.ival = static_cast<int>(Interaction::kCross);
    s.emit(c);
    s.emit(s.ev(Ev::kAtIntersection, m));
  });
  add("from left|right to left|right", [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kSideFrom, m);
    e.ival = T[m.begin + 1].lemma == "left" ? 1 : -1;
    s.emit(e);
  });
  add("one from|on each|either side|direction", [](Scanner& s, const Match& m) { s.emit(s.ev(Ev::kEachSide, m)); });
  // "(two cars ahead,) one in each neighbouring lane": the group's vehicles in the lanes on either side.
  add("in|on each|either|both neighbouring|neighboring|adjacent|next|neighbour|neighbor|side|flanking lane|lanes",
      [](Scanner& s, const Match& m) {
        Event e = s.ev(Ev::kEachSide, m);
        e.mode = 2;
        s.emit(e);
      });
  add("one on|at each|either side", [](Scanner& s, const Match& m) { s.emit(s.ev(Ev::kEachSide, m)); });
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
  // "drives straight across", "pulls across in front of the ego", "shoots across the junction": a
  // motion across the ego's road is a crossing (in front of X: a crossing of X's path).
  add("go|goes|drive|drives|driving|drove|pull|pulls|pulling|shoot|dart|nip|roll|come|move|head|proceed|continue "
      "straight|right? across",
      heading(Heading::kCrossing));
  add("go|goes|drive|drives|driving|drove|pull|pulls|pulling|shoot|dart|nip|roll|come|move|head|proceed|continue "
      "straight|right? across in front of",
      [](Scanner& s, const Match& m) {
        Event h = s.ev(Ev::kHeading, m);
        h.ival = static_cast<int>(Heading::kCrossing);
        s.emit(h);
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
  // "waits at the junction on our right", "pulls out of a side road on the left": a vehicle on a side road of a
  // junction is on the crossing road, coming from that side (the ego there: only the junction).
  auto on_side_road = [&T](Scanner& s, const Match& m) {
    s.emit(s.ev(Ev::kAtIntersection, m));
    const Mention* who = s.last_mention_item();
    if (who && who->pron == Pron::kEgo) return;
    Event h = s.ev(Ev::kHeading, m);
    h.ival = static_cast<int>(Heading::kCrossing);
    s.emit(h);
    Event f = s.ev(Ev::kSideFrom, m);
    f.ival = T[m.end - 1].lemma == "left" ? 1 : -1;
    s.emit(f);
  };
  add("at|in|from|of|out @det? side|cross road|street on|to @det? our|my|its? left|right", on_side_road);
  add("at|in|from|of|out @det? junction|crossroad|crossroads|intersection|sideroad|sidestreet on|to @det? our|my|its? "
      "left|right",
      on_side_road);
  // "waits at the junction on our right": standing there, and on the side road (read from the verb, which the
  // standing rule would take with the junction).
  auto standing_on_side_road = [standing_at_junction, on_side_road](Scanner& s, const Match& m) {
    standing_at_junction(s, m);
    on_side_road(s, m);
  };
  add("stuck|queued|queuing|waiting|wait|waits|waited|sitting|sits|sit|held|stopped|stationary|idling|idles|idle "
      "at|in @det? junction|crossroad|crossroads|intersection|sideroad|sidestreet on|to @det? our|my|its? left|right",
      standing_on_side_road);
  add("stuck|queued|queuing|waiting|wait|waits|waited|sitting|sits|sit|held|stopped|stationary|idling|idles|idle "
      "at|in @det? side|cross road|street on|to @det? our|my|its? left|right",
      standing_on_side_road);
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
        e.dval = w.rfind("north", 0) == 0   ? kPi / 2
                 : w.rfind("south", 0) == 0 ? -kPi / 2
                 : w.rfind("east", 0) == 0  ? 0.0
                                            : kPi;
        s.emit(e);
      });

  // -- Interactions --
  add("overtake|overtaking|pass|passing", interaction(Interaction::kOvertake, true));
  add("pass|go|drive|move|get|speed|filter|squeeze|weave|nip|breeze past|by",
      [&T, interaction](Scanner& s, const Match& m) {
        // "we are (being) passed by a van": the passive, not "passes by".
        if (T[m.begin].lemma == "pass" && T[m.end - 1].lemma == "by" && m.begin > 0 &&
            (T[m.begin - 1].lemma == "be" || T[m.begin - 1].lemma == "get" || T[m.begin - 1].lemma == "being") &&
            T[m.begin].text != "pass" && T[m.begin].text != "passes" && T[m.begin].text != "passing") {
          Event e = s.ev(Ev::kInteraction, m);
          e.ival = static_cast<int>(Interaction::kOvertake);
          e.wants_object = true;
          e.passive = true;
          s.emit(e);
          return;
        }
        interaction(Interaction::kOvertake, true)(s, m);
      });
  // "undertakes us": an overtake on the right (the inside).
  add("undertake|undertaking|undertakes|undertook|undertaken", [&T, apposition_by](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kInteraction, m);
    e.ival = static_cast<int>(Interaction::kOvertake);
    e.wants_object = true;
    e.mode = 11;
    int side = 0;
    const size_t q = apposition_by(s, m.end, side);  // "gets undertaken, passed on the right, by X"
    if (s.in_range(q) && T[q].lemma == "by" && !T[q].used) {
      T[q].used = true;
      s.extra_end = q + 1;
      e.passive = true;
    }
    s.emit(e);
  });
  // "join from the slip road": a merge onto the road from its ramp.
  add("join|joining|joins|joined", [&T](Scanner& s, const Match& m) {
    if (!s.in_range(m.end) || (T[m.end].lemma != "from" && T[m.end].lemma != "via")) return;
    Event e = s.ev(Ev::kInteraction, m);
    e.ival = static_cast<int>(Interaction::kMerge);
    e.mode = 2;
    s.emit(e);
  });
  // "accelerates past us": an overtake that speeds up.
  add("accelerate past", [](Scanner& s, const Match& m) {
    Event t = s.ev(Ev::kTrend, m);
    t.ival = static_cast<int>(Trend::kSpeedUp);
    s.emit(t);
    Event e = s.ev(Ev::kInteraction, m);
    e.ival = static_cast<int>(Interaction::kOvertake);
    e.wants_object = true;
    s.emit(e);
  });
  add("zoom|race|whizz|fly|shoot|rush|hurry|tear|rocket|barrel|hurtle|streak|scream|roar|blast|bomb|whip|zip past|by",
      [&T](Scanner& s, const Match& m) {
        Event f = s.ev(Ev::kSpeedClass, m);
        f.ival = static_cast<int>(SpeedClass::kFast);
        s.emit(f);
        Event e = s.ev(Ev::kInteraction, m);
        e.ival = static_cast<int>(Interaction::kOvertake);
        e.wants_object = true;
        (void)T;
        s.emit(e);
      });
  // "hurtling along", "zooms down the road", "races along": fast, with no vehicle passed.
  add("hurtle|hurtles|hurtling|hurtled|barrel|barrels|barrelling|barreling|zoom|zooms|zooming|streak|streaks|"
      "streaking|rocket|rockets|rocketing|bomb|bombs|bombing along|down|on?",
      speed_class(SpeedClass::kFast));
  add("race|races|racing|raced|tear|tears|tearing|tore|fly|flies|flying|belt|belts|belting|speed|speeds along|down",
      speed_class(SpeedClass::kFast));
  // Verbs of manner of motion with "along / down / through" (a word class, every form): the fast ones
  // ("hammering along", "tanks down the motorway", "pelts through the junction") and the slow ones
  // ("pootles along", "moseys down the lane").
  {
    auto forms = [](std::initializer_list<const char*> verbs) {
      std::string alts;
      for (const char* v : verbs) {
        const std::string b = v;
        const bool e = b.back() == 'e';
        const std::string stem = e ? b.substr(0, b.size() - 1) : b;
        for (const std::string& f : {b, b + "s", stem + "ing", stem + (e ? "d" : "ed")})
          alts += (alts.empty() ? "" : "|") + f;
      }
      return alts;
    };
    add(forms({"hammer", "pelt",   "tank",  "storm", "thunder", "power",  "scorch", "blast", "career", "hare",
               "bowl",   "motor",  "whizz", "whiz",  "roar",    "scream", "zip",    "dash",  "bolt",   "rush",
               "hurry",  "charge", "leg",   "fly",   "shoot",   "whip",   "rip",    "steam", "cane"}) +
            " along|down|through",
        speed_class(SpeedClass::kFast));
    add(forms({"pootle", "mosey", "toddle", "dribble", "limp", "meander", "saunter", "bimble", "tootle", "putter",
               "potter", "amble", "plod", "trundle", "dawdle", "crawl", "creep", "inch", "wander"}) +
            " along|down|through",
        speed_class(SpeedClass::kSlow));
  }
  add("go|drive|steer|move|get|swing|pull around|round", interaction(Interaction::kOvertake, true));
  add("stick|stay|remain|keep behind", interaction(Interaction::kFollow, true));
  // "pulls out to go around it", "swings out and overtakes": the lane change of an overtake (its side the
  // overtake's); the overtake is read by its own rule.
  auto out_to_pass = [&T](Scanner& s, const Match& m) {
    size_t k = m.begin;
    while (k < m.end && T[k].lemma != "to" && T[k].lemma != "and") ++k;
    for (size_t z = k; z < m.end; ++z) T[z].used = false;
    s.extra_end = k;
    s.emit(maneuver_event(s, m, Maneuver::kChangeAny));
  };
  add("pull|swing|move|nose|edge|ease|steer out to|and overtake|pass|overtaking|passing", out_to_pass);
  add("pull|swing|move|nose|edge|ease|steer out to|and go|get|drive|move|steer|swing around|round|past", out_to_pass);
  // "stuck behind a learner", "held up behind a tractor", "trapped behind a bus": following it, at its speed.
  add("stuck|trapped|caught|boxed|held up? behind", interaction(Interaction::kFollow, true));
  add("follow|tailgate|trail|tail", interaction(Interaction::kFollow, true));
  add("queue|line up? behind?", [&T, interaction](Scanner& s, const Match& m) {
    // "there's a long queue at the light": the noun, a place (the vehicles in it are named apart).
    static const std::set<std::string> kBefore = {"a",    "an",   "the", "long", "short", "big",  "huge",
                                                  "this", "that", "our", "my",   "its",   "slow", "growing"};
    if (m.end - m.begin == 1 && m.begin > 0 && kBefore.count(T[m.begin - 1].lemma)) return;
    interaction(Interaction::kFollow, true)(s, m);
  });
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
  add("merge|merging|squeeze|cut left|right into|onto|over|across|in", [&T](Scanner& s, const Match& m) {
    // "merges rightward into the slow lane", "cuts left into the next lane": a lane the text names (not the ego's)
    // is where it goes, a lane change to that side (it merges into nobody's lane).
    size_t q = m.end;
    if (s.in_range(q) && (T[q].lemma == "the" || T[q].lemma == "a" || T[q].lemma == "its")) ++q;
    static const std::set<std::string> kLaneWords = {
        "left",         "right",       "leftmost", "rightmost", "slow",   "fast",  "outside",  "inside",
        "nearside",     "offside",     "kerb",     "curb",      "middle", "next",  "adjacent", "other",
        "neighbouring", "neighboring", "exit",     "centre",    "center", "inner", "outer",    "far"};
    if (s.in_range(q + 1) && q > m.end &&
        (kLaneWords.count(T[q].lemma) || T[q].text == "passing" || T[q].text == "overtaking") &&
        T[q + 1].lemma == "lane" && !T[q].used && !T[q + 1].used) {
      for (size_t k = m.end; k <= q + 1; ++k) T[k].used = true;
      s.extra_end = q + 2;
      s.emit(maneuver_event(s, m, side_of(T, m) > 0 ? Maneuver::kChangeLeft : Maneuver::kChangeRight));
      return;
    }
    Event e = s.ev(Ev::kInteraction, m);
    e.ival = static_cast<int>(T[m.begin].lemma == "merge" ? Interaction::kMerge : Interaction::kCutIn);
    e.mode = side_of(T, m) > 0 ? 20 : 21;  // the direction of the move
    e.wants_object = true;
    s.emit(e);
  });
  add("merge|merging point|area|zone|section", [&T](Scanner& s, const Match& m) {  // a place
    (void)s;
    (void)T;
    (void)m;
  });
  // "slots in ahead of us", "tucks in in front of the van", "noses into our lane".
  add("slot|tuck|nose|dive in|into", interaction(Interaction::kMerge, true));
  add("slot|slotting|tuck|tucking|nose|nosing|slip|slipping in behind", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kInteraction, m);
    e.ival = static_cast<int>(Interaction::kMerge);
    e.mode = 1;  // behind
    e.wants_object = true;
    s.emit(e);
  });
  add("slot|tuck|nose|dive in ahead of", interaction(Interaction::kMerge, true));
  add("slot|tuck|nose|dive in in? front of", interaction(Interaction::kMerge, true));
  add("merge|merging behind", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kInteraction, m);
    e.ival = static_cast<int>(Interaction::kMerge);
    e.mode = 1;  // behind
    e.wants_object = true;
    s.emit(e);
  });
  add("merge|merging|join|joining onto|into|on? @det? highway|freeway|motorway|expressway|interstate|main "
      "road|carriageway?",
      [](Scanner& s, const Match& m) {
        Event e = s.ev(Ev::kInteraction, m);
        e.ival = static_cast<int>(Interaction::kMerge);
        e.mode = 2;  // onto a road: the merging vehicle changes lanes to the left
        s.emit(e);
        Event h = s.ev(Ev::kMapHighway, m);
        s.emit(h);
      });
  // A lane drop: "the left lane ends", "the lane on our right closes", "the right lane is closed
  // ahead". Merges in the scene come from that side; "the cars in it" are in that lane. The lane is
  // not the ego's.
  auto lane_drop = [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kLaneDrop, m);
    e.ival = side_of(T, m);
    s.lane_drop_side = e.ival;
    s.emit(e);
  };
  add("@det? left|right|leftmost|rightmost|left-hand|right-hand lane be? end|close|closed|drop|finish|disappear|"
      "vanish|terminate|shut|narrow|ends|closes|drops|finishes|disappears|vanishes|terminates|narrows",
      lane_drop);
  add("@det? lane on|to @det? left|right be? end|close|closed|drop|finish|disappear|vanish|terminate|shut|ends|closes|"
      "drops|finishes|disappears|vanishes|terminates",
      lane_drop);
  add("lane drop|closure on|in @det? left|right lane?", lane_drop);
  add("close|shut @det? left|right|leftmost|rightmost lane", lane_drop);
  add("close|shut|block|cone off @det? left|right|leftmost|rightmost lane", lane_drop);
  auto place = [](Scanner& s, const Match& m) {  // words of a place that carry nothing for the codes
    (void)s;
    (void)m;
  };
  add("lane drop|closure|reduction", place);
  // Adverbs of manner that carry nothing for the codes ("the ego simply stays in its lane").
  add("simply|merely|calmly|patiently|casually|happily|dutifully|obediently|politely|courteously", place);
  add("roadworks|roadwork|construction|works zone|area|site?", place);
  add("road works", place);
  // "zipper merge", "zip merging" name the kind of merge; "zipper" alone ("merge zipper-style").
  add("zipper|zip merge|merging|style|fashion?", place);
  add("in|from @det? closing|ending|closed|dropping|disappearing lane", [](Scanner& s, const Match& m) {
    if (s.lane_drop_side == 0) return;
    Event e = s.ev(Ev::kLane, m);
    e.mode = kLaneOffset;
    e.ival = s.lane_drop_side;
    s.emit(e);
  });
  // On a ramp, its side not given (Event::mode 2; mode 1: a ramp on the side the text gives).
  add("down|on|along|from|in|via|of|off @det? on|entry|entrance|access|merge|merging|joining? ramp|onramp|sliproad",
      [](Scanner& s, const Match& m) {
        Event e = s.ev(Ev::kSideFrom, m);
        e.ival = -1;
        e.mode = 2;
        s.emit(e);
      });
  add("from|down|on|along|via|of|in @det? slip|entry|entrance|access|acceleration|merge|merging road|lane",
      [](Scanner& s, const Match& m) {
        Event e = s.ev(Ev::kSideFrom, m);
        e.ival = -1;
        e.mode = 2;
        s.emit(e);
      });
  // "joining from a slip road on the left": merges in this scene come from that side.
  // Also "on / down the slip road to our left", "the on-ramp on the left".
  add("from|on|down|along|via|in|off @det? slip|entry|entrance|access|on? road|ramp|lane|onramp|sliproad on|to @det? "
      "left|right",
      [&T](Scanner& s, const Match& m) {
        Event e = s.ev(Ev::kRampSide, m);
        e.ival = side_of(T, m);
        s.emit(e);
        Event f = s.ev(Ev::kSideFrom, m);
        f.ival = side_of(T, m);
        f.mode = 1;
        s.emit(f);
      });
  add("from @det? left|right on|onto|ramp|onramp", [&T](Scanner& s, const Match& m) {
    Event f = s.ev(Ev::kSideFrom, m);
    f.ival = side_of(T, m);
    s.emit(f);
  });
  add("cut|cutting in front of", interaction(Interaction::kCutIn, true));
  add("cut|cutting|squeeze in|into", interaction(Interaction::kCutIn, true));
  add("cut|cutting off?", interaction(Interaction::kCutIn, true));
  add("cut|cutting up", interaction(Interaction::kCutIn, true));  // British: "we're cut up by a van"
  add("cut in", interaction(Interaction::kCutIn, true));
  add("yield|yielding to?", interaction(Interaction::kYield, true));
  add("give|make way for|to", interaction(Interaction::kYield, true));
  add("give way", interaction(Interaction::kYield, true));
  add("wait|stop for", [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kInteraction, m);
    e.ival = static_cast<int>(Interaction::kYield);
    e.wants_object = true;
    e.object_becomes_subject = true;
    // The waiting vehicle is stationary when it "waits"; "stops for" comes to a stop. (Emitted first: the
    // vehicle waited for follows the yield as its object.)
    Event st = s.ev(T[m.begin].lemma == "wait" ? Ev::kManeuver : Ev::kTrend, m);
    st.ival = T[m.begin].lemma == "wait" ? static_cast<int>(Maneuver::kStationary) : static_cast<int>(Trend::kStopping);
    // "(turns left ...;) it waits for them to pass first": the wait comes before its manoeuvre.
    for (size_t k = m.end; k < T.size() && k < m.end + 8 && T[k].kind != TokenKind::kPunct; ++k) {
      if (T[k].text == "first" && !T[k].used && (k + 1 >= T.size() || T[k + 1].kind == TokenKind::kPunct)) {
        T[k].used = true;
        st.mode = 1;
      }
    }
    s.emit(st);
    s.emit(e);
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
  add("#|single|multi|multiple further|more|additional|extra? lane", [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kMapLanes, m);
    const Token& n = T[m.begin];
    e.ival = n.kind == TokenKind::kNumber ? static_cast<int>(n.number) : n.lemma == "single" ? 1 : 2;
    e.mode = n.lemma == "multi" || n.lemma == "multiple" ? kLanesMulti : kLanesPlain;
    // Qualifiers after "N lanes": "in each direction", "per direction", "each way", "in both
    // directions", "in our direction", "in the opposite direction", "on the cross street".
    size_t k = m.end;
    auto w = [&](size_t q) -> std::string { return q < T.size() && !T[q].used ? T[q].lemma : std::string(); };
    size_t q = k;
    auto last_word = [](const std::string& x) {
      return x == "direction" || x == "way" || x == "side" || x == "street" || x == "road" || x == "traffic" ||
             x == "carriageway";
    };
    // "two lanes our way", "three lanes the other way": the direction with no preposition.
    const bool bare_way =
        (w(q) == "our" || w(q) == "my" || w(q) == "the" || w(q) == "this" || w(q) == "its") &&
        (w(q + 1) == "way" || w(q + 1) == "direction" || w(q + 2) == "way" || w(q + 2) == "direction");
    if (w(q) == "in" || w(q) == "on" || w(q) == "for" || w(q) == "per" || w(q) == "each" || w(q) == "go" ||
        w(q) == "head" || w(q) == "travel" || w(q) == "move" || w(q) == "run" || w(q) == "flow" || w(q) == "of" ||
        w(q) == "come" || w(q) == "going" || w(q) == "coming" || w(q) == "be" || bare_way) {
      std::vector<size_t> span;
      while (q < T.size() && q < k + 6 && T[q].kind == TokenKind::kWord && !T[q].used) {
        span.push_back(q);
        if (last_word(T[q].lemma)) break;
        ++q;
      }
      std::string joined;
      for (size_t z : span) joined += " " + T[z].lemma;
      int mode = -1;
      if (joined.find(" each") != std::string::npos || joined.find(" both") != std::string::npos ||
          joined.find(" either") != std::string::npos || joined.find(" per") != std::string::npos) {
        mode = kLanesEach;
      } else if (joined.find(" opposite") != std::string::npos ||
                 joined.find(" other direction") != std::string::npos ||
                 joined.find(" other way") != std::string::npos || joined.find(" oncoming") != std::string::npos) {
        mode = kLanesOpposite;
      } else if (joined.find(" cross") != std::string::npos || joined.find(" side road") != std::string::npos ||
                 joined.find(" perpendicular") != std::string::npos) {
        mode = kLanesCross;
      } else if (joined.find(" our") != std::string::npos || joined.find(" my") != std::string::npos ||
                 joined.find(" ego") != std::string::npos || joined.find(" same") != std::string::npos ||
                 joined.find(" its") != std::string::npos || joined.find(" this direction") != std::string::npos) {
        mode = kLanesSame;
      }
      if (mode >= 0 && !span.empty() && last_word(T[span.back()].lemma)) {
        e.mode = mode;
        for (size_t z : span) T[z].used = true;
        s.extra_end = span.back() + 1;
      }
    }
    // "a 2-lane carriageway": a carriageway is one direction's half of the road.
    if (e.mode == kLanesPlain && w(k) == "carriageway" && n.kind == TokenKind::kNumber) e.mode = kLanesSame;
    // "the leftmost lane, two more lanes to its right": the lanes beside one lane of the ego's direction.
    if (e.mode == kLanesPlain && n.kind == TokenKind::kNumber && m.end - m.begin == 3) {
      const std::string& more = T[m.begin + 1].lemma;
      size_t r = k;
      if (w(r) == "to" || w(r) == "on") ++r;
      if (w(r) == "the" || w(r) == "its" || w(r) == "our" || w(r) == "my" || w(r) == "their") ++r;
      if ((more == "more" || more == "further" || more == "additional" || more == "extra") &&
          (w(r) == "left" || w(r) == "right") && r > k) {
        e.mode = kLanesSame;
        e.ival += 1;
        for (size_t z = k; z <= r; ++z) T[z].used = true;
        s.extra_end = r + 1;
      }
    }
    // "four cars spread over two lanes", "traffic occupies three lanes": the lanes the vehicles share, so
    // lanes of one direction (not a two-way road's total).
    if (e.mode == kLanesPlain && n.kind == TokenKind::kNumber && m.begin >= 1 && w(k) != "road" && w(k) != "street" &&
        w(k) != "highway") {
      const std::string& p1 = T[m.begin - 1].lemma;
      const std::string& t1 = T[m.begin - 1].text;
      if (t1 == "fills" || t1 == "filling" || t1 == "occupies" || t1 == "occupying" || t1 == "spans" ||
          t1 == "spanning" || p1 == "across" || p1 == "over" || p1 == "between" || p1 == "among" || p1 == "occupy" ||
          p1 == "fill" || p1 == "span" || p1 == "straddle") {
        e.mode = kLanesSame;
        T[m.begin - 1].used = true;
        if (m.begin >= 2) {
          const std::string& p2 = T[m.begin - 2].lemma;
          if (p2 == "spread" || p2 == "distribute" || p2 == "distributed" || p2 == "split" || p2 == "scatter" ||
              p2 == "scattered" || p2 == "space" || p2 == "spaced")
            T[m.begin - 2].used = true;
        }
      }
    }
    // "the cross street has two lanes (each way)": the cross street's lanes.
    const size_t b = m.begin;
    if (b >= 3 && (T[b - 1].lemma == "have" || T[b - 1].lemma == "with") &&
        (T[b - 2].lemma == "street" || T[b - 2].lemma == "road") &&
        (T[b - 3].lemma == "cross" || T[b - 3].lemma == "crossing" || T[b - 3].lemma == "side" ||
         T[b - 3].lemma == "perpendicular") &&
        (e.mode == kLanesPlain || e.mode == kLanesEach)) {
      e.ival = e.mode == kLanesEach ? 2 * e.ival : e.ival;
      e.mode = kLanesCross;
    }
    // "two lanes in each direction on the cross street", "one lane each way on the side road": the cross
    // street's lanes, both directions.
    {
      size_t r = s.extra_end;
      if (e.mode == kLanesEach && (w(r) == "on" || w(r) == "of" || w(r) == "for" || w(r) == "in") &&
          (w(r + 1) == "the" || w(r + 1) == "a")) {
        const std::string& a = w(r + 2);
        const std::string& b2 = w(r + 3);
        if ((a == "cross" || a == "crossing" || a == "side" || a == "perpendicular" || a == "intersecting") &&
            (b2 == "street" || b2 == "road" || b2 == "roadway")) {
          e.mode = kLanesCross;
          e.ival = 2 * e.ival;
          for (size_t z = r; z < r + 4; ++z) T[z].used = true;
          s.extra_end = r + 4;
        }
      }
    }
    s.emit(e);
    // "two lanes each way on both roads", "... on all approaches": the cross street has them too.
    size_t r = s.extra_end;
    if (e.mode == kLanesEach && (w(r) == "on" || w(r) == "for" || w(r) == "in") &&
        (w(r + 1) == "both" || w(r + 1) == "all" || w(r + 1) == "each" || w(r + 1) == "every") &&
        (w(r + 2) == "road" || w(r + 2) == "street" || w(r + 2) == "approach" || w(r + 2) == "arm" ||
         w(r + 2) == "leg")) {
      Event c = e;
      c.mode = kLanesCross;
      c.ival = 2 * e.ival;
      s.emit(c);
      for (size_t z = r; z < r + 3; ++z) T[z].used = true;
      s.extra_end = r + 3;
    }
  });
  // "two lanes crossing from right to left (and two from left to right)": the cross street's lanes by the
  // side they come from (from the right: moving to the ego's left, up).
  auto cross_lanes_from = [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kMapLanes, m);
    e.ival = static_cast<int>(T[m.begin].number);
    e.mode = kLanesCross;
    for (size_t k = m.begin; k < m.end; ++k) {
      if (T[k].lemma == "left" || T[k].lemma == "right") {
        e.word = T[k].lemma == "right" ? "up" : "down";
        break;
      }
    }
    s.emit(e);
  };
  add("# lane cross|crossing|run|running|go|going|move|moving|flow|flowing|come|coming|head|heading|travel|"
      "travelling|traveling from @det? left|right to? @det? left|right?",
      cross_lanes_from);
  add("# from @det? left|right to? @det? left|right?", [&T, cross_lanes_from](Scanner& s, const Match& m) {
    // "... and two from left to right": only after lanes of the cross street named just before.
    bool after_cross = false;
    for (size_t k = m.begin >= 12 ? m.begin - 12 : 0; k + 1 < m.begin; ++k) {
      const std::string& v = T[k + 1].lemma;
      after_cross = after_cross || (T[k].lemma == "lane" &&
                                    (v == "cross" || v == "crossing" || v == "from" || v == "run" || v == "go" ||
                                     v == "flow" || v == "come" || v == "move" || v == "head" || v == "travel"));
    }
    if (after_cross && m.begin > 0 && (T[m.begin - 1].lemma == "and" || T[m.begin - 1].text == ",")) {
      cross_lanes_from(s, m);
    }
  });
  // "where two lanes become one": a lane drop; the road has that many lanes in our direction.
  add("# lane become|merge into? one|single lane?", [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kMapLanes, m);
    e.ival = static_cast<int>(T[m.begin].number);
    e.mode = kLanesSame;
    s.emit(e);
  });
  add("one way", map_event(Ev::kMapOneWay));
  // "(the lanes are) all one direction", "all in the same direction", "all going one way": no opposite lanes.
  add("all? in|going|heading|run|running|flow|flowing? one|@det? same? direction|way",
      [&T](Scanner& s, const Match& m) {
        bool lanes_before = false;  // (in the sentence)
        for (size_t q = m.begin; q > 0; --q) {
          if (T[q - 1].text == "." || T[q - 1].text == ";") break;
          lanes_before = lanes_before || T[q - 1].lemma == "lane";
        }
        // "one direction"; "the same direction" only after "all" ("a car in the left lane going the same way"
        // is the car's direction).
        const bool all = T[m.begin].lemma == "all" || (m.begin > 0 && T[m.begin - 1].lemma == "all");
        bool one = false;
        for (size_t k = m.begin; k < m.end; ++k) one = one || (T[k].lemma == "same" && all) || T[k].text == "one";
        if (!lanes_before || !one) {
          for (size_t k = m.begin; k < m.end; ++k) T[k].used = false;
          s.extra_end = m.begin + 1;
          return;
        }
        s.emit(s.ev(Ev::kMapOneWay, m));
      });
  add("two way", map_event(Ev::kMapTwoWay));
  add("divided|undivided", map_event(Ev::kMapTwoWay));
  add("dual carriageway", map_event(Ev::kMapTwoWay));
  add("highway|interstate", map_event(Ev::kMapHighway));
  // Motorways and freeways are divided: "a four-lane motorway" counts one carriageway's lanes.
  add("freeway|motorway|expressway|autobahn", map_event(Ev::kMapHighway, 1));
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
  add("on|from|along|in|at|out of? @det? cross|crossing|side|perpendicular road|street",
      [](Scanner& s, const Match& m) {
        Event e = s.ev(Ev::kHeading, m);
        e.ival = static_cast<int>(Heading::kCrossing);
        s.emit(e);
        s.emit(s.ev(Ev::kMapIntersection, m));
      });
  add("crossing|side|perpendicular road|street", map_event(Ev::kMapIntersection, 0));
  add("traffic light|signal", map_event(Ev::kMapIntersection, 0));
  // "the light turns amber", "the signal changes to red": a traffic light.
  add("light|lights|signal|signals turn|change|go|switch to? amber|yellow|red|green",
      map_event(Ev::kMapIntersection, 0));
  // "(the light turns amber;) the car ahead runs it": "it" is the light just named, not a vehicle.
  add("run|jump|ignore|beat it|them", [&T](Scanner& s, const Match& m) {
    bool light = false;
    for (size_t k = m.begin >= 15 ? m.begin - 15 : 0; k < m.begin; ++k)
      light = light || T[k].lemma == "light" || T[k].lemma == "signal" || T[k].lemma == "stoplight";
    if (!light) {
      for (size_t k = m.begin + 1; k < m.end; ++k) T[k].used = false;
      s.extra_end = m.begin + 1;
      return;
    }
    s.emit(s.ev(Ev::kMapIntersection, m));
  });
  add("stoplight|signalized", map_event(Ev::kMapIntersection, 0));
  add("red|green|yellow|amber light|signal", map_event(Ev::kMapIntersection, 0));
  // "two cars ahead of us at the red light": a red light stands the ego (unless the text gives it an
  // action of its own), and with it the vehicles queued in its lane.
  add("at|before @det? red light|lights|signal", [](Scanner& s, const Match& m) {
    s.emit(s.ev(Ev::kMapIntersection, m));
    s.emit(s.ev(Ev::kEgoRed, m));
  });
  // "two cars ahead of us in the queue at the lights": a queue standing at a junction.
  add("in @det? queue|tailback|line at|for|before @det? light|lights|signal|signals|junction|intersection|crossroads|"
      "red|stop",
      [](Scanner& s, const Match& m) {
        s.emit(s.ev(Ev::kMapIntersection, m));
        s.emit(s.ev(Ev::kEgoRed, m));
      });
  add("at|before @det? red", [](Scanner& s, const Match& m) {
    s.emit(s.ev(Ev::kMapIntersection, m));
    s.emit(s.ev(Ev::kEgoRed, m));
  });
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
  // "no lane changes, no turns", "no overtaking": "no" before an action noun negates that action (the noun is
  // read again as the action).
  add("no lane|lanes? change|changes|changing|turn|turns|turning|overtake|overtakes|overtaking|merge|merging|"
      "braking|stop|stops|stopping",
      [&T](Scanner& s, const Match& m) {
        for (size_t k = m.begin + 1; k < m.end; ++k) T[k].used = false;
        s.extra_end = m.begin + 1;
        s.emit(s.ev(Ev::kNegate, m));
      });
  add("no longer", [](Scanner& s, const Match& m) { s.emit(s.ev(Ev::kNegate, m)); });
  add("fail to", [](Scanner& s, const Match& m) { s.emit(s.ev(Ev::kNegate, m)); });  // "fails to stop"
  add("cannot", [](Scanner& s, const Match& m) { s.emit(s.ev(Ev::kNegate, m)); });   // "cannot merge"
  add("unable to", [](Scanner& s, const Match& m) { s.emit(s.ev(Ev::kNegate, m)); });
  // A start from a standstill.
  add("pull out", [](Scanner& s, const Match& m) { s.emit(s.ev(Ev::kMoves, m)); });
  // "pulls out from the kerb into our lane", "noses out of a parking bay on the left": a start from
  // the kerb (the right unless the text says left) into the lane beside it, towards the road.
  add("pull|nose|edge out from|of|off @det? kerb|curb|kerbside|curbside|verge|shoulder|bay|layby|lay|parking|space "
      "by|bay|space? on|to? @det? left|right?",
      [&T](Scanner& s, const Match& m) {
        s.emit(s.ev(Ev::kMoves, m));
        s.emit(maneuver_event(s, m, side_of(T, m) > 0 ? Maneuver::kChangeRight : Maneuver::kChangeLeft));
      });
  // "pulls out from the (bus) stop on our right", "noses out of the taxi rank": a stop at the kerb, so a start
  // from rest into the lane beside it (towards the road: the left unless the stop is on the left).
  add("pull|nose|edge|ease out from|of|off @det? bus|taxi|tram? stop|rank|stand on|to? @det? left|right?",
      [&T](Scanner& s, const Match& m) {
        s.emit(s.ev(Ev::kMoves, m));
        Event e = s.ev(Ev::kTrend, m);
        e.ival = static_cast<int>(Trend::kFromRest);
        s.emit(e);
        int side = side_of(T, m);
        if (side == 0) side = left_hand_traffic(T) ? 1 : -1;
        s.emit(maneuver_event(s, m, side > 0 ? Maneuver::kChangeRight : Maneuver::kChangeLeft));
      });
  for (const char* spec : {"pull away|off", "set off|out", "take off", "start|begin moving|off|up|driving|rolling",
                           "start|begin to move|drive|roll", "move|drive off|away", "get going|moving",
                           "from @det? standstill|rest|stop|halt", "from @det? stationary position|start"}) {
    add(spec, [](Scanner& s, const Match& m) {
      s.emit(s.ev(Ev::kMoves, m));
      Event e = s.ev(Ev::kTrend, m);
      e.ival = static_cast<int>(Trend::kFromRest);
      s.emit(e);
    });
  }
  add("drive|travel|move|go|head|proceed|continue|cruise|ride|run|resume|approach|enter|leave|exit|depart|come",
      [&T](Scanner& s, const Match& m) {
        // "queued on a single-lane approach", "on the approach to the junction": the noun (a place).
        if ((T[m.begin].text == "approach" || T[m.begin].text == "approaches") && m.begin > 0 &&
            (T[m.begin - 1].lemma == "a" || T[m.begin - 1].lemma == "the" || T[m.begin - 1].lemma == "lane" ||
             T[m.begin - 1].lemma == "our" || T[m.begin - 1].lemma == "its" || T[m.begin - 1].lemma == "each"))
          return;
        Event e = s.ev(Ev::kMoves, m);
        // "approaches the intersection", "enters the junction"
        if (T[m.begin].lemma == "approach" || T[m.begin].lemma == "enter") e.mode = 1;
        // "approaches the AV at 35 mph": the vehicle approached is an object, not a new subject.
        // ("Approaching cars ..." at the start: an adjective).
        if (T[m.begin].lemma == "approach" && m.begin > 0 && T[m.begin - 1].kind != TokenKind::kPunct)
          e.wants_object = true;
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

  // ---- Phrases found missing by blind set 3 (each general; docs/interpreter.md "Fixes after set 3") ----

  // "performs a left lane change" ("a left lane" is not the lane here).
  add("@det? left|right lane change|changing|switch", change);
  // "the leftmost of two lanes", "the middle one of three lanes": the ego's lane (the count follows).
  add("in|on|from|occupy @det? leftmost|rightmost|middle|center|central|inner|outer one? of", lane_word);
  // "into the leftmost of the three lanes": where a lane change ends (into_lane).
  add("into|onto @det? leftmost|rightmost|middle|center|central|inner|outer one? of",
      [&T, lane_word, into_lane](Scanner& s, const Match& m) {
        int side = 0;
        for (size_t k = m.begin; k < m.end; ++k) {
          if (T[k].lemma == "leftmost" || T[k].lemma == "inner") side = 1;
          if (T[k].lemma == "rightmost" || T[k].lemma == "outer") side = -1;
        }
        if (!into_lane(s, m, side)) lane_word(s, m);
      });
  // "in the left lane of two", "the middle lane of three": the lane and the lanes in that direction.
  add("in|on|from @det? left|right|leftmost|rightmost|middle|center lane of # lane?", [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kLane, m);
    int n = 0;
    for (size_t k = m.begin; k < m.end; ++k) {
      const std::string& w = T[k].lemma;
      if (T[k].kind == TokenKind::kNumber) n = static_cast<int>(T[k].number);
      if (w == "left" || w == "right") {
        e.mode = kLaneOffset;
        e.ival = w == "left" ? 1 : -1;
      }
      if (w == "leftmost" || w == "rightmost" || w == "middle" || w == "center") {
        e.mode = kLaneWord;
        e.word = w == "center" ? "middle" : w;
      }
    }
    s.emit(e);
    Event l = s.ev(Ev::kMapLanes, m);
    l.ival = n;
    l.mode = kLanesSame;
    s.emit(l);
  });
  // Lanes by the road's edges: the kerb / curb / shoulder / verge on the right, the median / central
  // reservation / barrier / centre line on the left (the other way round when driving on the left).
  const auto edge_side = [&T](size_t b, size_t e) {
    for (size_t k = b; k < e; ++k) {
      const std::string& w = T[k].lemma;
      if (w == "curb" || w == "kerb" || w == "shoulder" || w == "verge" || w == "roadside" || w == "pavement" ||
          w == "sidewalk")
        return left_hand_traffic(T) ? 1 : -1;
      if (w == "median" || w == "reservation" || w == "barrier" || w == "divider" || w == "centre" || w == "center" ||
          w == "centreline" || w == "centerline")
        return left_hand_traffic(T) ? -1 : 1;
    }
    return 0;
  };
  // "2nd lane from the curb", "the third lane from the median": the ordinal from that edge.
  add("in|on|occupy|use|take? @det? first|second|third|fourth|fifth|sixth|1st|2nd|3rd|4th|5th|6th lane|one "
      "from|counting|counted|numbered "
      "from? @det? right|left? curb|kerb|shoulder|verge|roadside|median|central|centre|center|barrier|divider "
      "reservation|barrier|line|strip?",
      [&T, edge_side](Scanner& s, const Match& m) {
        Event e = s.ev(Ev::kLane, m);
        int ord = 0;
        for (size_t k = m.begin; k < m.end; ++k) ord = std::max(ord, T[k].ordinal);
        e.ival = ord;
        e.mode = edge_side(m.begin, m.end) > 0 ? kLaneFromLeft : kLaneAbs;
        s.emit(e);
      });
  // "the lane next to the median barrier", "the lane nearest the kerb": the lane at that edge.
  add("in|on|occupy|use|take? @det? lane next|closest|nearest|adjacent|beside|by|along to? @det? right|left? "
      "curb|kerb|shoulder|verge|roadside|"
      "median|central|centre|center|barrier|divider reservation|barrier|line|strip?",
      [&T, edge_side](Scanner& s, const Match& m) {
        Event e = s.ev(Ev::kLane, m);
        e.mode = kLaneWord;
        e.word = edge_side(m.begin, m.end) > 0 ? "leftmost" : "rightmost";
        s.emit(e);
      });
  // "left-hand traffic" / "right-hand traffic": the side the traffic keeps to (left_hand_traffic reads it).
  add("left|right traffic", [&T](Scanner& s, const Match& m) {
    (void)s;
    if (m.begin > 0 && T[m.begin - 1].lemma == "the") return;  // "the left traffic lane"
  });
  // "the rightmost lane of three", "lane 1, the nearside lane, of three": "of N" after a lane (an
  // appositive between them or not) is the lanes of the ego's direction, the word "lanes" left out.
  add("of? #", [&T](Scanner& s, const Match& m) {
    const size_t n = m.end - 1;
    // Anything else: the words are left to the other rules (or reported).
    const auto reject = [&]() {
      for (size_t k = m.begin; k < m.end; ++k) T[k].used = false;
      s.extra_end = m.begin;
    };
    if (n < 2 || T[n - 1].lemma != "of" || T[n].number < 1 || T[n].number > 8 ||
        T[n].number != static_cast<int>(T[n].number))
      return reject();
    if (n + 1 < T.size() && T[n + 1].kind != TokenKind::kPunct && T[n + 1].lemma != "and" && T[n + 1].lemma != "all" &&
        T[n + 1].lemma != "with")
      return reject();
    size_t j = n - 2;  // the word before "of"
    if (T[j].text == ",") {
      size_t q = j;
      while (q > 0 && q + 8 > j && T[q - 1].text != "," && T[q - 1].kind != TokenKind::kPunct) --q;
      if (q == 0 || T[q - 1].text != "," || q < 2) return reject();
      j = q - 2;
    }
    if (T[j].kind == TokenKind::kNumber && j > 0) --j;  // "lane 1, the nearside lane, of three"
    if (T[j].lemma != "lane" || T[j].plural) return reject();
    Event e = s.ev(Ev::kMapLanes, m);
    e.ival = static_cast<int>(T[n].number);
    e.mode = kLanesSame;
    s.emit(e);
  });
  // "six-lane road, three each way": the count of each direction, after lanes named just before.
  add("# each|per way|direction", [&T](Scanner& s, const Match& m) {
    bool lanes = false;
    for (size_t k = m.begin >= 8 ? m.begin - 8 : 0; k < m.begin; ++k) lanes = lanes || T[k].lemma == "lane";
    if (!lanes) return;
    Event e = s.ev(Ev::kMapLanes, m);
    e.ival = static_cast<int>(T[m.begin].number);
    e.mode = kLanesEach;
    s.emit(e);
  });
  // "I'm second from the right", "in the third from the left": a lane without the word.
  add("be|in|on @det? first|second|third|fourth|fifth|sixth|1st|2nd|3rd|4th|5th|6th from|counting|counted from? @det? "
      "left|right",
      ordinal_lane);
  // "the four northbound lanes": all in one direction, the ego's.
  // With another compass direction named for lanes ("two eastbound lanes ... two westbound lanes"), the
  // parser compares the two: the opposite heading is the opposite direction's lanes.
  add("# northbound|southbound|eastbound|westbound lane", [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kMapLanes, m);
    e.ival = static_cast<int>(T[m.begin].number);
    e.mode = kLanesSame;
    const std::string& w = T[m.begin + 1].lemma;
    e.dval = w.rfind("north", 0) == 0   ? kPi / 2
             : w.rfind("south", 0) == 0 ? -kPi / 2
             : w.rfind("east", 0) == 0  ? 0.0
                                        : kPi;
    e.word = "compass";
    s.emit(e);
  });
  // "Traffic is light": no jam, nothing to place.
  add("traffic be light|sparse|thin|moderate|normal|flowing", [](Scanner& s, const Match& m) {
    (void)s;
    (void)m;
  });
  // "does the same (thing)", "follows suit": the previous action.
  add("do|does|did @det? same thing?", [](Scanner& s, const Match& m) { s.emit(s.ev(Ev::kSameAction, m)); });
  add("follow suit", [](Scanner& s, const Match& m) { s.emit(s.ev(Ev::kSameAction, m)); });
  // "it follows us into the new lane": the follower makes the followed vehicle's lane change too.
  add("into|to @det? new lane", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kSameAction, m);
    e.mode = 1;
    s.emit(e);
  });
  // "follows them round (the corner)", "follows it through the turn": the follower makes the followed
  // vehicle's turn too (a bare "round" only at the end of its clause).
  add("round|around|through @det? corner|turn|bend", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kSameAction, m);
    e.mode = 1;
    s.emit(e);
  });
  add("round", [&T](Scanner& s, const Match& m) {
    if (s.in_range(m.end) && T[m.end].kind != TokenKind::kPunct) {
      T[m.begin].used = false;
      s.extra_end = m.begin;
      return;
    }
    Event e = s.ev(Ev::kSameAction, m);
    e.mode = 1;
    s.emit(e);
  });
  // "swerves / darts / pulls in front of us": a cut-in.
  add("swerve|veer|dart|dive|nip|duck|pull|jump|barge|slip|squeeze|move|lurch in? in front of",
      interaction(Interaction::kCutIn, true));
  // "pulls in ahead of us", "tucks back in ahead of the van": a cut-in.
  add("swerve|veer|dart|dive|nip|duck|pull|jump|barge|slip|squeeze|move|lurch|swing|tuck|cut back? in ahead of",
      interaction(Interaction::kCutIn, true));
  // "riding my bumper", "is on our tail", "sits on my tail": following the ego closely.
  add("ride|sit|stay|be on? @det? bumper|tail", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kInteraction, m);
    e.ival = static_cast<int>(Interaction::kFollow);
    s.emit(e);
    s.emit(s.ev(Ev::kClose, m));
  });
  // "the truck carries on": straight.
  add("carry on|along", emit_maneuver(Maneuver::kStraight));
  // "a red hatchback leads": ahead (of the ego, or of the group).
  add("lead @det? way|pack|convoy|queue|line|group|row?", rel(Rel::kAhead, false));
  // "I'm in the middle (of the row)": the ego's place in a group the others' placements give.
  add("in @det? middle|centre|center of? @det? row|line|queue|convoy|group|pack?", [](Scanner& s, const Match& m) {
    (void)s;
    (void)m;
  });
  // "none of them moving": the last group stands.
  add("none|neither of them|these|those be? move|moving|go|going|drive|driving", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kManeuver, m);
    e.ival = static_cast<int>(Maneuver::kStationary);
    e.to_last_group = true;
    s.emit(e);
  });
  // "slows down to join the back of it / the queue": behind the last group.
  add("join @det? back|end|tail|rear of? @det? queue|line|it|them?", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kRel, m);
    e.ival = static_cast<int>(Rel::kBehind);
    e.to_last_group = true;
    s.emit(e);
  });
  // "four cars around me": placed near the ego, no side given (the planner places them).
  add("around|surrounding", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kRel, m);
    e.ival = static_cast<int>(Rel::kNone);
    e.wants_object = true;
    s.emit(e);
  });
  // "every vehicle around the ego - four of them -": the count of the mention before.
  add("# of them|those|these", [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kGroupCount, m);
    e.ival = static_cast<int>(T[m.begin].number);
    // "every one of them", "each one of them": the whole group, not one of it.
    if (m.begin > 0 && (T[m.begin - 1].lemma == "every" || T[m.begin - 1].lemma == "each" ||
                        T[m.begin - 1].lemma == "all" || T[m.begin - 1].lemma == "any"))
      e.ival = 0;
    s.emit(e);
  });
  // "Several cars, at least four, ...": the count of the mention before (a bare "at least" before a
  // number is a word of the count: "at least five cars" is five).
  add("at least|most", [&T](Scanner& s, const Match& m) {
    const size_t q = m.end;
    if (q < T.size() && T[q].kind == TokenKind::kNumber && !T[q].used && m.begin > 0 && T[m.begin - 1].text == "," &&
        (q + 1 >= T.size() || T[q + 1].kind == TokenKind::kPunct)) {
      T[q].used = true;
      s.extra_end = q + 1;
      // A count the text left vague ("several cars", "a line of cars") is the one stated here.
      Mention* before = s.last_mention_item();
      auto vague = [](const Event& x) { return x.kind == Ev::kUnsupported && x.word == "count"; };
      if (before && std::any_of(before->modifiers.begin(), before->modifiers.end(), vague)) {
        before->modifiers.erase(std::remove_if(before->modifiers.begin(), before->modifiers.end(), vague),
                                before->modifiers.end());
        before->count = static_cast<int>(T[q].number);
        before->plural = before->count > 1;
        return;
      }
      Event e = s.ev(Ev::kGroupCount, m);
      e.ival = static_cast<int>(T[q].number);
      s.emit(e);
    }
  });
  // "every vehicle ahead of us, four in total,": the same.
  add("# in total|all", [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kGroupCount, m);
    e.ival = static_cast<int>(T[m.begin].number);
    s.emit(e);
  });
  // "a car alongside on each side of it", "cross traffic from both sides": one on each side (a single
  // vehicle named becomes two).
  add("on|from|at each|either|both side|sides of?", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kEachSide, m);
    e.mode = 1;
    s.emit(e);
  });
  // "three lanes in my direction and two for the oncoming traffic": the count of the other direction.
  add("# for|in @det? oncoming|opposite|opposing|other traffic|direction|way|side", [&T](Scanner& s, const Match& m) {
    bool lanes_before = false;
    for (size_t k = m.begin >= 8 ? m.begin - 8 : 0; k < m.begin; ++k)
      lanes_before = lanes_before || T[k].lemma == "lane";
    if (!lanes_before) return;
    Event e = s.ev(Ev::kMapLanes, m);
    e.ival = static_cast<int>(T[m.begin].number);
    e.mode = kLanesOpposite;
    s.emit(e);
  });
  // The same with the word "lanes" left out and any of the qualifiers "N lanes" takes: "two lanes our way and
  // one the other way", "three heading north and two going the opposite way", "..., two in ours": a count of
  // lanes when the last noun before it is "lane(s)" (not a vehicle).
  add("# going|heading|travelling|traveling|running|flowing|coming|for|in? @det? "
      "oncoming|opposite|opposing|other|our|my|same|ego|reverse traffic|direction|way|side|ones?",
      [&T](Scanner& s, const Match& m) {
        bool lanes_before = false;
        for (size_t k = m.begin; k > 0 && k + 8 > m.begin; --k) {
          const Token& b = T[k - 1];
          if (is_vehicle_noun(b.lemma) || b.text == "." || b.text == ";") break;
          if (b.lemma == "lane") {
            lanes_before = true;
            break;
          }
        }
        bool same = false, dir = false;
        for (size_t k = m.begin + 1; k < m.end; ++k) {
          const std::string& w = T[k].lemma;
          same = same || w == "our" || w == "my" || w == "same" || w == "ego";
          dir = dir || w == "traffic" || w == "direction" || w == "way" || w == "side";
        }
        if (!lanes_before || !dir) {
          for (size_t k = m.begin; k < m.end; ++k) T[k].used = false;
          s.extra_end = m.begin + 1;
          return;
        }
        Event e = s.ev(Ev::kMapLanes, m);
        e.ival = static_cast<int>(T[m.begin].number);
        e.mode = same ? kLanesSame : kLanesOpposite;
        s.emit(e);
      });
  // "at the lights": a signalised junction.
  add("at|to|approach|approaching|toward|near|before @det? traffic? light|lights|signal|signals|stoplight",
      map_event(Ev::kMapIntersection, 0));
  // "in a line", "in single file": a formation; the placements come from the rest of the text.
  add("in @det? single? line|row|column|file|convoy|platoon", [](Scanner& s, const Match& m) {
    (void)s;
    (void)m;
  });
  // "at the stop line": the ego waits right at the junction.
  add("at @det? stop line", [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kMapIntersection, m);
    e.mode = 1;
    s.emit(e);
  });
  // "joins the carriageway", "merges onto the main road": onto a road from a ramp.
  add("merge|merging|join|joining onto|into|on? @det? main? carriageway|mainline|main|traffic|flow road?",
      [](Scanner& s, const Match& m) {
        Event e = s.ev(Ev::kInteraction, m);
        e.ival = static_cast<int>(Interaction::kMerge);
        e.mode = 2;
        s.emit(e);
        s.emit(s.ev(Ev::kMapHighway, m));
      });

  // ---- Phrases found missing by blind set 5 (each general; docs/interpreter.md "Fixes after set 5") ----

  // Lane changes with every verb of a sideways move and "out" / "over" / "across": "pulls out to the
  // left", "swings out into the right lane", "eases over into the lane on its left", "merges right".
  add("@shift out|over|across|back? to|toward|towards @det? left|right side|lane?", change);
  add("@shift out|over|across|back? into|to|onto @det? left|right lane", change);
  add("@shift out|over|across? into|to|onto @det? lane on|to @det? left|right", change);
  add("@shift lane out|over|across? to|into|onto @det? left|right lane|side?", change);
  // "moves right", "merges left", "pulls out left": a bare side after the verb; "pulls out right in
  // front of us" ("right" as in "just") is no side.
  add("@shift2 out|over|across? left|right", [&T, change](Scanner& s, const Match& m) {
    static const std::set<std::string> kAfter = {"in", "behind", "ahead",  "next",  "beside", "alongside",
                                                 "at", "by",     "before", "after", "there",  "up",
                                                 "on", "away",   "across", "past",  "onto"};
    if (T[m.end - 1].lemma == "right" && s.in_range(m.end) && kAfter.count(T[m.end].lemma)) {
      for (size_t k = m.begin + 1; k < m.end; ++k) T[k].used = false;
      s.extra_end = m.begin + 1;
      s.emit(s.ev(Ev::kMoves, m));
      return;
    }
    change(s, m);
  });
  // "changes to the rightmost lane", "moves over into the fast lane": a lane change towards that edge.
  // Driving on the left the fast (offside) lane is on the right and the nearside lane on the left.
  add("@shift lane? out|over|across? to|into|onto @det? leftmost|rightmost|fast|slow|overtaking|passing|offside|"
      "outside|nearside|inside|kerbside|curbside lane",
      [&T](Scanner& s, const Match& m) {
        const bool lht = left_hand_traffic(T);
        bool left = false;
        for (size_t k = m.begin; k < m.end; ++k) {
          const std::string& w = T[k].lemma;
          const bool fast =
              w == "fast" || T[k].text == "overtaking" || T[k].text == "passing" || w == "offside" || w == "outside";
          const bool slow = w == "nearside" || w == "inside" || w == "kerbside" || w == "curbside";
          left = left || w == "leftmost" || (fast && !lht) || (slow && lht);
        }
        s.emit(maneuver_event(s, m, left ? Maneuver::kChangeLeft : Maneuver::kChangeRight));
      });
  // "moves into lane 2", "changes to lane 3 (counted from the left)": a lane change that ends in that lane
  // (its side from the lane it starts in, read after the text).
  add("@shift lane? out|over|across|back? into|to|onto lane #", [&T](Scanner& s, const Match& m) {
    s.emit(maneuver_event(s, m, Maneuver::kChangeAny));
    Event e = s.ev(Ev::kLane, m);
    e.word = "target";
    e.ival = static_cast<int>(T[m.end - 1].number);
    e.mode = lanes_from_left(T, m.begin, m.end) ? kLaneFromLeft : kLaneAbs;
    s.emit(e);
  });
  // "moves left into our lane", "pulls out right into the ego's lane": a merge next to the ego from the
  // other side.
  const auto into_ego_lane = [&T](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kInteraction, m);
    e.ival = static_cast<int>(Interaction::kMerge);
    const int side = side_of(T, m);
    e.mode = side > 0 ? 20 : side < 0 ? 21 : 3;
    e.word = "ego lane";
    s.emit(e);
  };
  add("@shift out|over|across|back? left|right? into|in|to our|my|ours|mine lane?", into_ego_lane);
  add("@shift out|over|across|back? left|right? into|in|to @det? ego|av|sut 's lane", into_ego_lane);
  add("@shift out|over|across|back? left|right? into|in|to @det? host|test vehicle|car 's lane", into_ego_lane);
  // "joins our lane", "enters the ego's lane": the same (from the side of its ramp or lane).
  add("join|joining|enter|entering our|my lane", into_ego_lane);
  add("join|joining|enter|entering @det? ego|av|sut 's lane", into_ego_lane);
  // "(performs a right lane change) into the ego lane", "into the AV lane": the ego's lane named as a compound
  // (no "'s"), after the change that takes it there.
  add("into|onto @det? ego|av|sut|vut lane", into_ego_lane);
  add("@shift out|over|across|back? left|right? into|in|to @det? ego|av|sut|vut lane", into_ego_lane);
  // "drifts towards us", "veers toward our lane": the same.
  add("drift|veer|swerve|wander|edge|lurch|move|creep toward|towards us|me|our|my lane?", into_ego_lane);
  // "drifts over the centre line towards us", "veers across the white line toward me": the same, the road
  // marking crossed on the way (an oncoming vehicle stays oncoming: the parser notes the merge ignored).
  add("drift|veer|swerve|wander|edge|lurch|move|creep|stray over|across|onto @det? centre|center|central|middle|white|"
      "yellow|dividing line toward|towards us|me|our|my lane?",
      into_ego_lane);
  add("drift|veer|swerve|wander|edge|lurch|move|creep toward|towards @det? ego|av 's? lane?", into_ego_lane);

  // "drives straight past it (a parked car)": going by without an overtake; the vehicle passed is an object.
  const auto moves_by = [](Scanner& s, const Match& m) {
    Event e = s.ev(Ev::kMoves, m);
    e.wants_object = true;
    s.emit(e);
  };
  add("drive|travel|go|move|cruise|ride|continue|carry|roll|coast on? straight past|by",
      [moves_by](Scanner& s, const Match& m) {
        s.emit(maneuver_event(s, m, Maneuver::kStraight));
        moves_by(s, m);
      });
  add("past", moves_by);
  // "four cars are queued in front of us", "lined up ahead of the ego": a standing queue ahead of X.
  add("queue|queued|queueing|queuing|line|lined up? in? front|ahead of", [rel](Scanner& s, const Match& m) {
    s.emit(maneuver_event(s, m, Maneuver::kStationary));
    rel(Rel::kAhead, true)(s, m);
  });
  // "a taxi facing towards us", "parked facing the other way": the opposite direction.
  add("face|facing|point|pointing toward|towards? us|me|ego|av", heading(Heading::kOpposite));
  add("face|facing|point|pointing toward|towards? the|our ego|av|car|vehicle", heading(Heading::kOpposite));
  add("face|facing|point|pointing @det? other|opposite|wrong way|direction", heading(Heading::kOpposite));
  add("face|facing|point|pointing @det? same way|direction as? us?", heading(Heading::kSame));

  // Lane numbering. "lane 2 of 4", "lane three out of three": the lane and the lanes in that direction
  // (counted from the right unless the sentence says from the left).
  add("in|on|occupy|use|take? lane # out? of #", [&T](Scanner& s, const Match& m) {
    std::vector<int> nums;
    for (size_t k = m.begin; k < m.end; ++k)
      if (T[k].kind == TokenKind::kNumber) nums.push_back(static_cast<int>(T[k].number));
    Event e = s.ev(Ev::kLane, m);
    e.ival = nums.front();
    e.mode = lanes_from_left(T, m.begin, m.end) ? kLaneFromLeft : kLaneAbs;
    s.emit(e);
    Event l = s.ev(Ev::kMapLanes, m);
    l.ival = nums.back();
    l.mode = kLanesSame;
    s.emit(l);
  });
  // "three same-direction lanes", "two oncoming lanes", "a three-lane opposing carriageway".
  add("# same|our|my|this direction|way? lane", lanes_of(kLanesSame));
  add("# opposite|oncoming|opposing|contraflow direction? lane", lanes_of(kLanesOpposite));
  add("# lane opposite|oncoming|opposing carriageway|road|roadway|side|direction", lanes_of(kLanesOpposite));
  // "occupies the rightmost lane", "uses the middle lane": the lane by its word after a verb of place.
  add("occupy|use|take|sit|be in? @det? leftmost|rightmost|middle|center|central|inner|outer lane", lane_word);
  // "the rightmost of two lanes", "in the left one of three lanes": the lane and the lanes in the ego's
  // direction (not a two-lane road).
  add("in|on|occupy|use|take? @det? leftmost|rightmost|middle|center|central|inner|outer|left|right one? of @det? # "
      "lane",
      [&T](Scanner& s, const Match& m) {
        Event e = s.ev(Ev::kLane, m);
        e.mode = kLaneWord;
        int n = 0;
        for (size_t k = m.begin; k < m.end; ++k) {
          const std::string& w = T[k].lemma;
          if (w == "leftmost" || w == "inner" || w == "left") e.word = "leftmost";
          if (w == "rightmost" || w == "outer" || w == "right") e.word = "rightmost";
          if (w == "middle" || w == "center" || w == "central") e.word = "middle";
          if (T[k].kind == TokenKind::kNumber) n = static_cast<int>(T[k].number);
        }
        s.emit(e);
        Event l = s.ev(Ev::kMapLanes, m);
        l.ival = n;
        l.mode = kLanesSame;
        s.emit(l);
      });
  // "Middle lane of a three-lane street" (a terse note with no verb): the lane of the one it describes.
  add("leftmost|rightmost|middle|center|central|inner|outer lane of", lane_word);
  // "no oncoming lanes", "no opposing traffic lanes": a one-way road.
  add("no oncoming|opposite|opposing|contraflow traffic? lane", map_event(Ev::kMapOneWay));
  // "a 2+2 road", "a 3+3 motorway": the lanes of each direction, the ego's first.
  add("# plus # lane? road|carriageway|highway|motorway|freeway|expressway|street|dual|layout|configuration|cross|"
      "section",
      [&T](Scanner& s, const Match& m) {
        if (T[m.begin].number < 1 || T[m.begin].number > 6 || T[m.begin + 2].number > 6) return;
        Event a = s.ev(Ev::kMapLanes, m);
        a.ival = static_cast<int>(T[m.begin].number);
        a.mode = kLanesSame;
        s.emit(a);
        Event b = s.ev(Ev::kMapLanes, m);
        b.ival = static_cast<int>(T[m.begin + 2].number);
        b.mode = kLanesOpposite;
        s.emit(b);
      });
  // "Car-following on a freeway:" names the kind of scenario; who follows whom is in the sentence.
  add("carfollowing", [](Scanner& s, const Match& m) {
    (void)s;
    (void)m;
  });
  // "(right-hand traffic)": the side traffic drives on; right-hand is what the codes assume.
  add("right traffic|drive|driving", [](Scanner& s, const Match& m) {
    (void)s;
    (void)m;
  });
}

}  // namespace itraj::text::detail
