#include "lexicon.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <iterator>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <utility>

namespace itraj::text::detail {

namespace {

// ---- Lemmas ---------------------------------------------------------------------------------

// Families of vehicle names, beyond the words every text uses (is_vehicle_noun): heavy and working
// vehicles, buses and trams, cars by body or service, two- and three-wheelers ("an 18-wheeler", "a fire
// engine" = firetruck, "a tram", "a police cruiser"). Their plurals are lemma forms (Lemmas).
const char* const kVehicleFamilies[] = {
    "wheeler",      "semitruck", "juggernaut", "hauler",    "dumptruck",  "towtruck",    "wrecker",   "gritter",
    "snowplow",     "sweeper",   "forklift",   "excavator", "roadroller", "tram",        "streetcar", "trolleybus",
    "doubledecker", "shuttle",   "hatch",      "crossover", "mpv",        "ute",         "robotaxi",  "rideshare",
    "cabriolet",    "motorcar",  "minicab",    "cruiser",   "superbike",  "dirtbike",    "trike",     "quad",
    "atv",          "hearse",    "humvee",     "harvester", "camper",     "campervan",   "motorhome", "caravan",
    "digger",       "bulldozer", "tipper",     "dumper",    "mixer",      "transporter", "roadster",  "racer",
    "runabout",     "supermini", "hotrod",     "sportscar"};

struct Lemmas {
  std::unordered_map<std::string, std::string> form_to_lemma;
  std::unordered_set<std::string> plural_forms;

  void verb(const std::string& base, std::initializer_list<const char*> irregular = {}, bool double_final = false) {
    auto add = [&](const std::string& f) { form_to_lemma.emplace(f, base); };
    add(base);
    const char last = base.back();
    const bool sibilant = last == 's' || last == 'x' || last == 'z' ||
                          (base.size() > 1 && (base.compare(base.size() - 2, 2, "ch") == 0 ||
                                               base.compare(base.size() - 2, 2, "sh") == 0));
    add(sibilant || last == 'o' ? base + "es" : base + "s");
    std::string stem = base;
    if (last == 'e') stem.pop_back();
    if (double_final) stem += last;
    add(stem + "ed");
    add(stem + "ing");
    if (last == 'e') add(base + "d");
    for (const char* f : irregular) add(f);
  }
  void noun(const std::string& base, const char* plural = nullptr) {
    form_to_lemma.emplace(base, base);
    std::string p;
    if (plural) {
      p = plural;
    } else {
      const char last = base.back();
      p = (last == 's' || last == 'x' || last == 'h') ? base + "es" : base + "s";
    }
    form_to_lemma.emplace(p, base);
    plural_forms.insert(p);
  }

