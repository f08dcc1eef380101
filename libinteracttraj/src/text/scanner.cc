// The scanner: at each token a clause boundary, a vehicle mention, or the longest phrase rule.
#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <map>
#include <set>

#include "interacttraj/core/error.h"
#include "scanner.h"

namespace itraj::text::detail {

// ---- Phrase patterns ---------------------------------------------------------------------------

std::vector<Elem> compile(const std::string& spec) {
  static const std::map<std::string, std::string> kMacros = {
      {"@det", "the|a|an|its|their|his|her|our|my|this|that|your"},
      {"@side", "left|right"},
      {"@dunit", "m|meter|foot|ft|yard|km|kilometer"},
      {"@vunit", "mps|kmh|kph|mph"},
      // Verbs of a sideways move (a lane change with a side; "go" and "get" only with a preposition).
      {"@shift",
       "change|switch|move|shift|swerve|veer|drift|steer|pull|cut|go|get|step|swing|duck|nip|merge|maneuver|edge|"
       "ease|slide|squeeze|dart|weave|slot|nudge|head"},
      {"@shift2", "move|shift|swerve|veer|drift|steer|pull|swing|duck|nip|merge|maneuver|edge|ease|slide|dart|nudge"},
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

static bool elem_matches(const Elem& e, const Token& t) {
  if (t.kind == TokenKind::kPunct) return false;
  for (const auto& a : e.alts) {
    if (a == "#" ? t.kind == TokenKind::kNumber : (a == t.lemma || a == t.text)) return true;
  }
  return false;
}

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

// A noun that is a count: "a pair / couple (of)" 2, "a trio (of)" 3, "a quartet" 4, "a quintet" 5; 0 otherwise.
static int collective_count(const std::string& lemma) {
  if (lemma == "pair" || lemma == "couple" || lemma == "duo") return 2;
  if (lemma == "trio" || lemma == "threesome") return 3;
  if (lemma == "quartet" || lemma == "foursome") return 4;
  if (lemma == "quintet") return 5;
  return 0;
}

int side_of(const std::vector<Token>& t, const Match& m) {
  for (size_t i = m.begin; i < m.end; ++i) {
    if (t[i].lemma == "left") return +1;
    if (t[i].lemma == "right") return -1;
  }
  return 0;
}

// ---- Scanning ----------------------------------------------------------------------------------------

size_t Scanner::conjunction(size_t i) {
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
  static const std::set<std::string> kHard = {"then",    "while",     "as",   "when",   "after",   "before",
                                              "because", "but",       "so",   "until",  "whereas", "although",
                                              "though",  "meanwhile", "once", "whilst", "since",   "whereupon"};
  if (kHard.count(w)) {
    // "It then merges", "the car then turns": "then" between a subject and its verb starts no clause.
    if (w == "then" && !clauses_.back().items.empty() &&
        std::all_of(clauses_.back().items.begin(), clauses_.back().items.end(),
                    [](const Item& x) { return x.type == ItemType::kMention; })) {
      toks_[i].used = true;
      return 1;
    }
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
    clauses_.back().opener = w;
    return 1;
  }
  // "we see the oncoming cars held at the light": what is seen is a clause of its own.
  if ((w == "see" || w == "notice" || w == "watch" || w == "spot" || w == "observe") && i > 0 &&
      !clauses_.back().items.empty() && clauses_.back().items.back().type == ItemType::kMention) {
    toks_[i].used = true;
    new_clause(1);
    return 1;
  }
  if ((w == "which" || w == "who" || w == "that") && i > 0 && !clauses_.back().items.empty() &&
      clauses_.back().items.back().type == ItemType::kMention) {
    toks_[i].used = true;
    new_clause(2);
    // "a taxi which then cuts in": the "then" starts no clause of its own.
    if (i + 1 < toks_.size() && toks_[i + 1].lemma == "then" && !toks_[i + 1].used) {
      toks_[i + 1].used = true;
      return 2;
    }
    return 1;
  }
  // "We are passed by a van, which then cuts in": after a comma too, when the mention before it is
  // another vehicle (not "us" / "me").
  if (w == "which" && i > 0 && clauses_.back().items.size() >= 2 &&
      clauses_.back().items.back().type == ItemType::kComma) {
    const Item& before = clauses_.back().items[clauses_.back().items.size() - 2];
    // "A van tails the test car, which follows a bus": the ego by a noun ("the ego", "our car") too.
    const std::string& bp = before.m.phrase;
    const bool ego_noun = before.m.pron == Pron::kEgo && bp != "we" && bp != "us" && bp != "me" && bp != "i" &&
                          bp != "ourselves" && bp != "myself";
    if (before.type == ItemType::kMention && (before.m.pron == Pron::kNone || ego_noun)) {
      toks_[i].used = true;
      clauses_.back().items.pop_back();
      new_clause(2);
      // "which then pulls in": the "then" starts no clause of its own.
      if (i + 1 < toks_.size() && toks_[i + 1].lemma == "then" && !toks_[i + 1].used) {
        toks_[i + 1].used = true;
        return 2;
      }
      return 1;
    }
  }
  return 0;
}

void Scanner::traffic_apposition() {
  auto is_traffic = [](const Item& x) {
    const std::string& tp = x.m.phrase;
    return x.type == ItemType::kMention && !x.m.count_given && tp.size() >= 7 &&
           tp.compare(tp.size() - 7, 7, "traffic") == 0;
  };
  auto& items = clauses_.back().items;
  if (items.empty()) return;
  Item& cur = items.back();
  if (cur.type != ItemType::kMention) return;
  // "Ahead, a lorry swings right", "Behind us, two vans wait": a placement that opens the sentence
  // before a comma is the first mention's.
  if (clauses_.back().start == 0 && items.size() >= 3 && items[items.size() - 2].type == ItemType::kComma) {
    bool places = true;
    for (size_t k = 0; k + 2 < items.size(); ++k) {
      const Item& x = items[k];
      places = places && x.type == ItemType::kEvent &&
               (x.e.kind == Ev::kRel || x.e.kind == Ev::kDistance || x.e.kind == Ev::kClose || x.e.kind == Ev::kFar);
    }
    if (places && cur.m.pron == Pron::kNone) {
      std::vector<Item> moved(items.begin(), items.end() - 2);
      Item keep = cur;
      items.clear();
      items.push_back(std::move(keep));
      for (Item& x : moved) items.push_back(std::move(x));
      return;
    }
  }
  if (!cur.m.count_given || cur.m.count < 1) return;
  // "the oncoming traffic, four vans, ..." / "the oncoming traffic - four vans - ...".
  size_t t = items.size();
  if (items.size() >= 3 && items[items.size() - 2].type == ItemType::kComma && is_traffic(items[items.size() - 3]))
    t = items.size() - 3;
  if (items.size() >= 2 && is_traffic(items[items.size() - 2])) t = items.size() - 2;
  if (t < items.size()) {
    for (const Event& e : items[t].m.modifiers) cur.m.modifiers.push_back(e);
    cur.m.phrase = items[t].m.phrase + ", " + cur.m.phrase;
    Item keep = cur;
    items.erase(items.begin() + static_cast<long>(t), items.end());
    items.push_back(std::move(keep));
    return;
  }
  // "Oncoming traffic heading towards us: three vans, ...": the count after the colon is that traffic,
  // in its clause.
  if (items.size() != 1 || !after_colon_ || clauses_.size() < 2) return;
  auto& prev = clauses_[clauses_.size() - 2].items;
  size_t mentions = 0, at = prev.size();
  for (size_t k = 0; k < prev.size(); ++k) {
    if (prev[k].type == ItemType::kMention && prev[k].m.pron != Pron::kEgo) ++mentions, at = at == prev.size() ? k : at;
  }
  if (mentions != 1 || !is_traffic(prev[at])) return;
  Item keep = cur;
  for (const Event& e : prev[at].m.modifiers) keep.m.modifiers.push_back(e);
  keep.m.phrase = prev[at].m.phrase + ": " + keep.m.phrase;
  prev[at] = std::move(keep);
  items.clear();
}

size_t Scanner::lane_drop_reference(size_t i) {
  if (lane_drop_side == 0 || i + 1 >= toks_.size() || toks_[i].used || toks_[i + 1].used) return 0;
  const std::string& w = toks_[i].lemma;
  if (w != "in" && w != "from") return 0;
  size_t end = 0;
  if (toks_[i + 1].lemma == "it") end = i + 2;
  if ((toks_[i + 1].lemma == "that" || toks_[i + 1].lemma == "this") && i + 2 < toks_.size() &&
      toks_[i + 2].lemma == "lane")
    end = i + 3;
  if (end == 0) return 0;
  for (size_t k = i; k < end; ++k) toks_[k].used = true;
  Event e;
  e.kind = Ev::kLane;
  e.mode = kLaneOffset;
  e.ival = lane_drop_side;
  e.phrase = phrase(i, end);
  emit(e);
  return end - i;
}

size_t Scanner::mention(size_t i) {
  Mention m;
  const size_t start = i;
  auto word = [&](size_t k) -> const Token* { return k < toks_.size() && !toks_[k].used ? &toks_[k] : nullptr; };
  // A vehicle noun after words that describe it ("four surrounding vehicles", "3 additional cars").
  auto noun_after_words = [&](size_t z) {
    for (size_t e = z + 3; z < e && word(z) && word(z)->kind == TokenKind::kWord; ++z) {
      if (is_vehicle_noun(word(z)->lemma)) return true;
      const std::string& x = word(z)->text;
      const bool ing = x.size() > 4 && x.compare(x.size() - 3, 3, "ing") == 0;
      if (!is_descriptive_adjective(word(z)->lemma) && !ing && x != "additional" && x != "more" && x != "extra")
        return false;
    }
    return false;
  };
  std::vector<size_t> unknown_words;  // words of the noun phrase no list knows ("three army trucks"): reported
  auto finish = [&](size_t end) {
    for (size_t k = start; k < end; ++k) toks_[k].used = true;
    for (size_t k : unknown_words) toks_[k].used = false;
    mention_end_ = end;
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
  // "the stopped ego", "the waiting AV", "our slow test vehicle": the ego with its state.
  if ((w == "the" || w == "our" || w == "my") && word(i + 1) && word(i + 2)) {
    const Token& a = *word(i + 1);
    const std::string& n2 = word(i + 2)->lemma;
    size_t end = 0;
    if (n2 == "ego" || n2 == "av" || n2 == "sut") {
      end = i + 3;
      if (word(end) && (word(end)->lemma == "car" || word(end)->lemma == "vehicle")) ++end;
    } else if ((n2 == "test" || n2 == "host" || n2 == "subject") && word(i + 3) &&
               (word(i + 3)->lemma == "car" || word(i + 3)->lemma == "vehicle")) {
      end = i + 4;
    }
    Event st;
    st.phrase = a.text;
    st.kind = Ev::kUnsupported;
    if (a.text == "stopped" || a.text == "waiting" || a.text == "stationary" || a.text == "parked" ||
        a.text == "standing" || a.text == "idling") {
      st.kind = Ev::kManeuver;
      st.ival = static_cast<int>(Maneuver::kStationary);
    } else if (a.text == "slow") {
      st.kind = Ev::kSpeedClass;
      st.ival = static_cast<int>(SpeedClass::kSlow);
    }
    if (end && st.kind != Ev::kUnsupported) {
      m.modifiers.push_back(st);
      return ego(end);
    }
  }
  if (const size_t n = ego_phrase_length(i, false)) return ego(i + n);
  // "we both", "both of us": the ego and the vehicle just mentioned.
  if (w == "we" && word(i + 1) && (word(i + 1)->lemma == "both" || word(i + 1)->lemma == "all")) {
    m.pron = Pron::kEgo;
    m.plural = true;
    m.count = 2;
    return finish(i + 2);
  }
  // "(the target 20 m ahead of the ego), both at 16 m/s": "both" after a comma, before a speed or a verb of
  // motion, is the ego and the vehicle just named.
  if (w == "both" && i > 0 && toks_[i - 1].text == "," && word(i + 1) &&
      (word(i + 1)->lemma == "at" || word(i + 1)->text == "doing" || word(i + 1)->text == "travelling" ||
       word(i + 1)->text == "traveling" || word(i + 1)->text == "going" || word(i + 1)->text == "driving" ||
       word(i + 1)->text == "moving" || word(i + 1)->text == "cruising")) {
    m.pron = Pron::kEgo;
    m.plural = true;
    m.count = 2;
    return finish(i + 1);
  }
  if (w == "both" && word(i + 1) && word(i + 1)->lemma == "of" && word(i + 2) &&
      (word(i + 2)->lemma == "us" || word(i + 2)->lemma == "we")) {
    m.pron = Pron::kEgo;
    m.plural = true;
    m.count = 2;
    return finish(i + 3);
  }
  if (w == "we" || w == "us" || w == "i" || w == "me" || w == "ours" || w == "mine" || w == "myself" ||
      w == "ourselves") {
    return ego(i + 1);
  }
  // "no other vehicles", "no other traffic": nobody else (creates nothing).
  if (w == "no" && word(i + 1)) {
    size_t k = i + 1;
    if (word(k) && word(k)->lemma == "other") ++k;
    if (word(k) && (is_vehicle_noun(word(k)->lemma) || word(k)->lemma == "traffic")) {
      m.none = true;
      m.count = 0;
      m.noun = is_vehicle_noun(word(k)->lemma) ? word(k)->lemma : "vehicle";
      return finish(k + 1);
    }
  }
  // "nobody else", "no one else", "nothing else", "the only vehicle", "alone": nobody else either.
  {
    size_t k = 0;
    if ((w == "nobody" || w == "noone" || w == "nothing") && word(i + 1) && word(i + 1)->lemma == "else") k = i + 2;
    if (w == "no" && word(i + 1) && word(i + 1)->text == "one" && word(i + 2) && word(i + 2)->lemma == "else")
      k = i + 3;
    if ((w == "the" || w == "an" || w == "a") && word(i + 1) && word(i + 1)->lemma == "only" && word(i + 2) &&
        (word(i + 2)->lemma == "vehicle" || word(i + 2)->lemma == "car" || word(i + 2)->text == "one") &&
        !word(i + 2)->plural) {
      k = i + 3;
    }
    if (w == "alone") k = i + 1;
    if (k) {
      m.none = true;
      m.count = 0;
      m.noun = "vehicle";
      return finish(k);
    }
  }
  // "nobody changes lanes", "no one overtakes", "no vehicle turns": every vehicle, the action negated.
  {
    size_t k = 0;
    if (w == "nobody" || w == "noone") k = i + 1;
    if (w == "no" && word(i + 1) && word(i + 1)->text == "one") k = i + 2;
    // "neither of us changing lane", "none of them turns", "neither vehicle brakes": all of them.
    if ((w == "neither" || w == "none") && word(i + 1) && word(i + 1)->lemma == "of" && word(i + 2) &&
        (word(i + 2)->lemma == "us" || word(i + 2)->lemma == "them" || word(i + 2)->lemma == "we" ||
         word(i + 2)->lemma == "they"))
      k = i + 3;
    if ((w == "neither" || w == "none") && word(i + 1) && word(i + 1)->lemma == "of" && word(i + 2) &&
        word(i + 2)->lemma == "the" && word(i + 3) &&
        (word(i + 3)->lemma == "two" || word(i + 3)->lemma == "vehicle" || word(i + 3)->lemma == "car") &&
        word(i + 3)->plural == (word(i + 3)->lemma != "two"))
      k = i + 4;
    if (w == "neither" && word(i + 1) && (word(i + 1)->lemma == "vehicle" || word(i + 1)->lemma == "car")) k = i + 2;
    if (w == "no" && word(i + 1) && (word(i + 1)->lemma == "vehicle" || word(i + 1)->lemma == "car") &&
        !(word(i + 2) && (word(i + 2)->lemma == "else" || word(i + 2)->lemma == "other")))
      k = i + 2;
    const Token* v = k ? word(k) : nullptr;
    // "nobody is moving", "no one moving": everyone, with the verb of motion (the filler words "be", "move").
    const bool anyone = w == "nobody" || w == "noone" || (w == "no" && k == i + 2 && word(i + 1)->text == "one");
    if (v && v->lemma != "else" &&
        (!is_filler(v->lemma) || (anyone && (v->lemma == "be" || v->lemma == "move" || v->lemma == "keep"))) &&
        !is_vehicle_noun(v->lemma)) {
      m.pron = Pron::kAll;
      m.plural = true;
      const size_t r = finish(k);
      Event neg;
      neg.kind = Ev::kNegate;
      neg.phrase = phrase(i, k);
      emit(neg);
      return r;
    }
  }
  // "every vehicle in the scene", "all the cars on the road, ours included", "each car, including us":
  // every vehicle, the ego included.
  if ((w == "every" || w == "each" || w == "all") && word(i + 1)) {
    size_t q = i + 1;
    if (w == "all" && word(q) && word(q)->lemma == "the") ++q;
    const Token* n = word(q);
    if (n && (n->lemma == "vehicle" || n->lemma == "car" || (w != "all" && n->text == "one")) &&
        (w == "all") == n->plural) {
      ++q;
      bool scene = false, ego_in = false;
      if (word(q) && (word(q)->lemma == "in" || word(q)->lemma == "on") && word(q + 1) && word(q + 1)->lemma == "the" &&
          word(q + 2) &&
          (word(q + 2)->lemma == "scene" || word(q + 2)->lemma == "scenario" || word(q + 2)->lemma == "road" ||
           word(q + 2)->lemma == "simulation")) {
        scene = true;
        q += 3;
      }
      size_t r = q;
      if (r < toks_.size() && toks_[r].text == ",") ++r;
      auto ego_words = [&](size_t z) -> size_t {
        const Token* a = word(z);
        if (!a) return 0;
        if (a->lemma == "us" || a->lemma == "ours" || a->lemma == "me" || a->lemma == "mine") return 1;
        if ((a->lemma == "the" || a->lemma == "our") && word(z + 1) &&
            (word(z + 1)->lemma == "ego" || word(z + 1)->lemma == "av" || word(z + 1)->lemma == "car"))
          return 2;
        return 0;
      };
      size_t end = 0;
      if (word(r) && (word(r)->text == "including" || word(r)->text == "incl") && ego_words(r + 1))
        end = r + 1 + ego_words(r + 1);
      else if (ego_words(r) && word(r + ego_words(r)) && word(r + ego_words(r))->text == "included")
        end = r + ego_words(r) + 1;
      if (end) {
        ego_in = true;
        q = end;
      }
      if (scene || ego_in) {
        m.pron = Pron::kAll;
        m.plural = true;
        return finish(q);
      }
    }
  }
  // "the queue moves off", "the whole line starts moving": every vehicle (the queue the text set up,
  // the ego in it), when a verb of starting follows.
  if (w == "the" && word(i + 1)) {
    size_t q = i + 1;
    if (word(q)->lemma == "whole" || word(q)->lemma == "entire") ++q;
    static const std::set<std::string> kStart = {"move", "start", "pull", "set",  "get",  "begin",
                                                 "roll", "creep", "inch", "edge", "crawl"};
    if (word(q) && (word(q)->lemma == "queue" || word(q)->lemma == "line") && word(q + 1) &&
        kStart.count(word(q + 1)->lemma)) {
      m.pron = Pron::kAll;
      m.plural = true;
      return finish(q + 1);
    }
  }
  // "brakes to a stop because the queue ahead is stopped": a queue the text names no vehicles of (none
  // before it, no vehicle noun after it in the sentence) is a few vehicles (three, noted).
  if (w == "the" && word(i + 1) && (word(i + 1)->lemma == "queue" || word(i + 1)->lemma == "tailback")) {
    bool named = false;
    for (const Clause& c : clauses_)
      for (const Item& x : c.items) named = named || (x.type == ItemType::kMention && x.m.pron == Pron::kNone);
    for (size_t z = i + 2; z < toks_.size() && !named; ++z) {
      if (toks_[z].kind == TokenKind::kPunct && toks_[z].text != ",") break;
      named = is_vehicle_noun(toks_[z].lemma) || toks_[z].kind == TokenKind::kNumber || toks_[z].lemma == "traffic";
    }
    if (!named) {
      m.count = 3;
      m.count_given = true;
      m.plural = true;
      m.definite = false;
      m.noun = "vehicle";
      Event e;
      e.kind = Ev::kUnsupported;
      e.word = "count";
      e.ival = 3;
      e.phrase = phrase(i, i + 2);
      m.modifiers.push_back(e);
      return finish(i + 2);
    }
  }
  // "everyone keeps driving straight": every vehicle, the ego included.
  if (w == "everyone" || w == "everybody") {
    m.pron = Pron::kAll;
    m.plural = true;
    return finish(i + 1);
  }
  // "(I'm waiting at a red light,) third car in the queue": the ego's queue position (a rule), not a
  // vehicle, when the clause is the ego's.
  {
    size_t k = i;
    if (word(k) && word(k)->lemma == "the") ++k;
    if (word(k) && word(k)->ordinal > 0) {
      size_t q = k + 1;
      if (word(q) && (word(q)->lemma == "car" || word(q)->lemma == "vehicle" || word(q)->text == "one")) ++q;
      if (word(q) && word(q)->lemma == "in") ++q;
      if (word(q) && (word(q)->lemma == "the" || word(q)->lemma == "a")) ++q;
      bool ego_clause = false;
      for (const Item& it : clauses_.back().items) {
        if (it.type == ItemType::kMention) {
          ego_clause = it.m.pron == Pron::kEgo;
          break;
        }
      }
      if (ego_clause && q > k + 1 && word(q) && (word(q)->lemma == "queue" || word(q)->lemma == "line")) return 0;
    }
  }
  // "the scene has / contains three vehicles": the scene's count.
  if ((w == "scene" || w == "scenario" || w == "picture") && word(i + 1) &&
      (word(i + 1)->lemma == "have" || word(i + 1)->lemma == "with" || word(i + 1)->lemma == "contain" ||
       word(i + 1)->text == "contains" || word(i + 1)->lemma == "include" || word(i + 1)->text == "includes" ||
       word(i + 1)->text == "features" || word(i + 1)->text == "involves" || word(i + 1)->text == "shows")) {
    toks_[i].used = toks_[i + 1].used = true;
    const size_t n = mention(i + 2);
    // "the scenario contains four vehicles": the scene's count; "... has two sedans, one SUV and a van":
    // those vehicles.
    // Not "a scenario with three oncoming cars and two cars following us": a count with its own words
    // ("oncoming"), or the first of a list, is those vehicles.
    if (n && !clauses_.back().items.empty()) {
      Mention& x = clauses_.back().items.back().m;
      const bool described =
          !x.adjectives.empty() || std::any_of(x.modifiers.begin(), x.modifiers.end(),
                                               [](const Event& e) { return e.kind != Ev::kUnsupported; });
      const size_t after = i + 2 + n;
      const bool listed = after + 1 < toks_.size() && toks_[after].lemma == "and" && !toks_[after].used &&
                          toks_[after + 1].lemma != "no" && toks_[after + 1].lemma != "nothing" &&
                          toks_[after + 1].lemma != "nobody";
      // "a scenario with a pair of vehicles in front of the ego and a trio behind it": placed, those vehicles.
      static const std::set<std::string> kPlace = {"ahead", "behind", "beside", "alongside", "front", "following"};
      const bool placed =
          after < toks_.size() &&
          (kPlace.count(toks_[after].lemma) || kPlace.count(toks_[after].text) ||
           (toks_[after].lemma == "in" && after + 1 < toks_.size() && toks_[after + 1].lemma == "front"));
      if ((x.noun == "vehicle" || x.noun == "car" || x.other) && !described && !listed && !placed) x.total_hint = true;
    }
    return n ? n + 2 : 2;
  }
  // "traffic ahead is stationary", "the traffic in front of us moves off": vehicles (two, as a bare
  // plural) at that place; not "heavy traffic", "in traffic", "traffic light".
  if (w == "traffic" && word(i + 1)) {
    static const std::set<std::string> kPlace = {"ahead", "behind", "in", "beside", "alongside", "around"};
    static const std::set<std::string> kNotBefore = {"heavy",    "light", "busy", "dense", "congested", "rush",
                                                     "moderate", "much",  "lot",  "of",    "in",        "into",
                                                     "through",  "with",  "no",   "other", "little",    "thick"};
    const bool place_next =
        kPlace.count(word(i + 1)->lemma) > 0 &&
        !(word(i + 1)->lemma == "in" && word(i + 2) && word(i + 2)->lemma != "front" &&
          !(word(i + 3) && word(i + 3)->lemma == "lane") && !(word(i + 4) && word(i + 4)->lemma == "lane"));
    const bool before_ok = i == 0 || toks_[i - 1].kind != TokenKind::kWord || !kNotBefore.count(toks_[i - 1].lemma);
    if (place_next && before_ok) {
      m.plural = true;
      m.count = 2;
      m.noun = "vehicle";
      Event e;
      e.kind = Ev::kUnsupported;
      e.word = "bare-plural";
      e.phrase = "traffic";
      m.modifiers.push_back(e);
      return finish(i + 1);
    }
  }
  // "cross traffic", "oncoming traffic": a vehicle of that traffic.
  if ((w == "cross" || w == "crossing" || w == "oncoming" || w == "opposing" || w == "opposite") && word(i + 1) &&
      word(i + 1)->lemma == "traffic") {
    Event e;
    e.kind = Ev::kHeading;
    e.ival = static_cast<int>(w == "cross" || w == "crossing" ? Heading::kCrossing : Heading::kOpposite);
    e.phrase = phrase(i, i + 2);
    m.modifiers.push_back(e);
    m.noun = "vehicle";
    m.indefinite = true;
    if (w == "cross" || w == "crossing") {
      Event x;
      x.kind = Ev::kMapIntersection;
      x.phrase = e.phrase;
      m.modifiers.push_back(x);
    }
    return finish(i + 2);
  }
  // "the former", "the latter (car)": the first / second of the last two vehicles named.
  if (w == "the" && word(i + 1) && (word(i + 1)->text == "former" || word(i + 1)->text == "latter")) {
    m.pron = word(i + 1)->text == "former" ? Pron::kFormer : Pron::kLatter;
    size_t e = i + 2;
    if (word(e) && (is_vehicle_noun(word(e)->lemma) || word(e)->text == "one") && !word(e)->plural) ++e;
    return finish(e);
  }
  // "all of them", "both of those", "each of them": the last group.
  if ((w == "all" || w == "both" || w == "each") && word(i + 1) && word(i + 1)->lemma == "of" && word(i + 2) &&
      (word(i + 2)->lemma == "them" || word(i + 2)->lemma == "those" || word(i + 2)->lemma == "these")) {
    m.pron = Pron::kThey;
    m.plural = true;
    return finish(i + 3);
  }
  // "the first of them", "the second of those", "the last of them": one member of the last group.
  if (w == "the" && word(i + 1) && (word(i + 1)->ordinal > 0 || word(i + 1)->lemma == "last") && word(i + 2) &&
      word(i + 2)->lemma == "of" && word(i + 3) &&
      (word(i + 3)->lemma == "them" || word(i + 3)->lemma == "those" || word(i + 3)->lemma == "these")) {
    m.pron = Pron::kThey;
    m.member = word(i + 1)->lemma == "last" ? -1 : word(i + 1)->ordinal;
    return finish(i + 4);
  }
  // "...; all stopped", "all are stationary": "all" as the subject of its clause is every vehicle.
  static const std::set<std::string> kAllVerbs = {"be",   "stop",  "wait",  "stay",   "remain", "turn",      "go",
                                                  "move", "slow",  "brake", "drive",  "keep",   "sit",       "stand",
                                                  "halt", "start", "pull",  "cruise", "travel", "accelerate"};
  if (w == "all" && word(i + 1) && word(i + 1)->kind == TokenKind::kWord && clauses_.back().items.empty() &&
      (kAllVerbs.count(word(i + 1)->lemma) ||
       (word(i + 1)->text.size() > 3 && word(i + 1)->text.compare(word(i + 1)->text.size() - 2, 2, "ed") == 0))) {
    m.pron = Pron::kAll;
    m.plural = true;
    return finish(i + 1);
  }
  // "seven cars ... All cars drive north", "all the vehicles then stop": "all" with a generic noun and no number,
  // after vehicles were named, is every vehicle named, not more of them.
  if (w == "all") {
    size_t z = i + 1;
    if (word(z) && (word(z)->lemma == "the" || word(z)->lemma == "of")) ++z;
    if (word(z) && word(z)->lemma == "the") ++z;
    bool named = false;
    for (const Clause& c : clauses_)
      for (const Item& x : c.items) named = named || (x.type == ItemType::kMention && x.m.pron != Pron::kEgo);
    if (named && word(z) && word(z)->plural &&
        (word(z)->lemma == "car" || word(z)->lemma == "vehicle" || word(z)->lemma == "participant")) {
      m.pron = Pron::kAll;
      m.plural = true;
      return finish(z + 1);
    }
  }
  if (w == "it" && !(word(i + 1) && word(i + 1)->lemma == "'s")) {
    m.pron = Pron::kIt;
    return finish(i + 1);
  }
  // "she got it restarted", "he braked": a driver named before ("my pupil", "a learner"), its vehicle.
  if (w == "she" || w == "he" || w == "him") {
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

  // "four of us", "the three of us", "3 including ego": that many vehicles, the ego one of them.
  {
    size_t j = i;
    if ((w == "the" || w == "all" || w == "just" || w == "only") && word(i + 1) &&
        word(i + 1)->kind == TokenKind::kNumber)
      ++j;
    const Token* num = word(j);
    size_t end = 0;
    if (num && num->kind == TokenKind::kNumber && num->number >= 2 && num->number < 100 && word(j + 1)) {
      if (word(j + 1)->lemma == "of" && word(j + 2) && (word(j + 2)->lemma == "us" || word(j + 2)->lemma == "we")) {
        end = j + 3;
      } else if (word(j + 1)->text == "including" || word(j + 1)->text == "incl") {
        const size_t n = ego_phrase_length(j + 2, true);
        if (n > 0) end = j + 2 + n;
      }
    }
    if (end) {
      m.count = static_cast<int>(num->number);
      m.count_given = true;
      m.plural = true;
      m.noun = "vehicle";
      m.includes_ego = true;
      return finish(end);
    }
  }
  // "ego + 5", "us plus four", "the AV plus 3": that many vehicles besides the ego.
  if (t->kind == TokenKind::kNumber && t->text != "one" && i >= 2 && toks_[i - 1].lemma == "plus" &&
      (toks_[i - 2].lemma == "ego" || toks_[i - 2].lemma == "us" || toks_[i - 2].lemma == "me" ||
       toks_[i - 2].lemma == "av" || toks_[i - 2].lemma == "we" || toks_[i - 2].lemma == "i") &&
      !(word(i + 1) && (is_vehicle_noun(word(i + 1)->lemma) || word(i + 1)->lemma == "other" ||
                        word(i + 1)->lemma == "m" || word(i + 1)->lemma == "meter")) &&
      !noun_after_words(i + 1)) {
    m.count = static_cast<int>(t->number);
    m.count_given = true;
    m.plural = m.count > 1;
    m.other = true;
    m.noun = "vehicle";
    toks_[i - 1].used = true;
    return finish(i + 1);
  }
  // "ego plus four surrounding vehicles": the count's noun phrase, besides the ego ("plus" read).
  if (t->kind == TokenKind::kNumber && i >= 2 && !toks_[i - 1].used && toks_[i - 1].lemma == "plus" &&
      (is_ego_acronym(toks_[i - 2].lemma) || toks_[i - 2].lemma == "us" || toks_[i - 2].lemma == "me" ||
       toks_[i - 2].lemma == "we" || toks_[i - 2].lemma == "i"))
    toks_[i - 1].used = true;
  // Noun phrase: [det] [quantity] [adjectives] noun [number].
  size_t k = i;
  const bool no_determiner =
      !(word(k) && (word(k)->lemma == "the" || word(k)->lemma == "this" || word(k)->lemma == "these" ||
                    word(k)->lemma == "those" || word(k)->lemma == "both" || word(k)->lemma == "a" ||
                    word(k)->lemma == "an" || word(k)->lemma == "another"));
  // "all three (cars)", "all 4 of the vehicles": that many named before.
  const bool all_count = w == "all" && word(i + 1) && word(i + 1)->kind == TokenKind::kNumber &&
                         !(word(i + 2) && (word(i + 2)->lemma == "lane" || word(i + 2)->lemma == "way" ||
                                           word(i + 2)->lemma == "side" || word(i + 2)->lemma == "direction" ||
                                           word(i + 2)->lemma == "road" || word(i + 2)->lemma == "second"));
  if (all_count) {
    m.definite = true;
    m.group_ref = true;
    ++k;
  } else if (word(k) && (word(k)->lemma == "the" || word(k)->lemma == "this" || word(k)->lemma == "these" ||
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
  // "maybe ten cars", "about six trucks", "roughly 8 vehicles": a hedged count is that count (the hedge
  // part of the mention).
  static const std::set<std::string> kHedge = {"maybe",    "perhaps", "about",         "around",   "roughly", "approx",
                                               "nearly",   "almost",  "approximately", "possibly", "circa",   "some",
                                               "probably", "say"};
  auto unit_after = [&](size_t q) {
    static const std::set<std::string> kUnits = {"m",  "meter", "foot", "yard", "mps",    "kmh",   "mph",
                                                 "km", "kph",   "mile", "s",    "second", "minute"};
    return word(q) && kUnits.count(word(q)->lemma) > 0;
  };
  if (word(k) && kHedge.count(word(k)->lemma) && word(k + 1) && word(k + 1)->kind == TokenKind::kNumber &&
      !unit_after(k + 2) && !unit_after(k + 4))
    ++k;
  // "four or five cars", "two to three trucks", "six or seven ahead": a range of counts, read as its lower end.
  size_t range = 0;
  if (word(k) && word(k)->kind == TokenKind::kNumber && word(k + 1) &&
      (word(k + 1)->lemma == "or" || word(k + 1)->lemma == "to") && word(k + 2) &&
      word(k + 2)->kind == TokenKind::kNumber && word(k + 2)->number > word(k)->number && !unit_after(k + 3))
    range = 2;
  // "one is behind us", "four cars ahead and two behind", "one on each side": after a number word
  // (not a digit: "20 m", "lane 2"), a verb, a place or a participle and not a noun; the number is
  // that many vehicles, the noun left out.
  auto elided_noun_after = [&](size_t q) {
    const Token* num = word(q);
    const Token* nx = word(q + 1);
    // "a trio behind it", "a pair ahead": a collective noun counts as a number word.
    const bool collective =
        num && collective_count(num->lemma) > 0 && q > 0 && word(q - 1) &&
        (word(q - 1)->lemma == "a" || word(q - 1)->lemma == "the" || word(q - 1)->lemma == "another");
    if (!num || (num->kind != TokenKind::kNumber && !collective) ||
        !std::isalpha(static_cast<unsigned char>(num->text[0])) || !nx)
      return false;
    if (q > 0 && word(q - 1) &&
        (word(q - 1)->lemma == "lane" || word(q - 1)->lemma == "number" || word(q - 1)->lemma == "exit" ||
         word(q - 1)->lemma == "at" || word(q - 1)->lemma == "by" || word(q - 1)->lemma == "of"))
      return false;
    // "one directly behind", "two well ahead": an adverb of degree before the place.
    static const std::set<std::string> kDegree = {"directly", "right",   "just", "immediately", "close",
                                                  "closely",  "further", "far",  "well",        "slightly"};
    if (kDegree.count(nx->lemma) && word(q + 2)) nx = word(q + 2);
    const std::string& l = nx->lemma;
    const std::string& t = nx->text;
    // "three in total", "four in all": a count, not a place.
    if (l == "in" && word(q + 2) && (word(q + 2)->lemma == "total" || word(q + 2)->lemma == "all")) return false;
    return l == "be" || l == "behind" || l == "ahead" || l == "in" || l == "on" || l == "beside" || l == "alongside" ||
           l == "next" || l == "coming" || l == "parked" || l == "stopped" || l == "waiting" || l == "approaching" ||
           t == "coming" || t == "parked" || t == "stopped" || t == "waiting" || t == "approaching" ||
           t == "following" || t == "driving" || t == "travelling" || t == "traveling" ||
           // "two trailing behind", "one sitting ahead", "three idling alongside": a participle before a place.
           (t.size() > 5 && t.compare(t.size() - 3, 3, "ing") == 0 && word(q + 2) &&
            (kDegree.count(word(q + 2)->lemma) || word(q + 2)->lemma == "behind" || word(q + 2)->lemma == "ahead" ||
             word(q + 2)->lemma == "beside" || word(q + 2)->lemma == "alongside" || word(q + 2)->lemma == "next"));
  };
  const bool elided =
      (elided_noun_after(k + range) ||
       (all_count && !(word(k + 1) && (is_vehicle_noun(word(k + 1)->lemma) || word(k + 1)->lemma == "other" ||
                                       is_descriptive_adjective(word(k + 1)->lemma))))) &&
      m.adjectives.empty();
  // Quantities.
  auto quantity = [&](int n, size_t len, bool note) {
    m.count = n;
    m.count_given = true;
    m.plural = n > 1;
    if (note)
      m.modifiers.push_back([&] {
        Event e;
        e.kind = Ev::kUnsupported;
        e.word = "count";
        e.ival = n;
        e.phrase = phrase(k, k + len);
        return e;
      }());
    k += len;
  };
  // "seven others, two of which are oncoming", "five cars; three of them are vans": a part of the group named
  // last, not more vehicles.
  const Token* of_which = word(k + 2);
  if (word(k) && word(k)->kind == TokenKind::kNumber && std::isalpha(static_cast<unsigned char>(word(k)->text[0])) &&
      word(k)->number >= 2 && word(k + 1) && word(k + 1)->lemma == "of" && of_which &&
      (of_which->lemma == "which" || of_which->lemma == "whom" || of_which->lemma == "them" ||
       of_which->lemma == "those" || of_which->lemma == "these")) {
    int group = 0;
    for (size_t ci = clauses_.size(); ci > 0 && group == 0; --ci) {
      const auto& items = clauses_[ci - 1].items;
      for (size_t z = items.size(); z > 0 && group == 0; --z) {
        const Mention& x = items[z - 1].m;
        if (items[z - 1].type != ItemType::kMention || x.pron != Pron::kNone || x.share) continue;
        group = x.count_given && x.count >= 2 && !x.none && !x.total_hint ? x.count - (x.includes_ego ? 1 : 0) : -1;
      }
    }
    if (group > static_cast<int>(word(k)->number)) {
      m.count = static_cast<int>(word(k)->number);
      m.count_given = true;
      m.plural = m.count > 1;
      m.share = true;
      m.share_of = group;
      m.partitive = true;
      m.noun = "vehicle";
      return finish(k + 3);
    }
  }
  if (range) {
    quantity(static_cast<int>(word(k)->number), 1 + range, false);
  } else if (word(k) && word(k)->kind == TokenKind::kNumber && word(k)->text != "one" &&
             !(word(k + 1) && (word(k + 1)->lemma == "m" || word(k + 1)->lemma == "meter"))) {
    quantity(static_cast<int>(word(k)->number), 1, false);
    if (m.indefinite) m.indefinite = false;  // "a 3 ..." is odd; keep the number
  } else if (word(k) && word(k)->text == "one" && word(k + 1) &&
             (is_vehicle_noun(word(k + 1)->lemma) ||
              (word(k + 1)->text == "other" && word(k + 2) && is_vehicle_noun(word(k + 2)->lemma)))) {
    quantity(1, 1, false);  // "one car", "one other car"
  } else if (elided && word(k)->text == "one") {
    quantity(1, 1, false);
  } else if (word(k) && word(k)->lemma == "couple" && word(k + 1) && word(k + 1)->lemma == "of") {
    quantity(2, 2, false);
  } else if (word(k) && word(k)->lemma == "pair" && word(k + 1) && word(k + 1)->lemma == "of") {
    quantity(2, 2, false);
  } else if (word(k) && collective_count(word(k)->lemma) > 0 && word(k + 1) && word(k + 1)->lemma == "of") {
    quantity(collective_count(word(k)->lemma), 2, false);  // "a trio of vans"
  } else if (elided && collective_count(word(k)->lemma) > 0) {
    quantity(collective_count(word(k)->lemma), 1, false);  // "a trio behind it"
  } else if (word(k) && (word(k)->lemma == "few" || word(k)->lemma == "several" || word(k)->lemma == "multiple")) {
    quantity(3, 1, true);
  } else if (word(k) && (word(k)->lemma == "many" || word(k)->lemma == "numerous")) {
    quantity(5, 1, true);
  } else if (word(k) && word(k)->lemma == "lot" && word(k + 1) && word(k + 1)->lemma == "of") {
    quantity(5, 2, true);
  } else if (word(k) &&
             (word(k)->lemma == "group" || word(k)->lemma == "line" || word(k)->lemma == "queue" ||
              word(k)->lemma == "row" || word(k)->lemma == "column" || word(k)->lemma == "platoon" ||
              word(k)->lemma == "convoy" || word(k)->lemma == "stream" || word(k)->lemma == "string" ||
              word(k)->lemma == "pack" || word(k)->lemma == "fleet" || word(k)->lemma == "procession" ||
              word(k)->lemma == "caravan" || word(k)->lemma == "bunch" || word(k)->lemma == "cluster" ||
              word(k)->lemma == "tailback") &&
             word(k + 1) && word(k + 1)->lemma == "of") {
    const bool queue = word(k)->lemma != "group";
    if (word(k + 2) && word(k + 2)->kind == TokenKind::kNumber) {
      quantity(static_cast<int>(word(k + 2)->number), 3, false);  // "a queue of three cars"
    } else {
      quantity(4, 2, true);
    }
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
    // "the others stay put", "the rest": the rest of the last group.
    if (toks_[k - 1].text == "others" && m.definite && !m.count_given) {
      m.noun = "vehicle";
      m.plural = true;
      m.count = 0;
      return finish(k);
    }
  }
  if (w == "the" && k == i + 1 && word(k) && word(k)->lemma == "rest" && !m.count_given) {
    size_t e = k + 1;
    if (word(e) && word(e)->lemma == "of" && word(e + 1) &&
        (word(e + 1)->lemma == "them" || word(e + 1)->lemma == "those"))
      e += 2;
    m.other = true;
    m.noun = "vehicle";
    m.plural = true;
    m.count = 0;
    return finish(e);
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
    // "two trailing behind", "one following close behind": with the noun left out the participle is the
    // vehicles' verb, not an adjective of theirs.
    if (elided && m.count_given && k == (m.definite || m.indefinite ? start + 2 : start + 1) &&
        !(word(k + 1) && is_vehicle_noun(word(k + 1)->lemma)))
      break;
    const Token& a = *word(k);
    const std::string& l = a.lemma;
    Event e;
    bool semantic = true;
    if (l == "other" && !m.other && a.text == "other" && k > start) {  // "a single other car"
      m.other = true;
      ++k;
      continue;
    }
    if (l == "slow" && a.text != "slows" && a.text != "slowed" && a.text != "slowing") {
      e.kind = Ev::kSpeedClass;
      e.ival = static_cast<int>(SpeedClass::kSlow);
    } else if ((a.text == "faster" || a.text == "quicker" || a.text == "slower") && word(k + 1) &&
               !(word(k + 1)->lemma == "than")) {
      // "a faster car", "two slower cars": than the ego
      e.kind = a.text == "slower" ? Ev::kSlowerThan : Ev::kFasterThan;
    } else if (l == "fast" || a.text == "speeding") {
      e.kind = Ev::kSpeedClass;
      e.ival = static_cast<int>(SpeedClass::kFast);
    } else if (a.text == "parked" || a.text == "stopped" || l == "stationary" || a.text == "waiting" || l == "idle" ||
               a.text == "standing" || a.text == "broken") {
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
    } else if (a.text == "leading" || a.text == "lead" ||
               (l == "front" && word(k + 1) && is_vehicle_noun(word(k + 1)->lemma))) {
      e.kind = Ev::kRel;
      e.ival = static_cast<int>(Rel::kAhead);
    } else if (a.text == "following" || a.text == "trailing" ||
               (l == "rear" && word(k + 1) && is_vehicle_noun(word(k + 1)->lemma))) {
      e.kind = Ev::kRel;
      e.ival = static_cast<int>(Rel::kBehind);
    } else if (a.text == "merging") {
      e.kind = Ev::kInteraction;
      e.ival = static_cast<int>(Interaction::kMerge);
    } else if (a.text == "turning" && word(k + 1) && is_vehicle_noun(word(k + 1)->lemma)) {
      e.kind = Ev::kManeuver;
      e.ival = static_cast<int>(Maneuver::kTurnAny);
    } else if (is_descriptive_adjective(l) &&
               !(is_vehicle_noun(l) && !(word(k + 1) && is_vehicle_noun(word(k + 1)->lemma)))) {
      // ("a learner in front": a word of both kinds with no vehicle noun after it is the noun.)
      semantic = false;
    } else if ((l == "motorway" || l == "freeway" || l == "expressway" || l == "autobahn" || l == "highway") &&
               k > start && word(k + 1) && is_vehicle_noun(word(k + 1)->lemma)) {
      // "three motorway vehicles", "two highway patrol cars": the road's kind, before the vehicle noun (the count
      // and the noun kept).
      e.kind = Ev::kMapHighway;
      e.ival = l == "highway" ? 0 : 1;
    } else if (k > start && (m.definite || m.indefinite || m.count_given || m.other) && unknown_word(a) &&
               word(k + 1) &&
               (is_vehicle_noun(word(k + 1)->lemma) ||
                (unknown_word(*word(k + 1)) && word(k + 2) && is_vehicle_noun(word(k + 2)->lemma)))) {
      // "three military trucks", "a bright orange taxi": a word no list knows, right before the vehicle
      // noun, is a descriptive one (the count and the noun are kept; the word is still reported).
      unknown_words.push_back(k);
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
  if (elided && m.count_given && all_count && k == start + 2) {
    m.noun = "vehicle";  // "all three": no part of a group being shared out
    return finish(k);
  }
  if (elided && m.count_given && k == (m.definite || m.indefinite ? start + 2 : start + 1)) {
    m.noun = "vehicle";
    if (toks_[k - 1].kind != TokenKind::kNumber) return finish(k);  // "a trio behind": no share of a group
    if (share_left_ == 0) share_left_ = share_group_ = shared_group_count(start);
    const int part = shared_part_count(start);
    if (share_left_ >= part) {
      m.count = part;
      m.plural = part > 1;
      m.share = true;
      m.share_of = share_group_;
      share_left_ -= part;
    } else {
      share_left_ = 0;
    }
    return finish(k);
  }
  const Token* n = word(k);
  if (!n && !(m.other && m.count_given)) return 0;
  // "one car from the left and another coming from the right": "another" alone is a new vehicle.
  if (w == "another" && m.adjectives.empty() && m.modifiers.empty() &&
      !(n && (is_vehicle_noun(n->lemma) || is_non_vehicle_noun(n->lemma) || n->text == "one" ||
              n->kind == TokenKind::kNumber))) {
    m.noun = "vehicle";
    return finish(k);
  }
  // "a bus stop", "the bus lane": a place.
  if (n && n->text == "bus" && word(k + 1) &&
      (word(k + 1)->text == "stop" || word(k + 1)->text == "lane" || word(k + 1)->text == "shelter")) {
    return 0;
  }
  std::string noun;
  if (m.other && m.count_given && (!n || !is_vehicle_noun(n->lemma))) {
    // "the ego and six others": vehicles.
    m.noun = "vehicle";
    m.plural = m.count > 1;
    // "three others besides us", "five others apart from me": the ego not among them, as after a noun.
    size_t p = k;
    if (word(p) && (word(p)->text == "besides" || word(p)->text == "except" || word(p)->text == "excluding"))
      ++p;
    else if (word(p) && (word(p)->text == "apart" || word(p)->text == "other") && word(p + 1) &&
             (word(p + 1)->lemma == "from" || word(p + 1)->lemma == "than"))
      p += 2;
    if (p > k)
      if (const size_t n2 = ego_phrase_length(p, true)) k = p + n2;
    return finish(k);
  }
  if (n && !is_vehicle_noun(n->lemma) && m.count_given && k >= start + 2 && toks_[k - 1].lemma == "of" &&
      (n->lemma == "traffic" || n->lemma == "vehicle")) {
    noun = "vehicle";  // "a column of traffic"
  } else if (is_vehicle_noun(n->lemma)) {
    noun = n->lemma;
    if (noun == "agent" || noun == "actor" || noun == "participant") noun = "vehicle";
    // Test-protocol names: "the target (vehicle)", "the POV" (principal other vehicle), "the GVT"; not
    // "the target speed", "the target lane".
    if (noun == "target" || noun == "pov" || noun == "gvt") {
      const Token* after = word(k + 1);
      if (after && (after->lemma == "speed" || after->lemma == "lane" || after->lemma == "gap" ||
                    after->lemma == "distance" || after->lemma == "velocity" || after->lemma == "position" ||
                    after->lemma == "point" || after->lemma == "headway" || after->lemma == "time"))
        return 0;
      noun = "vehicle";
    }
    // "the leader", "a follower", "a tailgater": a vehicle, and where it is (ahead, behind).
    if (noun == "leader" || noun == "follower" || noun == "tailgater") {
      Event e;
      e.kind = Ev::kRel;
      e.ival = static_cast<int>(noun == "leader" ? Rel::kAhead : Rel::kBehind);
      e.phrase = n->text;
      m.modifiers.push_back(e);
      noun = "vehicle";
    }
    // "an impatient driver behind us": the driver's vehicle; "the driver of the van", "its driver": not a
    // vehicle of its own.
    if (noun == "driver" || noun == "motorist" || noun == "idiot" || noun == "maniac" || noun == "lunatic" ||
        noun == "moron" || noun == "nutter" || noun == "speeder" || noun == "hothead" || noun == "roadhog") {
      if ((word(k + 1) && word(k + 1)->lemma == "of") ||
          (k > 0 && (toks_[k - 1].lemma == "'s" || toks_[k - 1].lemma == "its" || toks_[k - 1].lemma == "their" ||
                     toks_[k - 1].lemma == "his" || toks_[k - 1].lemma == "her")))
        return 0;
      noun = "vehicle";
    }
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
  // A singular noun with no determiner is a name, as terse notes and spec lines write them ("SV follows
  // POV; POV brakes", "Lead car brakes. Ego stops."): the vehicle of that name if there is one.
  if (no_determiner && !m.plural && !m.count_given && !m.other && !m.indefinite && noun != "one")
    m.definite = m.bare_name = true;
  ++k;
  // "vehicle 2", "car number 3".
  if (word(k) && word(k)->lemma == "number" && word(k + 1) && word(k + 1)->kind == TokenKind::kNumber) ++k;
  if (word(k) && word(k)->kind == TokenKind::kNumber && !word(k)->number_word && !m.count_given &&
      !(word(k + 1) &&
        (word(k + 1)->lemma == "m" || word(k + 1)->lemma == "meter" || word(k + 1)->lemma == "foot" ||
         word(k + 1)->lemma == "mps" || word(k + 1)->lemma == "kmh" || word(k + 1)->lemma == "mph" ||
         word(k + 1)->lemma == "kph" || word(k + 1)->lemma == "km" || word(k + 1)->lemma == "kilometer" ||
         word(k + 1)->lemma == "mile" || word(k + 1)->lemma == "yard"))) {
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
      (word(k + 1)->lemma == "total" || (word(k + 1)->lemma == "the" && word(k + 2) &&
                                         (word(k + 2)->lemma == "scene" || word(k + 2)->lemma == "scenario")))) {
    const size_t e = word(k + 1)->lemma == "total" ? k + 2 : k + 3;
    m.total_hint = true;
    k = e;
  } else if (word(k) && (word(k)->lemma == "total" || word(k)->lemma == "altogether")) {
    m.total_hint = true;
    ++k;
  } else if (m.count_given && m.count >= 2 && (m.noun == "vehicle" || m.noun == "car") && start == i &&
             clauses_.back().items.empty() && word(k) && word(k)->lemma == "be" && word(k + 1) &&
             (word(k + 1)->text == "present" || word(k + 1)->text == "involved")) {
    // "two vehicles are present (, the ego and a truck)": the scene's count.
    m.total_hint = true;
    k += 2;
  }
  // "four cars, including ours", "six cars, ours among them", "five vehicles, ours at the back":
  // the ego is one of the count.
  if (m.count_given && m.count >= 2) {
    size_t p = k;
    if (p < toks_.size() && toks_[p].kind == TokenKind::kPunct && toks_[p].text == ",") ++p;
    // "three vehicles on the road counting mine", "four cars in the scene, including us": the place of the
    // whole scene before the ego's part in the count.
    if (word(p) && (word(p)->lemma == "on" || word(p)->lemma == "in") && word(p + 1) && word(p + 1)->lemma == "the" &&
        word(p + 2) &&
        (word(p + 2)->lemma == "road" || word(p + 2)->lemma == "scene" || word(p + 2)->lemma == "scenario" ||
         word(p + 2)->lemma == "street" || word(p + 2)->lemma == "picture")) {
      size_t q = p + 3;
      if (q < toks_.size() && toks_[q].text == ",") ++q;
      if (word(q) && (word(q)->text == "including" || word(q)->text == "counting" || word(q)->text == "incl") &&
          ego_phrase_length(q + 1, true))
        p = q;
    }
    auto ego_len = [&](size_t q) -> size_t { return ego_phrase_length(q, true); };
    const Token* a = word(p);
    size_t end = 0;
    // "two cars besides ours", "three trucks apart from us": others, the ego not among them.
    if (a && (a->text == "besides" || a->text == "except" || a->text == "excluding" || a->text == "plus") &&
        ego_len(p + 1)) {
      const size_t e2 = p + 1 + ego_len(p + 1);
      for (size_t z = k; z < e2; ++z) toks_[z].used = true;
      k = e2;
      a = nullptr;
      m.other = true;  // like "two other cars": a scene count of them is the ego plus them
    } else if (a && a->lemma == "in" && word(p + 1) && word(p + 1)->text == "addition" && word(p + 2) &&
               word(p + 2)->lemma == "to" && ego_len(p + 3)) {
      // "four vehicles in addition to the ego": the same.
      const size_t e2 = p + 3 + ego_len(p + 3);
      for (size_t z = k; z < e2; ++z) toks_[z].used = true;
      k = e2;
      a = nullptr;
      m.other = true;
    } else if (a && (a->text == "apart" || a->text == "other") && word(p + 1) &&
               (word(p + 1)->lemma == "from" || word(p + 1)->lemma == "than") && ego_len(p + 2)) {
      const size_t e2 = p + 2 + ego_len(p + 2);
      for (size_t z = k; z < e2; ++z) toks_[z].used = true;
      k = e2;
      a = nullptr;
      m.other = true;
    }
    if (a && (a->text == "including" || a->text == "counting" || a->text == "incl" || a->lemma == "with")) {
      if (const size_t n2 = ego_len(p + 1)) {
        end = p + 1 + n2;
        // "with us among them"
        if (a->lemma == "with" && !(word(end) && word(end)->text == "among")) end = 0;
        if (end && word(end) && word(end)->text == "among" && word(end + 1) && word(end + 1)->lemma == "them") end += 2;
      }
    } else if (const size_t n2 = ego_len(p)) {
      const size_t q = p + n2;
      const Token* b = word(q);
      if (b && b->text == "among" && word(q + 1) && word(q + 1)->lemma == "them") {
        end = q + 2;
      } else if (b && b->text == "included") {
        end = q + 1;
      } else if (b && b->text == "being" && word(q + 1) && word(q + 1)->text == "one" && word(q + 2) &&
                 word(q + 2)->lemma == "of" && word(q + 3) && word(q + 3)->lemma == "them") {
        end = q + 4;
      } else if (b && (b->lemma == "at" || b->lemma == "in") && word(q + 1) && word(q + 1)->lemma == "the" &&
                 word(q + 2) &&
                 (word(q + 2)->lemma == "back" || word(q + 2)->lemma == "rear" || word(q + 2)->lemma == "end" ||
                  word(q + 2)->lemma == "front" || word(q + 2)->lemma == "head")) {
        end = q + 3;
        m.ego_in_group = word(q + 2)->lemma == "front" || word(q + 2)->lemma == "head" ? -1 : +1;
      }
    }
    if (end) {
      m.includes_ego = true;
      for (size_t z = k; z < end; ++z) toks_[z].used = true;
      k = end;
    }
  }
  // "One of them is a bus", "the car ahead is a taxi": a vehicle right after "is" names the subject.
  m.predicate = m.indefinite && !m.plural && !m.other && start > 0 && toks_[start - 1].lemma == "be" &&
                (toks_[start - 1].text == "is" || toks_[start - 1].text == "was") &&
                !(start > 1 && toks_[start - 2].lemma == "there");
  return finish(k);
}

size_t Scanner::ego_phrase_length(size_t q, bool pronouns) const {
  auto word = [&](size_t k) -> const Token* { return k < toks_.size() && !toks_[k].used ? &toks_[k] : nullptr; };
  const Token* a = word(q);
  if (!a) return 0;
  const std::string& l = a->lemma;
  if (pronouns && (l == "ours" || l == "us" || l == "me" || l == "mine" || l == "we")) return 1;
  auto lemma_at = [&](size_t z) -> const std::string& {
    static const std::string none;
    return word(z) ? word(z)->lemma : none;
  };
  auto car_or_vehicle = [&](size_t z) { return lemma_at(z) == "car" || lemma_at(z) == "vehicle"; };
  // An acronym of the ego ("AV", "SUT", "VUT", ...: is_ego_acronym), optionally "car" or "vehicle".
  size_t k = q;
  const bool det = l == "the" || l == "our" || l == "my";
  if (det) ++k;
  if (is_ego_acronym(lemma_at(k))) return k + 1 + (car_or_vehicle(k + 1) ? 1 : 0) - q;
  if (!det) return 0;
  // "the vehicle under test", "our car under test".
  if (car_or_vehicle(k) && lemma_at(k + 1) == "under" && lemma_at(k + 2) == "test") return k + 3 - q;
  // Words that make a vehicle the ego: "the automated test vehicle", "our own car", "the self-driving
  // car", "the host vehicle". After "our" / "my" any vehicle noun, with colours and such between,
  // is the ego ("my blue hatchback", "our truck").
  size_t z = k;
  bool marked = false;
  for (;; ++z) {
    const std::string& w = lemma_at(z);
    if (w == "autonomous" || w == "automated" || w == "driverless" || w == "host" || w == "subject" || w == "test" ||
        w == "instrumented" || w == "robotic" || w == "own") {
      marked = true;
    } else if (w == "self" && (lemma_at(z + 1) == "drive" || (word(z + 1) && word(z + 1)->text == "driving"))) {
      marked = true;
      ++z;
    } else if (!is_descriptive_adjective(w)) {
      break;
    }
  }
  if (marked && z > k && car_or_vehicle(z)) return z + 1 - q;
  // "the host truck", "the test lorry": a word that makes a vehicle the ego, before any vehicle noun.
  if (marked && z > k && word(z) && is_vehicle_noun(word(z)->lemma) && !word(z)->plural && word(z)->lemma != "driver" &&
      word(z)->lemma != "target")
    return z + 1 - q;
  if (l != "the" && word(z) && is_vehicle_noun(word(z)->lemma) && !word(z)->plural && word(z)->lemma != "driver" &&
      word(z)->lemma != "leader" && word(z)->lemma != "follower" && word(z)->lemma != "tailgater" &&
      word(z)->lemma != "target")
    return z + 1 - q;
  // "the host waits": the host vehicle.
  if (l == "the" && lemma_at(k) == "host" && z == k + 1) return 2;
  return 0;
}

size_t Scanner::ego_among_group(size_t i) {
  auto& items = clauses_.back().items;
  if (items.empty() || items.back().type != ItemType::kMention || items.back().m.pron != Pron::kEgo ||
      items.back().m.plural)
    return 0;
  // "four of them, plus us at the back", "and the ego at the front": the ego at that end of the last group.
  {
    Mention& ego = items.back().m;
    const size_t start = i - std::count(ego.phrase.begin(), ego.phrase.end(), ' ') - 1;
    const bool plus = start > 0 && !toks_[start - 1].used && toks_[start - 1].text == "plus";
    if (plus && i + 2 < toks_.size() && !toks_[i].used && (toks_[i].lemma == "at" || toks_[i].lemma == "in") &&
        toks_[i + 1].lemma == "the") {
      const std::string& end = toks_[i + 2].lemma;
      const int side = end == "back" || end == "rear" || end == "end" || end == "tail" ? +1
                       : end == "front" || end == "head"                               ? -1
                                                                                       : 0;
      if (side != 0) {
        ego.joins_group = side;
        for (size_t z = start - 1; z < start; ++z) toks_[z].used = true;
        for (size_t z = i; z < i + 3; ++z) toks_[z].used = true;
        return 3;
      }
    }
  }
  auto lemma = [&](size_t k) {
    if (k >= toks_.size() || toks_[k].used) return std::string();
    return toks_[k].kind == TokenKind::kNumber ? toks_[k].text : toks_[k].lemma;  // "one" is a number
  };
  size_t n = 0;
  int ego_end = 0;  // "(a column of six cars ...), with our car at the (very) back": the ego at that end of the group
  {
    const Mention& ego = items.back().m;
    const size_t start = i - std::count(ego.phrase.begin(), ego.phrase.end(), ' ') - 1;
    if (start > 0 && toks_[start - 1].lemma == "with" && (lemma(i) == "at" || lemma(i) == "in") &&
        lemma(i + 1) == "the") {
      size_t z = i + 2;
      if (lemma(z) == "very" || lemma(z) == "far") ++z;
      const std::string end = lemma(z);
      ego_end = end == "back" || end == "rear" || end == "end" || end == "tail" ? +1
                : end == "front" || end == "head"                               ? -1
                                                                                : 0;
      if (ego_end != 0) n = z + 1 - i;
    }
  }
  // "(a platoon of three trucks), the host truck being the last one", "..., the ego is the first car": the ego at
  // that end of the group.
  if (n == 0 && (lemma(i) == "be" || lemma(i) == "being") && lemma(i + 1) == "the") {
    const std::string end = lemma(i + 2);
    const int e = end == "last" || end == "rearmost"                      ? +1
                  : end == "first" || end == "lead" || end == "frontmost" ? -1
                                                                          : 0;
    const std::string noun = lemma(i + 3);
    if (e != 0 && (noun == "one" || is_vehicle_noun(noun)) && !(lemma(i + 4) == "in" || lemma(i + 4) == "of")) {
      ego_end = e;
      n = 4;
    }
  }
  if (n != 0) {
  } else if ((lemma(i) == "among" || lemma(i) == "amongst") && (lemma(i + 1) == "them" || lemma(i + 1) == "those")) {
    n = 2;
  } else if (i < toks_.size() && !toks_[i].used && toks_[i].text == "included") {
    n = 1;
  } else if ((lemma(i) == "count" || lemma(i) == "counts") && lemma(i + 1) == "as" && lemma(i + 2) == "one") {
    n = 3;  // "seven cars (ours counts as one)"
  } else if (lemma(i) == "one" && lemma(i + 1) == "of" && lemma(i + 2) == "them") {
    n = 3;
  } else if ((lemma(i) == "be" || lemma(i) == "being") && lemma(i + 1) == "one" && lemma(i + 2) == "of" &&
             lemma(i + 3) == "them") {
    n = 4;
  }
  if (n == 0) return 0;
  Mention* group = nullptr;
  for (size_t ci = clauses_.size(); ci > sentence_clause_ && !group; --ci) {
    auto& its = clauses_[ci - 1].items;
    for (size_t k = its.size(); k > 0 && !group; --k) {
      Mention& m = its[k - 1].m;
      if (its[k - 1].type == ItemType::kMention && m.pron == Pron::kNone && m.count_given && m.count >= 2 &&
          !m.includes_ego && !m.share)
        group = &m;
    }
  }
  if (!group) return 0;
  // "the queue of four cars in front of us moves off, us included": a group placed by the ego is not the ego's;
  // the ego then joins it at that end (behind a group ahead of it), doing what it does.
  for (size_t ci = sentence_clause_; ci < clauses_.size() && ego_end == 0; ++ci) {
    const auto& its = clauses_[ci].items;
    for (size_t k = 0; k + 2 < its.size(); ++k) {
      if (its[k].type != ItemType::kMention || &its[k].m != group) continue;
      const Item& r = its[k + 1];
      const Item& o = its[k + 2];
      if (r.type == ItemType::kEvent && r.e.kind == Ev::kRel && r.e.wants_object && o.type == ItemType::kMention &&
          o.m.pron == Pron::kEgo &&
          (r.e.ival == static_cast<int>(Rel::kAhead) || r.e.ival == static_cast<int>(Rel::kBehind))) {
        items.back().m.joins_group = r.e.ival == static_cast<int>(Rel::kAhead) ? +1 : -1;
        for (size_t z = i; z < i + n; ++z) toks_[z].used = true;
        return n;
      }
    }
  }
  group->includes_ego = true;
  if (ego_end != 0) {
    group->ego_in_group = ego_end;
    const Mention& ego = items.back().m;
    const size_t with = i - std::count(ego.phrase.begin(), ego.phrase.end(), ' ') - 2;
    if (toks_[with].lemma == "with") toks_[with].used = true;  // "with"
  }
  items.pop_back();
  for (size_t z = i; z < i + n; ++z) toks_[z].used = true;
  return n;
}

int Scanner::shared_group_count(size_t q) const {
  if (q == 0 || toks_[q - 1].kind != TokenKind::kPunct || (toks_[q - 1].text != "," && toks_[q - 1].text != ":"))
    return 0;
  // The last plural mention with a count in this sentence.
  int group = 0;
  for (size_t ci = clauses_.size(); ci > sentence_clause_ && group == 0; --ci) {
    const auto& items = clauses_[ci - 1].items;
    for (size_t k = items.size(); k > 0; --k) {
      const Item& it = items[k - 1];
      if (it.type != ItemType::kMention) continue;
      if (it.m.share || it.m.pron != Pron::kNone) continue;
      if (it.m.count_given && it.m.count >= 2 && !it.m.none) group = it.m.count;
      break;
    }
  }
  if (group == 0) return 0;
  // The number words that start the parts, to the end of the sentence.
  static const std::set<std::string> kNotVehicles = {"m",      "meter", "metre", "foot",   "yard",     "lane",
                                                     "km",     "mph",   "kph",   "second", "s",        "time",
                                                     "minute", "way",   "lanes", "mile",   "kilometer"};
  int sum = 0;
  for (size_t z = q; z < toks_.size(); ++z) {
    const Token& t = toks_[z];
    if (t.kind == TokenKind::kPunct && t.text != "," && t.text != ":") break;
    if (t.kind != TokenKind::kNumber || !std::isalpha(static_cast<unsigned char>(t.text[0]))) continue;
    const bool starts = z == q || toks_[z - 1].lemma == "and" || toks_[z - 1].text == "," ||
                        toks_[z - 1].lemma == "with" || toks_[z - 1].lemma == "while";
    if (!starts) continue;
    if (z + 1 < toks_.size() && kNotVehicles.count(toks_[z + 1].lemma)) continue;
    sum += shared_part_count(z);
  }
  return sum == group ? group : 0;
}

bool is_neighbour_word(const std::string& w) {
  return w == "neighbouring" || w == "neighboring" || w == "adjacent" || w == "next" || w == "neighbour" ||
         w == "neighbor" || w == "side" || w == "flanking";
}

int Scanner::shared_part_count(size_t q) const {
  int n = static_cast<int>(toks_[q].number);
  // "one on each side": one per side.
  for (size_t z = q + 1; z + 1 < toks_.size() && z < q + 6; ++z) {
    if (toks_[z].kind == TokenKind::kPunct || toks_[z].lemma == "and") break;
    if ((toks_[z].lemma == "each" || toks_[z].lemma == "either" || toks_[z].lemma == "both") &&
        (toks_[z + 1].lemma == "side" || toks_[z + 1].text == "sides"))
      return 2 * n;
    // "one in each neighbouring lane", "one in either adjacent lane": one per lane beside.
    if ((toks_[z].lemma == "each" || toks_[z].lemma == "either" || toks_[z].lemma == "both") && z + 2 < toks_.size() &&
        is_neighbour_word(toks_[z + 1].lemma) && toks_[z + 2].lemma == "lane")
      return 2 * n;
  }
  return n;
}

size_t Scanner::rule(size_t i) {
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
  const size_t before = clauses_.back().items.size();
  best->fn(*this, m);
  auto& items = clauses_.back().items;
  for (size_t k = before; k < items.size() && i == mention_end_ && i > 0; ++k)
    if (items[k].type == ItemType::kEvent) items[k].e.after_noun = true;
  return extra_end - i;
}

}  // namespace itraj::text::detail
