// The vocabularies selfright's files spell: each an enum with one name table, which the config
// schema, the readers and writers, the docs generators and the report all read. A name is never
// written as a literal elsewhere; `Name(value)` spells it and `FindName(table, text)` reads it.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace selfright::model {

/// One value of an enum and the name files spell it by.
template <class E>
struct Named {
  E value;
  const char* name;
};
template <class E, std::size_t N>
using NameTable = std::array<Named<E>, N>;

/// The name of `v` in `table` ("?" when the table lacks it, which a test of each table rules out).
template <class E, std::size_t N>
constexpr const char* NameIn(const NameTable<E, N>& table, E v) {
  for (const Named<E>& n : table) {
    if (n.value == v) return n.name;
  }
  return "?";
}
/// The value spelled `text`, or nullopt.
template <class E, std::size_t N>
std::optional<E> FindName(const NameTable<E, N>& table, const std::string& text) {
  for (const Named<E>& n : table) {
    if (text == n.name) return n.value;
  }
  return std::nullopt;
}
/// Every name of the table, in its order.
template <class E, std::size_t N>
std::vector<std::string> NamesOf(const NameTable<E, N>& table) {
  std::vector<std::string> out;
  for (const Named<E>& n : table) out.emplace_back(n.name);
  return out;
}

/// What one sweep of `selfright run` lets the leg do (engines.attempts, results.csv `attempt`).
enum class Attempt {
  kWhole,         ///< every leg stroke of the wing period
  kSingleStroke,  ///< the leg holds after its first stroke after the wing stop (Eq. 22's claim)
  kRepeated  ///< wing cycles one after another from the state the last left ([repeated], noise)
};
inline constexpr NameTable<Attempt, 3> kAttemptNames{{
    {Attempt::kWhole, "whole"},
    {Attempt::kSingleStroke, "single_stroke"},
    {Attempt::kRepeated, "repeated"},
}};
constexpr const char* Name(Attempt a) { return NameIn(kAttemptNames, a); }

/// What the comparison sets side by side (agreement.json `pairing`, thresholds.pairing).
enum class Pairing {
  kWholeAttempt,  ///< the whole attempt of two engines
  kSingleStroke,  ///< their single strokes
  kPrediction,    ///< the template's Eq. 22 verdict against an engine's single stroke (Fig. 7)
};
inline constexpr NameTable<Pairing, 3> kPairingNames{{
    {Pairing::kWholeAttempt, "whole_attempt"},
    {Pairing::kSingleStroke, "single_stroke"},
    {Pairing::kPrediction, "prediction"},
}};
constexpr const char* Name(Pairing p) { return NameIn(kPairingNames, p); }
/// The pairing of two engines' rows of one single-attempt kind (repeated attempts are compared
/// by their probabilities, not paired cell by cell).
constexpr Pairing PairingOf(Attempt a) {
  return a == Attempt::kWhole ? Pairing::kWholeAttempt : Pairing::kSingleStroke;
}

/// The names as the analysis compares them with results.csv's fields.
inline constexpr const char* kWholeAttempt = Name(Attempt::kWhole);
inline constexpr const char* kSingleStrokeAttempt = Name(Attempt::kSingleStroke);
inline constexpr const char* kRepeatedAttempt = Name(Attempt::kRepeated);
inline constexpr const char* kWholeAttemptPairing = Name(Pairing::kWholeAttempt);
inline constexpr const char* kSingleStrokePairing = Name(Pairing::kSingleStroke);
/// The name the compare command and the report give the template's Eq. 22 verdict read as an
/// attempt of its own: its margin's zero contour, against the single stroke.
inline constexpr const char* kPredictionAttempt = Name(Pairing::kPrediction);

/// Where on the robot an event happens (EventRecord::tip, trial --json `events[].tip`): a wing
/// tip, both at once, an anchor's body or leg sphere, or nowhere in particular.
enum class Part { kNone, kLeft, kRight, kBoth, kBody, kLeg };
inline constexpr NameTable<Part, 6> kPartNames{{
    {Part::kNone, ""},
    {Part::kLeft, "left"},
    {Part::kRight, "right"},
    {Part::kBoth, "both"},
    {Part::kBody, "body"},
    {Part::kLeg, "leg"},
}};
constexpr const char* Name(Part p) { return NameIn(kPartNames, p); }
constexpr bool IsWingTip(Part p) { return p == Part::kLeft || p == Part::kRight; }

}  // namespace selfright::model