  Lemmas() {
    // Verbs (regular forms generated; irregular ones listed).
    verb("overtake", {"overtook", "overtaken"});
    verb("pass");
    verb("follow");
    verb("merge");
    verb("cut", {"cutting"});
    verb("yield");
    verb("wait");
    verb("stop", {}, true);
    verb("brake");
    verb("slow");
    verb("speed", {"sped"});
    verb("accelerate");
    verb("decelerate");
    verb("turn");
    verb("change");
    verb("move");
    verb("shift");
    verb("switch");
    verb("swerve");
    verb("veer");
    verb("drift");
    verb("drive", {"drove", "driven"});
    verb("travel", {"travelled", "travelling"});
    verb("go", {"went", "gone", "goes"});
    verb("keep", {"kept"});
    verb("continue");
    verb("proceed");
    verb("cross");
    verb("approach");
    verb("enter");
    verb("exit");
    verb("come", {"came"});
    verb("crash");
    verb("collide");
    verb("hit", {"hitting"});
    verb("bump", {}, false);
    verb("smash");
    verb("tailgate");
    verb("trail");
    verb("park");
    verb("remain");
    verb("stay");
    verb("maintain");
    verb("cruise");
    verb("run", {"ran", "running"});
    verb("let", {"letting"});
    verb("allow");
    verb("give", {"gave", "given"});
    verb("make", {"made"});
    verb("take", {"took", "taken"});
    verb("pull");
    verb("reduce");
    verb("increase");
    verb("pick");
    verb("gain");
    verb("begin", {"began", "begun", "beginning"});
    verb("start");
    verb("head");
    verb("queue");
    verb("creep", {"crept"});
    verb("crawl");
    verb("stand", {"stood"});
    verb("idle");
    verb("return");
    verb("hold", {"held"});
    verb("squeeze");
    verb("slam", {}, true);
    verb("have", {"has", "had", "having"});
    verb("be", {"is", "are", "was", "were", "been", "being", "am", "'s"});
    verb("do", {"does", "did", "done"});
    verb("get", {"got", "gotten", "getting"});
    verb("ride", {"rode", "ridden"});
    verb("want");
    verb("try", {"tries", "tried"});
    verb("need");
    verb("decide");
    verb("attempt");
    verb("complete");
    verb("perform");
    verb("execute");
    verb("signal", {"signalled", "signalling"});
    verb("prompt");
    verb("adjust");
    verb("react");
    verb("remain");
    verb("reach");
    verb("resume");
    verb("avoid");
    verb("honk");
    verb("weave");
    verb("block");
    verb("reverse");
    verb("appear");
    verb("occupy", {"occupies", "occupied"});
    verb("sit", {"sat", "sitting"});
    verb("see", {"saw", "seen"});
    verb("lead", {"led"});
    verb("hurry", {"hurries", "hurried"});
    verb("rush");
    verb("pull");
    verb("end");
    verb("close");
    verb("catch", {"caught", "catches", "catching"});
    verb("zoom");
    verb("halt");
    verb("race");
    verb("whizz", {"whizzes", "whizzed", "whizzing"});
    verb("fly", {"flies", "flew", "flown", "flying"});
    verb("shoot", {"shot"});
    verb("filter");
    verb("coast");
    verb("glide");
    verb("ease");
    verb("join");
    verb("flank");
    verb("match");
    verb("dawdle");
    verb("stick");
    verb("indicate");
    verb("swing", {"swung"});
    verb("duck");
    verb("nip", {}, true);
    verb("tail");
    verb("carry", {"carries", "carried"});
    verb("dart");
    // Verbs of a sideways move or a fast pass (found missing by blind set 5).
    verb("slide", {"slid"});
    verb("nudge");
    verb("edge");
    verb("slot", {}, true);
    verb("rocket");
    verb("barrel", {}, true);
    verb("hurtle");
    verb("streak");
    verb("zip", {}, true);
    verb("face");
    verb("point");
    verb("dive", {"dove"});
    verb("barge");
    verb("lurch");
    verb("jump");
    verb("slip", {}, true);
    verb("surround");
    verb("force");
    verb("box");
    // Other verbs with irregular forms, so that "struck", "broke" or "drew" are read as what they are and
    // not "corrected" into another word ("struck" -> "stuck"). Forms that are also common words of
    // traffic text ("left", "lay", "ground", "bound") are left out.
    verb("strike", {"struck", "stricken"});
    verb("break", {"broke", "broken"});
    verb("draw", {"drew", "drawn"});
    verb("fall", {"fell", "fallen"});
    verb("blow", {"blew", "blown"});
    verb("throw", {"threw", "thrown"});
    verb("freeze", {"froze", "frozen"});
    verb("spin", {"spun", "spinning"});
    verb("sweep", {"swept"});
    verb("lose", {"lost"});
    verb("shed", {"shedding"});
    verb("bleed", {"bled"});
    verb("scrub", {}, true);
    verb("freewheel");
    verb("meet", {"met", "meeting"});
    verb("leave", {"leaving"});
    verb("bring", {"brought"});
    verb("build", {"built"});
    verb("choose", {"chose", "chosen"});
    verb("feel", {"felt"});
    verb("find", {"found"});
    verb("forget", {"forgot", "forgotten", "forgetting"});
    verb("grow", {"grew", "grown"});
    verb("hear", {"heard"});
    verb("hide", {"hid", "hidden"});
    verb("know", {"knew", "known"});
    verb("lend", {"lent"});
    verb("light", {"lit"});
    verb("mean", {"meant"});
    verb("pay", {"paid"});
    verb("put", {"putting"});
    verb("rise", {"rose", "risen"});
    verb("say", {"said"});
    verb("sell", {"sold"});
    verb("send", {"sent"});
    verb("set", {"setting"});
    verb("shake", {"shook", "shaken"});
    verb("show", {"shown"});
    verb("shut", {"shutting"});
    verb("sink", {"sank", "sunk"});
    verb("spend", {"spent"});
    verb("spring", {"sprang", "sprung"});
    verb("steal", {"stole", "stolen"});
    verb("stride", {"strode"});
    verb("swear", {"swore", "sworn"});
    verb("teach", {"taught"});
    verb("tear", {"tore", "torn"});
    verb("tell", {"told"});
    verb("think", {"thought"});
    verb("understand", {"understood"});
    verb("wake", {"woke", "woken"});
    verb("wear", {"wore", "worn"});
    verb("win", {"won", "winning"});
    verb("withdraw", {"withdrew", "withdrawn"});
    verb("write", {"wrote", "written"});
    verb("become", {"became"});
    verb("stall");
    verb("fail");
    verb("wander");
    verb("overrun", {"overran", "overrunning"});
    verb("mistake", {"mistook", "mistaken"});
    // Nouns.
    for (const char* n : {"bmw", "audi", "tesla", "volvo", "porsche", "ferrari", "toyota", "honda", "nissan", "lexus",
                          "fiat", "renault", "peugeot", "skoda", "hyundai", "subaru", "mazda", "chevy", "prius"})
      noun(n);
    for (const char* n :
         {"car",     "vehicle",   "truck",     "van",        "suv",          "sedan",       "motorcycle", "motorbike",
          "taxi",    "cab",       "ambulance", "firetruck",  "pickup",       "jeep",        "coupe",      "hatchback",
          "minivan", "trailer",   "tractor",   "semi",       "lane",         "meter",       "metre",      "yard",
          "second",  "mile",      "kilometer", "kilometre",  "intersection", "junction",    "road",       "street",
          "highway", "freeway",   "motorway",  "expressway", "pedestrian",   "cyclist",     "bicycle",    "bike",
          "scooter", "direction", "side",      "crossroad",  "roundabout",   "avenue",      "other",      "one",
          "agent",   "actor",     "light",     "signal",     "limo",         "limousine",   "wagon",      "convertible",
          "hour",    "meter",     "km",        "rider",      "motorcyclist", "bicyclist",   "truck",      "way",
          "arm",     "ego",       "friend",    "neighbor",   "neighbour",    "participant", "automobile", "auto",
          "rig",     "sportscar", "minibus",   "tanker",     "saloon",       "coach",       "hgv",        "lorry",
          "moped",   "target",    "leader",    "follower",   "tailgater",    "claimant"}) {
      noun(n);
    }
    for (const char* n : kVehicleFamilies) noun(n);  // their plurals ("trams", "MPVs")
    noun("bus", "buses");
    noun("lorry", "lorries");
    noun("person", "people");
    noun("foot", "feet");
    noun("crossing", "crossings");
    noun("box", "boxes");
    noun("child", "children");
    noun("pedestrian");
    // Adverb / adjective forms that name the same idea.
    form_to_lemma["slowly"] = "slow";
    // "a leftward lane change", "swerves rightwards": the side.
    form_to_lemma["leftward"] = form_to_lemma["leftwards"] = "left";
    form_to_lemma["rightward"] = form_to_lemma["rightwards"] = "right";
    form_to_lemma["quickly"] = "quick";
    form_to_lemma["metres"] = "meter";
    form_to_lemma["metre"] = "meter";
    form_to_lemma["kilometres"] = "kilometer";
    form_to_lemma["kilometre"] = "kilometer";
    form_to_lemma["towards"] = "toward";
    form_to_lemma["centre"] = "center";
    form_to_lemma["neighbouring"] = "neighboring";
    form_to_lemma["grey"] = "gray";
    form_to_lemma["crossroads"] = "crossroad";
    form_to_lemma["traveling"] = "travel";
    form_to_lemma["traveled"] = "travel";
    form_to_lemma["leaves"] = "leave";
    form_to_lemma["leaving"] = "leave";
    form_to_lemma["behind"] = "behind";  // not "behind" + s
    // British / American spellings and synonyms with the same meaning.
    for (const char* f : {"manoeuvre", "manoeuvres", "manoeuvred", "manoeuvring", "maneuver", "maneuvers", "maneuvered",
                          "maneuvering", "maneuvre"}) {
      form_to_lemma[f] = "move";
    }
    form_to_lemma["kerb"] = "curb";
    form_to_lemma["kerbs"] = "curb";
    form_to_lemma["colour"] = "color";
    form_to_lemma["tyres"] = "tire";
    form_to_lemma["tyre"] = "tire";
    form_to_lemma["signalised"] = "signalized";
    form_to_lemma["lorries"] = "lorry";
    form_to_lemma["stoplight"] = "stoplight";
    form_to_lemma["stoplights"] = "stoplight";
    form_to_lemma["others"] = "other";
  }
};

const Lemmas& lemmas() {
  static const Lemmas l;
  return l;
}

// ---- Number words -----------------------------------------------------------------------------

int number_word(const std::string& w) {
  static const std::unordered_map<std::string, int> k = {
      {"zero", 0},      {"one", 1},       {"two", 2},       {"three", 3},    {"four", 4},      {"five", 5},
      {"six", 6},       {"seven", 7},     {"eight", 8},     {"nine", 9},     {"ten", 10},      {"eleven", 11},
      {"twelve", 12},   {"thirteen", 13}, {"fourteen", 14}, {"fifteen", 15}, {"sixteen", 16},  {"seventeen", 17},
      {"eighteen", 18}, {"nineteen", 19}, {"twenty", 20},   {"thirty", 30},  {"forty", 40},    {"fifty", 50},
      {"sixty", 60},    {"seventy", 70},  {"eighty", 80},   {"ninety", 90},  {"hundred", 100}, {"dozen", 12}};
  auto it = k.find(w);
  return it == k.end() ? -1 : it->second;
}

int ordinal_word(const std::string& w) {
  static const std::unordered_map<std::string, int> k = {
      {"first", 1},  {"second", 2}, {"third", 3},  {"fourth", 4}, {"fifth", 5}, {"sixth", 6}, {"seventh", 7},
      {"eighth", 8}, {"ninth", 9},  {"tenth", 10}, {"1st", 1},    {"2nd", 2},   {"3rd", 3},   {"4th", 4},
      {"5th", 5},    {"6th", 6},    {"7th", 7},    {"8th", 8},    {"9th", 9},   {"10th", 10}};
  auto it = k.find(w);
  return it == k.end() ? 0 : it->second;
}

bool is_word_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '\''; }

// "Vehicle A", "car B" (as accident reports name them): the upper-case letter A-H right after a
// vehicle noun becomes a number, as in "vehicle 1", "car 2". Vehicle 1 is the ego, so A is 1 unless
// the text names the ego otherwise ("the ego", "we", "our car", ...); then A is 2, B 3, ...
std::string number_letter_labels(const std::string& in) {
  static const char* const kNouns[] = {"vehicle", "car", "truck", "van", "bus", "lorry", "motorcycle", "taxi"};
  auto lower = [](const std::string& w) {
    std::string r;
    for (char c : w) r += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return r;
  };
  // The words of the text, lower case, with where each ends.
  std::vector<std::pair<std::string, size_t>> words;
  for (size_t i = 0; i < in.size();) {
    if (!std::isalpha(static_cast<unsigned char>(in[i]))) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j < in.size() && std::isalpha(static_cast<unsigned char>(in[j]))) ++j;
    words.emplace_back(lower(in.substr(i, j - i)), j);
    i = j;
  }
  std::vector<size_t> letters;  // positions in `in` of the label letters
  bool ego_named = false;
  for (size_t k = 0; k < words.size(); ++k) {
    const std::string& w = words[k].first;
    if (is_ego_acronym(w) || w == "we" || w == "us" || w == "our" || w == "ours" || w == "my" || w == "me" ||
        (w == "i" && in[words[k].second - 1] == 'I') || w == "host" || w == "subject" || w == "automated" ||
        w == "autonomous" || (w == "under" && k + 1 < words.size() && words[k + 1].first == "test")) {
      ego_named = true;
    }
    if (k + 1 >= words.size() || words[k + 1].first.size() != 1) continue;
    if (std::find(std::begin(kNouns), std::end(kNouns), w) == std::end(kNouns)) continue;
    const size_t pos = words[k + 1].second - 1;
    const char c = in[pos];
    if (c < 'A' || c > 'H') continue;
    // Only spaces between the noun and the letter, and no apostrophe-word after it ("Car A's" is fine).
    bool spaces = true;
    for (size_t p = words[k].second; p < pos; ++p) spaces = spaces && in[p] == ' ';
    if (spaces) letters.push_back(pos);
  }
  if (letters.empty()) return in;
  std::string out = in;
  for (auto it = letters.rbegin(); it != letters.rend(); ++it) {
    const int n = (in[*it] - 'A') + (ego_named ? 2 : 1);
    out.replace(*it, 1, std::to_string(n));
  }
  return out;
}

