// Every vocabulary's name table: one distinct, non-empty name per enum value (the event part's
// "nowhere" excepted, which files write as an empty field), found back by its name.
#include "model/vocabulary.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "dynamics/contact.h"
#include "experiment/spec.h"
#include "model/experiment.h"
#include "model/trial_result.h"

namespace selfright::model {
namespace {

/// Each value of [0, count) has its row in order, a distinct name, and reads back from it.
template <class E, std::size_t N>
void ExpectComplete(const NameTable<E, N>& table, std::size_t count, const char* what) {
  SCOPED_TRACE(what);
  ASSERT_EQ(N, count);
  std::set<std::string> names;
  for (std::size_t i = 0; i < N; ++i) {
    EXPECT_EQ(static_cast<std::size_t>(table[i].value), i);
    EXPECT_STRNE(NameIn(table, table[i].value), "?");
    EXPECT_TRUE(names.insert(table[i].name).second) << table[i].name << " twice";
    EXPECT_EQ(FindName(table, table[i].name), table[i].value);
  }
  EXPECT_FALSE(FindName(table, "no such name").has_value());
}

TEST(Vocabulary, EveryTableNamesEachValueOnce) {
  ExpectComplete(kAttemptNames, 3, "attempts");
  ExpectComplete(kPairingNames, 3, "pairings");
  ExpectComplete(kPartNames, 6, "event parts");
  ExpectComplete(kOutcomeNames, static_cast<std::size_t>(Outcome::kInvalid) + 1, "outcomes");
  ExpectComplete(kInvalidCheckNames,
                 static_cast<std::size_t>(InvalidCheck::kStoppingMotorMakesEnergy) + 1,
                 "physical-validity checks");
  ExpectComplete(kEventKindNames, static_cast<std::size_t>(EventKind::kContactOnset) + 1,
                 "event kinds");
  ExpectComplete(tmpl::kTipModeNames, static_cast<std::size_t>(tmpl::TipMode::kSlidePos) + 1,
                 "contact modes");
  ExpectComplete(kIntegratorNames, 2, "integrators");
  ExpectComplete(kControlStrategyNames, 2, "control strategies");
  ExpectComplete(experiment::kAnalysisKindNames,
                 static_cast<std::size_t>(experiment::AnalysisKind::kValidity) + 1,
                 "analysis kinds");
}

TEST(Vocabulary, NamesAreTheOnesFilesSpell) {
  EXPECT_STREQ(Name(Attempt::kSingleStroke), "single_stroke");
  EXPECT_STREQ(Name(Pairing::kWholeAttempt), "whole_attempt");
  EXPECT_STREQ(Name(Part::kNone), "");
  EXPECT_STREQ(Name(Part::kBoth), "both");
  EXPECT_STREQ(OutcomeName(Outcome::kSuccessWhileClosing), "success_while_closing");
  EXPECT_STREQ(tmpl::TipModeName(tmpl::TipMode::kSlideNeg), "slide-");
  EXPECT_TRUE(IsWingTip(Part::kLeft));
  EXPECT_FALSE(IsWingTip(Part::kBody));
}

}  // namespace
}  // namespace selfright::model
