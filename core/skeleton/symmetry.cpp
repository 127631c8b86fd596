#include "skeleton/symmetry.h"

#include <cctype>

namespace mofa {
namespace {

struct TokenPair {
  const char* left;
  const char* right;
};

bool starts_with(const std::string& s, const std::string& p) { return s.compare(0, p.size(), p) == 0; }
bool ends_with(const std::string& s, const std::string& p) {
  return s.size() >= p.size() && s.compare(s.size() - p.size(), p.size(), p) == 0;
}

// Tries one token pair in one position; true when `name` carries either token.
enum class Where { kAnywhere, kSuffix, kPrefix };
bool try_tokens(const std::string& name, const TokenPair& t, Where where, Side* side, std::string* partner) {
  const std::string tokens[2] = {t.left, t.right};
  for (int k = 0; k < 2; ++k) {
    const std::string& mine = tokens[k];
    const std::string& other = tokens[1 - k];
    size_t at = std::string::npos;
    if (where == Where::kAnywhere) {
      at = name.find(mine);
    } else if (where == Where::kSuffix && name.size() > mine.size() && ends_with(name, mine)) {
      at = name.size() - mine.size();
    } else if (where == Where::kPrefix && name.size() > mine.size() && starts_with(name, mine)) {
      at = 0;
    }
    if (at == std::string::npos) continue;
    *side = k == 0 ? Side::kLeft : Side::kRight;
    *partner = name.substr(0, at) + other + name.substr(at + mine.size());
    return true;
  }
  return false;
}

// All candidate readings of a name, most specific rule first.
std::vector<std::pair<Side, std::string>> readings(const std::string& name) {
  std::vector<std::pair<Side, std::string>> out;
  Side side;
  std::string partner;
  static const TokenPair kWords[] = {{"Left", "Right"}, {"left", "right"}, {"LEFT", "RIGHT"}};
  for (const TokenPair& t : kWords) {
    if (try_tokens(name, t, Where::kAnywhere, &side, &partner)) out.emplace_back(side, partner);
  }
  static const TokenPair kSuffixes[] = {{"_L", "_R"}, {"_l", "_r"}, {".L", ".R"}, {".l", ".r"},
                                        {"-L", "-R"}, {"-l", "-r"}, {" L", " R"}, {" l", " r"}};
  for (const TokenPair& t : kSuffixes) {
    if (try_tokens(name, t, Where::kSuffix, &side, &partner)) out.emplace_back(side, partner);
  }
  static const TokenPair kPrefixes[] = {{"L_", "R_"}, {"l_", "r_"}, {"L.", "R."},
                                        {"l.", "r."}, {"L-", "R-"}, {"l-", "r-"}};
  for (const TokenPair& t : kPrefixes) {
    if (try_tokens(name, t, Where::kPrefix, &side, &partner)) out.emplace_back(side, partner);
  }
  // Bare letters only next to a case change, so "Lowerback" or "Spine" never
  // read as sided.
  if (name.size() >= 2 && (name[0] == 'L' || name[0] == 'R') &&
      std::isupper(static_cast<unsigned char>(name[1]))) {
    out.emplace_back(name[0] == 'L' ? Side::kLeft : Side::kRight,
                     (name[0] == 'L' ? "R" : "L") + name.substr(1));
  }
  const size_t n = name.size();
  if (n >= 2 && (name[n - 1] == 'L' || name[n - 1] == 'R') &&
      std::islower(static_cast<unsigned char>(name[n - 2]))) {
    out.emplace_back(name[n - 1] == 'L' ? Side::kLeft : Side::kRight,
                     name.substr(0, n - 1) + (name[n - 1] == 'L' ? "R" : "L"));
  }
  return out;
}

}  // namespace

Side side_from_name(const std::string& name, std::string* partner_name) {
  const auto r = readings(name);
  if (r.empty()) return Side::kCentre;
  if (partner_name) *partner_name = r.front().second;
  return r.front().first;
}

bool find_symmetry(const Skeleton& skeleton, Symmetry* out, std::string* error) {
  const int n = skeleton.num_joints();
  Symmetry s;
  s.partner.resize(n);
  s.side.assign(n, Side::kCentre);
  for (int j = 0; j < n; ++j) {
    s.partner[j] = j;
    // The first reading whose partner exists wins: "LeftUpLeg_L" style
    // clashes are resolved by rule order, not by guessing.
    for (const auto& [side, partner_name] : readings(skeleton.names[j])) {
      const int p = skeleton.find(partner_name);
      if (p >= 0 && p != j) {
        s.partner[j] = p;
        s.side[j] = side;
        break;
      }
    }
  }
  for (int j = 0; j < n; ++j) {
    const int p = s.partner[j];
    if (p == j) continue;
    if (s.partner[p] != j || s.side[p] == s.side[j]) {
      if (error)
        *error = "joints " + skeleton.names[j] + " and " + skeleton.names[p] + " do not pair both ways";
      return false;
    }
    if (j < p) ++s.num_pairs;
  }
  if (s.num_pairs == 0) {
    if (error)
      *error = "no left/right joint pairs found by name (expected e.g. Foot_L/Foot_R, LeftFoot/RightFoot)";
    return false;
  }
  if (n > 0 && s.partner[0] != 0) {
    if (error)
      *error = "the root joint " + skeleton.names[0] + " is paired with " + skeleton.names[s.partner[0]];
    return false;
  }
  for (int j = 1; j < n; ++j) {
    const int pj = skeleton.parents[j];
    if (s.partner[pj] != skeleton.parents[s.partner[j]]) {
      if (error) {
        *error = "left/right pairing disagrees with the hierarchy at " + skeleton.names[j] + " (parent " +
                 skeleton.names[pj] + ", partner " + skeleton.names[s.partner[j]] + ")";
      }
      return false;
    }
  }
  *out = std::move(s);
  return true;
}

}  // namespace mofa