// Text-level rewrites before splitting: units with slashes, and "V2" style labels stay whole.
std::string normalise(const std::string& text) {
  const std::string in = number_letter_labels(text);
  std::string s;
  s.reserve(in.size() + 16);
  for (char c : in) s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  auto replace_all = [&](const std::string& from, const std::string& to) {
    for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
      s.replace(p, from.size(), to);
  };
  // Curly quotes and dashes.
  replace_all("\xe2\x80\x99", "'");
  replace_all("\xe2\x80\x98", "'");
  replace_all("\xe2\x80\x93", "-");
  replace_all("\xe2\x80\x94", " - ");
  // "left-hand lane", "right hand side": the side.
  replace_all("left-hand", "left");
  replace_all("right-hand", "right");
  replace_all("left hand ", "left ");
  replace_all("right hand ", "right ");
  replace_all("pick-up", "pickup");
  // Vehicles named by a compound whose parts mean something else: "an 18-wheeler" is one lorry (not 18
  // vehicles), "a fire engine" a fire truck.
  replace_all("eighteen-wheeler", "semi");
  replace_all("eighteen wheeler", "semi");
  replace_all("18-wheeler", "semi");
  replace_all("18 wheeler", "semi");
  replace_all("fire engine", "firetruck");
  replace_all("fire-engine", "firetruck");
  // "car-following" (the kind of scenario) names no vehicle of its own.
  replace_all("car-following", "carfollowing");
  replace_all("half a dozen", "six");
  replace_all("half-a-dozen", "six");
  replace_all("pick up truck", "pickup truck");
  replace_all("km/h", " kmh ");
  replace_all("km / h", " kmh ");
  replace_all("m/s", " mps ");
  replace_all("m / s", " mps ");
  replace_all("mi/h", " mph ");
  // "the lane most left", "lane most right": a superlative written after its noun is the lane's
  // "leftmost" / "rightmost".
  replace_all("lane most left", "leftmost lane");
  replace_all("lane most right", "rightmost lane");
  replace_all("lane the most left", "leftmost lane");
  replace_all("lane the most right", "rightmost lane");
  // "Car-following on a freeway:": the kind of scenario, not a car (the sentence says who follows whom).
  replace_all("car-following", "carfollowing");
  replace_all("car following scenario", "carfollowing scenario");
  // Arrows of a spec line: "50 km/h -> 60 km/h", "lane 1 => 2".
  replace_all("->", " to ");
  replace_all("=>", " to ");
  replace_all("\xe2\x86\x92", " to ");
  // The roles of a spec line: "lead: braking", "follower: 20 m behind".
  for (const char* role :
       {"lead", "leader", "follower", "oncoming", "target", "adjacent", "crossing", "merging", "cut-in", "cutter"}) {
    const std::string r = role;
    for (size_t p = s.find(r + ":"); p != std::string::npos; p = s.find(r + ":", p + 1)) {
      if (p > 0 && std::isalnum(static_cast<unsigned char>(s[p - 1]))) continue;
      const std::string with = r == "leader"                    ? "lead vehicle"
                               : r == "follower"                ? "following vehicle"
                               : r == "cutter" || r == "cut-in" ? "cutting-in vehicle"
                                                                : r + " vehicle";
      s.replace(p, r.size(), with);
    }
  }
  // Vehicle names of two words: "fire engine", "fire appliance" (a fire truck).
  replace_all("fire engine", "firetruck");
  replace_all("fire appliance", "firetruck");
  replace_all("fire-engine", "firetruck");
  replace_all("double-decker", "doubledecker");
  replace_all("double decker", "doubledecker");
  replace_all("snowplough", "snowplow");
  replace_all("snow plough", "snowplow");
  replace_all("snow plow", "snowplow");
  replace_all("road roller", "roadroller");
  // "an 18-wheeler", "a two-wheeler": the number counts wheels, not vehicles.
  for (size_t p = s.find("wheeler"); p != std::string::npos; p = s.find("wheeler", p + 1)) {
    size_t b = p;
    if (b > 0 && (s[b - 1] == '-' || s[b - 1] == ' ')) --b;
    size_t a = b;
    while (a > 0 && std::isalnum(static_cast<unsigned char>(s[a - 1]))) --a;
    const std::string w = s.substr(a, b - a);
    const bool digits = !w.empty() && std::all_of(w.begin(), w.end(),
                                                  [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
    if (a < b && (digits || number_word(w) > 0)) {
      s.erase(a, p - a);
      p = a;
    }
  }
  // "ego + 5", "us +2": "plus" after a word.
  for (size_t p = s.find('+'); p != std::string::npos; p = s.find('+', p + 1)) {
    size_t a = p, b = p + 1;
    while (a > 0 && s[a - 1] == ' ') --a;
    while (b < s.size() && s[b] == ' ') ++b;
    if (a > 0 && b < s.size() && std::isalpha(static_cast<unsigned char>(s[a - 1])) &&
        std::isalnum(static_cast<unsigned char>(s[b]))) {
      s.replace(p, 1, " plus ");
    }
  }
  // "a 2+2 road": the lanes of the two directions.
  for (size_t p = s.find('+'); p != std::string::npos; p = s.find('+', p + 1)) {
    if (p > 0 && p + 1 < s.size() && std::isdigit(static_cast<unsigned char>(s[p - 1])) &&
        std::isdigit(static_cast<unsigned char>(s[p + 1]))) {
      s.replace(p, 1, " plus ");
    }
  }
  return s;
}

}  // namespace

// Parties named by their role rather than by a vehicle noun. The ego's names: an insurance report's
// "the insured" / "our insured", a driving instructor's "my pupil" / "the learner" / "my student"; they
// become "ego". Another party's names ("the claimant", "the other party") are vehicle nouns. A party's
// vehicle is the party: "the insured's sedan" is the ego, "the claimant's white SUV" the SUV; a party's
// side is the side of it: "to the claimant's right" is "to the right of the claimant". "POV1", "POV2"
// (principal other vehicles) are the first, second vehicle after the ego.
static void rewrite_party_names(std::vector<Token>& toks) {
  auto word_at = [&](size_t k, const char* w) { return k < toks.size() && toks[k].lemma == w; };
  auto make_word = [](const std::string& w) {
    Token t;
    t.text = w;
    t.lemma = w;
    return t;
  };
  bool learner_named = false;  // "a learner (in front)": another car; "the learner" after it is that one
  for (size_t k = 0; k < toks.size(); ++k) {
    Token& t = toks[k];
    if (t.kind != TokenKind::kWord) continue;
    const std::string prev = k > 0 ? toks[k - 1].lemma : std::string(".");
    if ((t.text == "learner" || t.text == "learners") && (prev == "a" || prev == "another" || t.plural))
      learner_named = true;
    const bool owner_det = prev == "my" || prev == "our";
    if (t.text == "insured" && prev != "be" && prev != "not" && prev != "fully") {
      t.text = t.lemma = "ego";
    } else if ((t.text == "pupil" || t.text == "learner" || t.text == "student") &&
               (owner_det ||
                (prev == "the" && !learner_named && !(k + 1 < toks.size() && is_vehicle_noun(toks[k + 1].lemma))))) {
      t.text = t.lemma = "ego";
    } else if (t.text.size() == 4 && t.text.compare(0, 3, "pov") == 0 &&
               std::isdigit(static_cast<unsigned char>(t.text[3]))) {
      Token num;
      num.kind = TokenKind::kNumber;
      num.text = std::to_string(t.text[3] - '0' + 1);
      num.lemma = "#";
      num.number = t.text[3] - '0' + 1;
      t.text = t.lemma = "vehicle";
      toks.insert(toks.begin() + static_cast<long>(k) + 1, num);
      continue;
    }
  }
  for (size_t k = 0; k + 2 < toks.size(); ++k) {
    const std::string& owner = toks[k].lemma;
    if (toks[k].kind != TokenKind::kWord || toks[k + 1].text != "'s") continue;
    const bool ego = is_ego_acronym(owner);
    const bool person =
        owner == "claimant" || owner == "driver" || owner == "motorist" || owner == "party" || owner == "owner";
    if (!ego && !person && !is_vehicle_noun(owner)) continue;
    // "the claimant's right" -> "the right of the claimant".
    const std::string& side = toks[k + 2].lemma;
    if ((side == "left" || side == "right") && k > 0 &&
        (toks[k - 1].lemma == "the" || toks[k - 1].lemma == "our" || toks[k - 1].lemma == "my")) {
      const Token det = toks[k - 1];
      const Token o = toks[k];
      const Token sd = toks[k + 2];
      toks[k - 1] = make_word("the");
      toks[k] = sd;
      toks[k + 1] = make_word("of");
      toks[k + 2] = det;
      toks.insert(toks.begin() + static_cast<long>(k) + 3, o);
      continue;
    }
    if (!ego && !person) continue;
    size_t z = k + 2;
    while (z < toks.size() && toks[z].kind == TokenKind::kWord && is_descriptive_adjective(toks[z].lemma)) ++z;
    if (z >= toks.size() || !is_vehicle_noun(toks[z].lemma) || toks[z].plural || word_at(z, "driver")) continue;
    if (ego) {
      toks.erase(toks.begin() + static_cast<long>(k) + 1, toks.begin() + static_cast<long>(z) + 1);
    } else {
      // Another party's vehicle: "the other SUV" (not one named before, not the ego).
      const bool det = k > 0 && toks[k - 1].lemma == "the";
      toks[k] = make_word("other");
      toks[k + 1] = make_word("the");
      if (det) toks.erase(toks.begin() + static_cast<long>(k) + 1);
      if (!det) std::swap(toks[k], toks[k + 1]);
    }
  }
}

std::vector<Token> tokenize(const std::string& text) {
  const std::string s = normalise(text);
  std::vector<Token> raw;
  size_t i = 0;
  while (i < s.size()) {
    const char c = s[i];
    if (std::isspace(static_cast<unsigned char>(c)) || c == '-' || c == '"' || c == '(' || c == ')') {
      ++i;
      continue;
    }
    // A number: digits with an optional decimal part ("2.5"). "20m" splits into "20" "m".
    if (std::isdigit(static_cast<unsigned char>(c))) {
      size_t j = i;
      while (j < s.size() &&
             (std::isdigit(static_cast<unsigned char>(s[j])) ||
              (s[j] == '.' && j + 1 < s.size() && std::isdigit(static_cast<unsigned char>(s[j + 1]))))) {
        ++j;
      }
      // "2nd", "3rd": an ordinal.
      size_t k = j;
      while (k < s.size() && std::isalpha(static_cast<unsigned char>(s[k]))) ++k;
      const std::string word = s.substr(i, k - i);
      if (ordinal_word(word) > 0) {
        Token t;
        t.text = word;
        t.lemma = word;
        t.ordinal = ordinal_word(word);
        raw.push_back(t);
        i = k;
        continue;
      }
      Token t;
      t.kind = TokenKind::kNumber;
      t.text = s.substr(i, j - i);
      t.lemma = "#";
      t.number = std::atof(t.text.c_str());
      raw.push_back(t);
      i = j;
      continue;
    }
    if (is_word_char(c)) {
      size_t j = i;
      while (j < s.size() && is_word_char(s[j])) ++j;
      std::string w = s.substr(i, j - i);
      // Possessive / contraction: "ego's" -> "ego" "'s"; "doesn't" -> "does" "not".
      std::string suffix;
      if (w.size() > 3 && w.compare(w.size() - 3, 3, "n't") == 0) {
        suffix = "not";
        w.erase(w.size() - 3);
        if (w == "ca") w = "can";
        if (w == "wo") w = "will";
      } else if (w.size() > 2 && w.compare(w.size() - 2, 2, "'s") == 0) {
        suffix = "'s";
        w.erase(w.size() - 2);
      } else if (w.size() > 3 && (w.compare(w.size() - 3, 3, "'re") == 0 || w.compare(w.size() - 3, 3, "'ve") == 0 ||
                                  w.compare(w.size() - 3, 3, "'ll") == 0)) {
        // "we're" -> "we" "are", "we've" -> "we" "have", "we'll" -> "we" "will".
        const std::string c = w.substr(w.size() - 3);
        suffix = c == "'re" ? "are" : c == "'ve" ? "have" : "will";
        w.erase(w.size() - 3);
      } else if (w.size() > 2 && (w.compare(w.size() - 2, 2, "'m") == 0 || w.compare(w.size() - 2, 2, "'d") == 0)) {
        suffix = w.back() == 'm' ? "am" : "would";  // "i'm", "we'd"
        w.erase(w.size() - 2);
      } else if (!w.empty() && w.back() == '\'') {
        w.pop_back();  // "cars'"
      }
      while (!w.empty() && w.front() == '\'') w.erase(0, 1);
      if (!w.empty()) {
        Token t;
        t.text = w;
        raw.push_back(t);
      }
      if (!suffix.empty()) {
        Token t;
        t.text = suffix;
        raw.push_back(t);
      }
      i = j;
      continue;
    }
    // Punctuation we keep: clause boundaries and the slash of "20 km / h" already handled.
    if (c == '.' || c == ',' || c == ';' || c == '!' || c == '?' || c == ':') {
      Token t;
      t.kind = TokenKind::kPunct;
      t.text = std::string(1, c);
      t.lemma = t.text;
      raw.push_back(t);
    }
    ++i;
  }

  // Lemmas, number words ("twenty five" -> 25, "2 thousand" is not needed) and ordinals.
  const Lemmas& L = lemmas();
  std::vector<Token> out;
  for (size_t k = 0; k < raw.size(); ++k) {
    Token t = raw[k];
    if (t.kind != TokenKind::kWord || !t.lemma.empty()) {
      out.push_back(t);
      continue;
    }
    const int n = number_word(t.text);
    if (n >= 0 && t.text != "one") {
      double value = n;
      std::string text = t.text;
      // "twenty five", "one hundred", "a hundred" (the "a" stays a separate token).
      while (k + 1 < raw.size() && raw[k + 1].kind == TokenKind::kWord && number_word(raw[k + 1].text) >= 0) {
        const int m = number_word(raw[k + 1].text);
        if (m == 100) {
          value *= 100;
        } else if (value >= 20 && static_cast<int>(value) % 10 == 0 && m < 10) {
          value += m;
        } else {
          break;
        }
        text += " " + raw[k + 1].text;
        ++k;
      }
      Token num;
      num.kind = TokenKind::kNumber;
      num.text = text;
      num.lemma = "#";
      num.number = value;
      num.number_word = true;
      out.push_back(num);
      continue;
    }
    if (t.text == "one") {
      // "one" is a number ("one car", "one lane") or a pronoun ("the other one"); the parser
      // decides. Keep it a number token with the word as its text.
      Token num;
      num.kind = TokenKind::kNumber;
      num.text = "one";
      num.lemma = "#";
      num.number = 1;
      num.number_word = true;
      out.push_back(num);
      continue;
    }
    t.ordinal = ordinal_word(t.text);
    auto it = L.form_to_lemma.find(t.text);
    if (it != L.form_to_lemma.end()) {
      t.lemma = it->second;
      t.plural = L.plural_forms.count(t.text) > 0;
    } else {
      t.lemma = t.text;
    }
    out.push_back(t);
  }
  rewrite_party_names(out);
  return out;
}

bool is_filler(const std::string& w) {
  static const std::unordered_set<std::string> k = {"the",
                                                    "a",
                                                    "an",
                                                    "this",
                                                    "that",
                                                    "these",
                                                    "those",
                                                    "its",
                                                    "their",
                                                    "his",
                                                    "her",
                                                    "our",
                                                    "my",
                                                    "your",
                                                    "be",
                                                    "do",
                                                    "have",
                                                    "will",
                                                    "would",
                                                    "can",
                                                    "could",
                                                    "should",
                                                    "may",
                                                    "might",
                                                    "must",
                                                    "shall",
                                                    "'s",
                                                    "there",
                                                    "here",
                                                    "than",
                                                    "so",
                                                    "also",
                                                    "too",
                                                    "very",
                                                    "quite",
                                                    "rather",
                                                    "of",
                                                    "to",
                                                    "in",
                                                    "on",
                                                    "at",
                                                    "by",
                                                    "for",
                                                    "from",
                                                    "with",
                                                    "into",
                                                    "onto",
                                                    "over",
                                                    "under",
                                                    "through",
                                                    "across",
                                                    "along",
                                                    "carfollowing",
                                                    "around",
                                                    "about",
                                                    "as",
                                                    "and",
                                                    "or",
                                                    "but",
                                                    "nor",
                                                    "while",
                                                    "when",
                                                    "after",
                                                    "before",
                                                    "until",
                                                    "once",
                                                    "because",
                                                    "since",
                                                    "if",
                                                    "which",
                                                    "who",
                                                    "whom",
                                                    "whose",
                                                    "what",
                                                    "where",
                                                    "how",
                                                    "all",
                                                    "both",
                                                    "each",
                                                    "every",
                                                    "some",
                                                    "any",
                                                    "own",
                                                    "such",
                                                    "up",
                                                    "down",
                                                    "out",
                                                    "off",
                                                    "away",
                                                    "yet",
                                                    "already",
                                                    "still",
                                                    "now",
                                                    "soon",
                                                    "later",
                                                    "finally",
                                                    "eventually",
                                                    "meanwhile",
                                                    "simultaneously",
                                                    "gradually",
                                                    "slightly",
                                                    "steadily",
                                                    "smoothly",
                                                    "safely",
                                                    "carefully",
                                                    "normally",
                                                    "currently",
                                                    "then",
                                                    "scene",
                                                    "scenario",
                                                    "situation",
                                                    "traffic",
                                                    "drive",
                                                    "travel",
                                                    "move",
                                                    "go",
                                                    "head",
                                                    "proceed",
                                                    "continue",
                                                    "ride",
                                                    "run",
                                                    "start",
                                                    "begin",
                                                    "try",
                                                    "want",
                                                    "need",
                                                    "decide",
                                                    "attempt",
                                                    "appear",
                                                    "seem",
                                                    "get",
                                                    "make",
                                                    "take",
                                                    "it",
                                                    "they",
                                                    "them",
                                                    "itself",
                                                    "themselves",
                                                    "one",
                                                    "same",
                                                    "way",
                                                    "road",
                                                    "street",
                                                    "avenue",
                                                    "just",
                                                    "only",
                                                    "even",
                                                    "again",
                                                    "it's",
                                                    "time",
                                                    "moment",
                                                    "point",
                                                    "during",
                                                    "process",
                                                    "manner",
                                                    "sudden",
                                                    "suddenly",
                                                    "immediately",
                                                    "quickly",
                                                    "quick",
                                                    "accordingly",
                                                    "properly",
                                                    "briefly",
                                                    "mean",
                                                    "approach",
                                                    "reach",
                                                    "enter",
                                                    "toward",
                                                    "towards",
                                                    "into",
                                                    "upon",
                                                    "within",
                                                    "behind",
                                                    "ahead",
                                                    "its",
                                                    "other",
                                                    "another",
                                                    "nearby",
                                                    "next",
                                                    "between",
                                                    "among",
                                                    "beyond",
                                                    "past",
                                                    "via",
                                                    "per",
                                                    "each",
                                                    "complete",
                                                    "perform",
                                                    "execute",
                                                    "signal",
                                                    "prompt",
                                                    "adjust",
                                                    "react",
                                                    "speed",
                                                    "position",
                                                    "positions",
                                                    "distance",
                                                    "current",
                                                    "original",
                                                    "normal",
                                                    "usual",
                                                    "regular",
                                                    "typical",
                                                    "somewhat",
                                                    "fairly",
                                                    "ever",
                                                    "not",
                                                    "no",
                                                    "please",
                                                    "generate",
                                                    "show",
                                                    "create",
                                                    "where",
                                                    "whereas",
                                                    "respectively",
                                                    "city",
                                                    "urban",
                                                    "downtown",
                                                    "residential",
                                                    "rural",
                                                    "country",
                                                    "busy",
                                                    "quiet",
                                                    "sunny",
                                                    "day",
                                                    "night",
                                                    "clear",
                                                    "weather",
                                                    "well",
                                                    "good",
                                                    "nice",
                                                    "normal",
                                                    "drivers",
                                                    "passenger",
                                                    "lot",
                                                    "see",
                                                    "occupy",
                                                    "sit",
                                                    "remain",
                                                    "stay",
                                                    "hold",
                                                    "mph",
                                                    "kmh",
                                                    "mps",
                                                    "resume",
                                                    "avoid",
                                                    "complete",
                                                    "again",
                                                    "follow",
                                                    "ahead",
                                                    "direction",
                                                    "lane",
                                                    "side",
                                                    "end",
                                                    "lead",
                                                    "like",
                                                    "same",
                                                    "area",
                                                    "stuck",
                                                    "roadway",
                                                    "carriageway",
                                                    "keep",
                                                    "going",
                                                    "signal",
                                                    "route",
                                                    "path",
                                                    "way",
                                                    "lanes",
                                                    "front",
                                                    "accordingly",
                                                    "speeds",
                                                    "positions",
                                                    "else",
                                                    "nobody",
                                                    "alone",
                                                    "everyone",
                                                    "everybody",
                                                    "nothing",
                                                    "addition",
                                                    "spawn",
                                                    "put",
                                                    "place",
                                                    "present",
                                                    "roughly",
                                                    "approximately",
                                                    "exactly",
                                                    "precisely",
                                                    "former",
                                                    "latter"};
  return k.count(w) > 0;
}

namespace {

// Optimal string alignment distance, stopping early above `cap`.
int edit_distance(const std::string& a, const std::string& b, int cap) {
  const int n = static_cast<int>(a.size()), m = static_cast<int>(b.size());
  if (std::abs(n - m) > cap) return cap + 1;
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1, 0));
  for (int i = 0; i <= n; ++i) d[i][0] = i;
  for (int j = 0; j <= m; ++j) d[0][j] = j;
  for (int i = 1; i <= n; ++i) {
    int row_min = cap + 1;
    for (int j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      int v = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) v = std::min(v, d[i - 2][j - 2] + 1);
      d[i][j] = v;
      row_min = std::min(row_min, v);
    }
    if (row_min > cap) return cap + 1;
  }
  return d[n][m];
}

