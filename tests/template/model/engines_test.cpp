// The one engine list, and the names and numbers every output spells.
#include "model/engines.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "model/frames.h"
#include "model/number_format.h"
#include "model/trial_result.h"

namespace selfright::model {
namespace {

// Every engine is found by its own name, only the template is not an anchor, and the names a
// message lists are the list's, in its order.
TEST(Engines, EachEngineIsFoundByItsNameAndOnlyTheTemplateIsNoAnchor) {
  for (const EngineInfo& i : kEngines) {
    const EngineInfo* found = FindEngine(i.name);
    ASSERT_NE(found, nullptr) << i.name;
    EXPECT_EQ(found->engine, i.engine);
    EXPECT_EQ(std::string(EngineName(i.engine)), i.name);
    EXPECT_EQ(IsAnchor(i.engine), i.engine != Engine::kTemplate);
    EXPECT_EQ(IsAnchorName(i.name), i.anchor);
  }
  EXPECT_EQ(FindEngine("chrono"), nullptr);
  EXPECT_FALSE(IsAnchorName("chrono"));
  EXPECT_EQ(std::string(EngineName(Engine::kTemplate)), kTemplateName);
  EXPECT_EQ(EngineNames(), "template, bullet, mujoco");
  EXPECT_EQ(EngineNames(" | "), "template | bullet | mujoco");
}

// Figures tell the engines apart: each draws in its own colour and marker.
TEST(Engines, EachEngineHasItsOwnColourAndMarker) {
  std::set<std::string> colours, markers;
  for (const EngineInfo& i : kEngines) {
    colours.insert(i.colour);
    markers.insert(i.marker);
  }
  EXPECT_EQ(colours.size(), kEngines.size());
  EXPECT_EQ(markers.size(), kEngines.size());
}

// Event kinds are spelled once each, so an event log reads back unambiguously.
TEST(EventKinds, EachKindHasItsOwnName) {
  std::set<std::string> names;
  const int last = static_cast<int>(EventKind::kContactOnset);
  for (int k = 0; k <= last; ++k) {
    const std::string n = EventKindName(static_cast<EventKind>(k));
    EXPECT_NE(n, "?") << k;
    names.insert(n);
  }
  EXPECT_EQ(names.size(), static_cast<std::size_t>(last + 1));
  EXPECT_EQ(std::string(EventKindName(EventKind::kCollision)), "collision");
  EXPECT_EQ(std::string(EventKindName(EventKind::kContactOnset)), "contact_onset");
}

// The shortest text that reads back as exactly the same double.
TEST(FormatDouble, ReadsBackBitForBit) {
  for (const double v : {0.1, 1.0 / 3.0, 76.0, 1e-300, -2.5e17, 0.21}) {
    EXPECT_EQ(std::stod(FormatDouble(v)), v) << FormatDouble(v);
  }
  EXPECT_EQ(FormatDouble(76.0), "76");
  EXPECT_EQ(FormatDouble(0.1), "0.1");
  EXPECT_EQ(FormatDouble(std::numeric_limits<double>::infinity()), "inf");
}

// A value converted to radians and back reads as given: the conversion's round-off goes, every
// digit a config holds stays, and a tiny value is not rounded to 0.
TEST(TrimRoundOff, RemovesConversionRoundOffOnly) {
  EXPECT_EQ(TrimRoundOff(RadToDeg(DegToRad(30.0))), 30.0);
  EXPECT_NE(RadToDeg(DegToRad(30.0)), 30.0);  // the round-off it removes
  for (const double deg : {66.0, 77.8, 0.1, 76.0000000001, 1e-300, 89.9999999999})
    EXPECT_EQ(TrimRoundOff(RadToDeg(DegToRad(deg))), deg) << FormatDouble(deg);
  EXPECT_EQ(TrimRoundOff(89.99999999999999), 90.0);  // why the config refuses it: it reads as 90
  EXPECT_EQ(TrimRoundOff(0.0), 0.0);
}

}  // namespace
}  // namespace selfright::model
