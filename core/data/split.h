// Deterministic train/validation split by clip: a clip's side depends only on
// its relative path (and the seed), so adding or removing other clips never
// moves it. The held-out test clips are not in our archive at all.
#pragma once

#include <cstdint>
#include <string>

namespace mofa {

enum class Split : unsigned char { kTrain, kVal };

constexpr double kDefaultValFraction = 0.1;

Split split_of(const std::string& rel_path, double val_fraction = kDefaultValFraction, uint64_t seed = 0);
const char* split_name(Split s);

}  // namespace mofa
