// The checked-option helper (validate.h) and the shared passage fields (passage.h): every message
// names the field, the rule and the value; integers print as integers (issue 10, deliverable 1).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "guideway/constant_force.h"
#include "guideway/coupled.h"
#include "guideway/passage.h"
#include "guideway/validate.h"

namespace guideway {
namespace {

template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

TEST(CheckedOption, IntegersPrintAsIntegers) {
  EXPECT_EQ(message_of([] { check::ge("k", 0, 1); }), "k must be >= 1, got 0");
  EXPECT_EQ(message_of([] { check::ge("modes", -1, 0, "0 = k"); }),
            "modes must be >= 0 (0 = k), got -1");
}

TEST(CheckedOption, FloatingValuesInShortestForm) {
  EXPECT_EQ(message_of([] { check::gt("Vc", -0.5, 0.0); }), "Vc must be > 0, got -0.5");
  EXPECT_EQ(message_of([] { check::in_half_open("xi_m", 1.2, 0.0, 1.0); }),
            "xi_m must be in [0, 1), got 1.2");
  EXPECT_EQ(message_of([] { check::le_option("vc_min", 3.0, "vc_max", 2.0); }),
            "vc_min must be <= vc_max (2), got 3");
}

TEST(CheckedOption, RejectsNonFinite) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(message_of([&] { check::gt("Vc", inf, 0.0); }), "Vc must be > 0, got inf");
  EXPECT_EQ(message_of([] { check::ge("La", std::nan(""), 0.0); }), "La must be >= 0, got nan");
  EXPECT_EQ(message_of([] { check::ge("La", 0.0, 0.0); }), "(no exception)");
}

TEST(PassageFields, OneValidationForBothSolvers) {
  PartialProblem p;
  p.modes = -2;
  EXPECT_EQ(message_of([&] { p.validate(); }), "modes must be >= 0 (0 = k), got -2");
  CoupledProblem c;
  c.Omega = 1.0;
  c.M = 0.1;
  c.k = 0;
  EXPECT_EQ(message_of([&] { c.validate(); }), "k must be >= 1, got 0");
  c.k = 2;
  c.steps_per_span = 3;
  EXPECT_EQ(message_of([&] { c.validate(); }), "steps_per_span must be >= 4, got 3");
  Passage q;
  q.k = 3;
  EXPECT_EQ(q.mode_count(), 3);
  EXPECT_EQ(q.harmonic_count(), 6);
}

}  // namespace
}  // namespace guideway