bool all_letters(const std::string& w) {
  for (char c : w) {
    if (!std::isalpha(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

}  // namespace

// The generated word list (english_words.cc, from Debian's wamerican and wbritish): the lower-case
// words of 5 letters or more, one per line.
extern const char kEnglishWords[];
extern const size_t kEnglishWordCount;

bool is_english_word(const std::string& word) {
  static const std::unordered_set<std::string_view> words = [] {
    std::unordered_set<std::string_view> w;
    w.reserve(kEnglishWordCount);
    const std::string_view all(kEnglishWords);
    for (size_t b = 0; b < all.size();) {
      size_t e = all.find('\n', b);
      if (e == std::string_view::npos) e = all.size();
      if (e > b) w.insert(all.substr(b, e - b));
      b = e + 1;
    }
    return w;
  }();
  return words.count(word) > 0;
}

std::vector<std::string> correct_spelling(std::vector<Token>& tokens, const std::vector<std::string>& known) {
  const Lemmas& L = lemmas();
  std::vector<std::string> out;
  // Short typos and informal spellings the edit distance cannot place (too short, or several words).
  static const std::unordered_map<std::string, std::string> kShortForms = {
      {"teh", "the"},        {"hte", "the"},       {"adn", "and"},          {"n", "and"},
      {"im", "i am"},        {"ive", "i have"},    {"lft", "left"},         {"rght", "right"},
      {"rigt", "right"},     {"lite", "light"},    {"lites", "lights"},     {"thru", "through"},
      {"gonna", "going to"}, {"wanna", "want to"}, {"dont", "do not"},      {"doesnt", "does not"},
      {"cant", "can not"},   {"isnt", "is not"},   {"infront", "in front"}, {"aint", "is not"},
      {"b4", "before"},      {"veh", "vehicle"},   {"vehs", "vehicles"}};
  for (size_t i = 0; i < tokens.size(); ++i) {
    if (tokens[i].kind != TokenKind::kWord) continue;
    auto it = kShortForms.find(tokens[i].text);
    if (it == kShortForms.end()) continue;
    out.push_back("'" + tokens[i].text + "' read as '" + it->second + "'");
    std::vector<Token> repl = tokenize(it->second);
    tokens.erase(tokens.begin() + static_cast<long>(i));
    tokens.insert(tokens.begin() + static_cast<long>(i), repl.begin(), repl.end());
    i += repl.size() - 1;
  }
  std::unordered_set<std::string> dict(known.begin(), known.end());
  for (const auto& [form, lemma] : L.form_to_lemma) dict.insert(form);
  auto is_known = [&](const Token& t) {
    return dict.count(t.text) || is_filler(t.lemma) || is_vehicle_noun(t.lemma) || is_non_vehicle_noun(t.lemma) ||
           is_descriptive_adjective(t.lemma) || number_word(t.text) >= 0 || ordinal_word(t.text) > 0;
  };
  // Ordinary words one edit from a known one ("short" / "shoot"), and inflections of known words
  // ("besides", "closer", "boxed", "completely"): not typos.
  static const std::unordered_set<std::string> kCommon = {"short", "shortly", "shore",  "sharp", "share",
                                                          "later", "latter",  "longer", "lower", "lighter",
                                                          "wider", "narrow",  "bigger", "whole", "while"};
  auto ends_with = [](const std::string& w, const std::string& x) {
    return w.size() > x.size() + 2 && w.compare(w.size() - x.size(), x.size(), x) == 0;
  };
  auto inflection_of_known = [&](const std::string& w) {
    for (const char* suf : {"s", "es", "ly", "r", "er"}) {
      if (!ends_with(w, suf)) continue;
      const std::string stem = w.substr(0, w.size() - std::string(suf).size());
      if (dict.count(stem) || is_filler(stem) || is_vehicle_noun(stem) || is_descriptive_adjective(stem)) return true;
    }
    return false;
  };
  // A verb inflected wrongly ("stoped", "turnes"): the known form of that verb with the same ending.
  auto misinflected_verb = [&](const std::string& w) -> std::string {
    for (const char* suf : {"es", "s", "ed", "d", "ing"}) {
      const std::string x(suf);
      if (!ends_with(w, x)) continue;
      auto it = L.form_to_lemma.find(w.substr(0, w.size() - x.size()));
      if (it == L.form_to_lemma.end() || it->first != it->second) continue;  // the stem must be a base form
      const std::string want = x == "es" ? "s" : x == "d" ? "ed" : x;
      for (const auto& [form, lemma] : L.form_to_lemma) {
        if (lemma == it->second && form != lemma && ends_with(form, want) && !L.plural_forms.count(form)) return form;
      }
    }
    return "";
  };
  for (Token& t : tokens) {
    if (t.kind != TokenKind::kWord || t.text.size() < 5 || !all_letters(t.text) || is_known(t)) continue;
    if (kCommon.count(t.text) || is_english_word(t.text)) continue;  // "fails" is no typo of "falls"
    if (const std::string form = misinflected_verb(t.text); !form.empty()) {
      out.push_back("'" + t.text + "' read as '" + form + "'");
      t.text = form;
      t.lemma = L.form_to_lemma.at(form);
      continue;
    }
    if (inflection_of_known(t.text)) continue;
    const int cap = t.text.size() >= 7 ? 2 : 1;
    int best = cap + 1;
    std::vector<std::string> cands;
    for (const std::string& w : dict) {
      if (w.size() < 4 || w[0] != t.text[0] || !all_letters(w)) continue;
      const int dist = edit_distance(t.text, w, cap);
      if (dist < best) {
        best = dist;
        cands = {w};
      } else if (dist == best && dist <= cap) {
        cands.push_back(w);
      }
    }
    if (cands.empty() || best > cap) continue;
    auto lemma_of = [&](const std::string& w) {
      auto it = L.form_to_lemma.find(w);
      return it == L.form_to_lemma.end() ? w : it->second;
    };
    std::sort(cands.begin(), cands.end(), [](const std::string& a, const std::string& b) {
      return a.size() != b.size() ? a.size() < b.size() : a < b;
    });
    bool one_lemma = true;
    for (const auto& c : cands) one_lemma = one_lemma && lemma_of(c) == lemma_of(cands[0]);
    if (!one_lemma) continue;  // ambiguous: left as written (and reported if no rule reads it)
    // Prefer a candidate with the same length (a swap or substitution), then the shortest.
    std::string pick = cands[0];
    for (const auto& c : cands) {
      if (c.size() == t.text.size()) {
        pick = c;
        break;
      }
    }
    out.push_back("'" + t.text + "' read as '" + pick + "'");
    t.text = pick;
    t.lemma = lemma_of(pick);
    t.plural = L.plural_forms.count(pick) > 0;
  }
  // Abbreviations of the words of traffic by their skeleton ("strt", "bhnd", "intersxn", "jct", "accel"): a
  // word no list knows, of 3 to 9 letters, with the first letter of a domain word, its letters in that word's
  // order, at least 35% of its length, and either no vowel after its first letter (one in words of five letters
  // or more) or the word's first four letters or more; "xn" is "ction" and a leading "x" is "cross" ("xing").
  // Two-letter ones are few and fixed ("rt", "lt", "ln", "rd"). The shortest such word; none if two tie.
  static const std::vector<std::string> kDomain = {
      "right",      "left",     "straight", "intersection", "junction",  "crossroads", "crossing",   "roundabout",
      "vehicle",    "vehicles", "lane",     "lanes",        "ahead",     "behind",     "traffic",    "highway",
      "motorway",   "freeway",  "road",     "avenue",       "boulevard", "accelerate", "decelerate", "brake",
      "speed",      "slowly",   "quickly",  "distance",     "between",   "towards",    "approach",   "oncoming",
      "opposite",   "signal",   "overtake", "following",    "merge",     "turn",       "turns",      "brakes",
      "stationary", "front",    "back",     "feet",         "seconds",   "meters",     "metres",     "approximately"};
  static const std::unordered_map<std::string, std::string> kTwoLetters = {
      {"rt", "right"}, {"lt", "left"}, {"ln", "lane"}, {"rd", "road"}};
  auto is_vowel = [](char c) { return c == 'a' || c == 'e' || c == 'i' || c == 'o' || c == 'u'; };
  auto subsequence = [](const std::string& a, const std::string& w) {
    size_t j = 0;
    for (size_t q = 0; q < w.size() && j < a.size(); ++q) j += w[q] == a[j];
    return j == a.size();
  };
  for (Token& t : tokens) {
    if (t.kind != TokenKind::kWord || t.text.size() < 2 || t.text.size() > 9 || !all_letters(t.text)) continue;
    if (is_known(t) || kCommon.count(t.text) || is_ego_acronym(t.text)) continue;
    if (t.text.size() >= 5 && is_english_word(t.text)) continue;
    std::string pick;
    if (t.text.size() == 2) {
      auto it = kTwoLetters.find(t.text);
      if (it != kTwoLetters.end()) pick = it->second;
    } else {
      std::string a = t.text;
      if (a.size() > 2 && a.compare(a.size() - 2, 2, "xn") == 0) a = a.substr(0, a.size() - 2) + "ction";
      if (a[0] == 'x') a = "cross" + a.substr(1);
      int vowels = 0;
      for (size_t q = 1; q < t.text.size(); ++q) vowels += is_vowel(t.text[q]);
      const bool x_form = t.text.find('x') != std::string::npos;
      bool tie = false;
      for (const std::string& w : kDomain) {
        if (w[0] != a[0] || a.size() > w.size() || (a.size() == w.size() && a == t.text) || !subsequence(a, w))
          continue;
        if (static_cast<double>(t.text.size()) < 0.35 * static_cast<double>(w.size())) continue;  // "army"
        const bool prefix = a.size() >= 4 && w.compare(0, a.size(), a) == 0;
        if (vowels > (t.text.size() <= 4 ? 0 : 1) && !prefix && !x_form) continue;  // not "few"
        if (pick.empty() || w.size() < pick.size()) {
          pick = w;
          tie = false;
        } else if (w.size() == pick.size()) {
          tie = true;
        }
      }
      if (tie) pick.clear();
    }
    if (pick.empty()) continue;
    out.push_back("'" + t.text + "' read as '" + pick + "'");
    auto it = L.form_to_lemma.find(pick);
    t.text = pick;
    t.lemma = it == L.form_to_lemma.end() ? pick : it->second;
    t.plural = L.plural_forms.count(pick) > 0;
  }
  return out;
}

bool is_vehicle_noun(const std::string& w) {
  static const std::unordered_set<std::string> k = [] {
    std::unordered_set<std::string> nouns = {
        "car", "vehicle", "truck", "lorry", "bus", "van", "suv", "sedan", "motorcycle", "motorbike", "taxi", "cab",
        "ambulance", "firetruck", "pickup", "jeep", "coupe", "hatchback", "minivan", "trailer", "tractor", "semi",
        "limo", "limousine", "wagon", "convertible", "automobile", "auto", "rig", "sportscar", "agent", "actor",
        "participant", "minibus", "tanker", "saloon", "coach", "hgv",
        // Vehicles named by their kind of work or body, and the driver for the vehicle.
        "mixer", "camper", "campervan", "caravan", "motorhome", "roadster", "digger", "bulldozer", "tipper", "dumper",
        "transporter", "artic", "lgv", "4x4", "moped", "motorist", "driver",
        // A driver by what the writer thinks of them ("some idiot undertook us"): the driver's vehicle.
        "idiot", "maniac", "lunatic", "moron", "nutter", "speeder", "hothead", "roadhog",
        // Names in test protocols and for a vehicle by its place in a line.
        "target", "pov", "gvt", "leader", "follower", "tailgater", "claimant", "learner",
        // Makes and models ("a BMW", "two Teslas").
        "bmw", "audi", "tesla", "volvo", "mercedes", "porsche", "ferrari", "toyota", "honda", "nissan", "volkswagen",
        "vw", "lexus", "fiat", "renault", "peugeot", "skoda", "hyundai", "kia", "subaru", "mazda", "chevrolet", "chevy",
        "lamborghini", "prius", "landrover", "citroen", "motorcyclist"};
    nouns.insert(std::begin(kVehicleFamilies), std::end(kVehicleFamilies));
    return nouns;
  }();
  return k.count(w) > 0;
}

bool is_non_vehicle_noun(const std::string& w) {
  static const std::unordered_set<std::string> k = {"pedestrian", "cyclist", "bicycle", "bike",      "scooter",
                                                    "person",     "child",   "rider",   "bicyclist", "walker",
                                                    "jogger",     "dog",     "animal"};
  return k.count(w) > 0;
}

bool is_descriptive_adjective(const std::string& w) {
  static const std::unordered_set<std::string> k = {
      "red", "blue", "green", "yellow", "white", "black", "gray", "silver", "orange", "brown", "purple", "pink", "gold",
      "dark", "light", "big", "small", "large", "little", "huge", "heavy", "long", "compact", "police", "delivery",
      "school", "fire", "sports", "electric", "old", "new", "blue", "tall", "tiny", "wide", "private", "public", "city",
      "garbage", "cargo", "box", "tow", "passenger", "commercial", "emergency", "yellow", "grey", "estate",
      "articulated", "petrol", "diesel", "gas", "rental", "family", "beige", "maroon",
      // Words for where or what kind a vehicle is that change nothing in the codes.
      "cement", "patrol", "surround", "impatient", "aggressive", "careful", "cautious", "reckless", "nervous",
      "surrounding", "nearby", "neighboring", "single", "lone", "solitary", "unmarked", "marked", "concrete", "refuse",
      "recovery", "learner", "ordinary", "generic", "unknown", "random", "civilian", "articulated", "flatbed", "panel"};
  return k.count(w) > 0;
}

}  // namespace itraj::text::detail
