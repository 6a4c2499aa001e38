// Checked options: one helper for every kernel's validate() (after Ceres solver.cc, whose
// OPTION_GE / OPTION_LE_OPTION family names the option, the rule and the value in every message).
//
//   check::ge("k", k, 1);                      // "k must be >= 1, got 0"
//   check::ge("modes", modes, 0, "0 = k");     // "modes must be >= 0 (0 = k), got -1"
//   check::gt("Vc", Vc, 0.0);                  // "Vc must be > 0, got -0.5" (also rejects inf, nan)
//   check::in_half_open("xi_m", xi_m, 0.0, 1.0);   // "xi_m must be in [0, 1), got 1.2"
//   check::le_option("vc_min", vc_min, "vc_max", vc_max);  // "vc_min must be <= vc_max (2), got 3"
//
// Integers print as integers, floating values in their shortest exact decimal form (never
// "0.000000"). Floating values must also be finite unless a rule says otherwise. Every failure
// throws std::invalid_argument; the first rule broken is the one reported.
#pragma once

#include <charconv>
#include <cmath>
#include <concepts>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

namespace guideway::check {

// Shortest text that reads back to the same value: 0, 1.5, 1e-09, inf, nan.
template <class T>
std::string show(T v) {
  if constexpr (std::is_integral_v<T>) {
    return std::to_string(v);
  } else {
    const double d = static_cast<double>(v);
    if (std::isnan(d)) return "nan";
    if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
    char buf[64];
    const auto res = std::to_chars(buf, buf + sizeof buf, d);
    return std::string(buf, res.ptr);
  }
}

[[noreturn]] inline void fail(std::string_view name, const std::string& rule, const std::string& got,
                              std::string_view note = {}) {
  std::string msg(name);
  msg += " must be " + rule;
  if (!note.empty()) msg += " (" + std::string(note) + ")";
  msg += ", got " + got;
  throw std::invalid_argument(msg);
}

namespace detail {
template <class T>
bool finite(T v) {
  if constexpr (std::is_floating_point_v<T>) return std::isfinite(v);
  else return true;
}
}  // namespace detail

// value >= bound (and finite).
template <class T, class B>
  requires std::is_arithmetic_v<T> && std::is_arithmetic_v<B>
void ge(std::string_view name, T value, B bound, std::string_view note = {}) {
  if (!(value >= bound) || !detail::finite(value)) fail(name, ">= " + show(bound), show(value), note);
}

// value > bound (and finite).
template <class T, class B>
  requires std::is_arithmetic_v<T> && std::is_arithmetic_v<B>
void gt(std::string_view name, T value, B bound, std::string_view note = {}) {
  if (!(value > bound) || !detail::finite(value)) fail(name, "> " + show(bound), show(value), note);
}

// value <= bound (and finite).
template <class T, class B>
  requires std::is_arithmetic_v<T> && std::is_arithmetic_v<B>
void le(std::string_view name, T value, B bound, std::string_view note = {}) {
  if (!(value <= bound) || !detail::finite(value)) fail(name, "<= " + show(bound), show(value), note);
}

// lo <= value < hi.
template <class T, class B>
  requires std::is_arithmetic_v<T> && std::is_arithmetic_v<B>
void in_half_open(std::string_view name, T value, B lo, B hi, std::string_view note = {}) {
  if (!(value >= lo && value < hi))
    fail(name, "in [" + show(lo) + ", " + show(hi) + ")", show(value), note);
}

// lo <= value <= hi.
template <class T, class B>
  requires std::is_arithmetic_v<T> && std::is_arithmetic_v<B>
void in_closed(std::string_view name, T value, B lo, B hi, std::string_view note = {}) {
  if (!(value >= lo && value <= hi))
    fail(name, "in [" + show(lo) + ", " + show(hi) + "]", show(value), note);
}

// Any finite value.
template <class T>
  requires std::is_floating_point_v<T>
void finite(std::string_view name, T value, std::string_view note = {}) {
  if (!std::isfinite(value)) fail(name, "finite", show(value), note);
}

// value <= other option (Ceres OPTION_LE_OPTION).
template <class T>
  requires std::is_arithmetic_v<T>
void le_option(std::string_view name, T value, std::string_view other_name, T other,
               std::string_view note = {}) {
  if (!(value <= other))
    fail(name, "<= " + std::string(other_name) + " (" + show(other) + ")", show(value), note);
}

// value < other option.
template <class T>
  requires std::is_arithmetic_v<T>
void lt_option(std::string_view name, T value, std::string_view other_name, T other,
               std::string_view note = {}) {
  if (!(value < other))
    fail(name, "< " + std::string(other_name) + " (" + show(other) + ")", show(value), note);
}

}  // namespace guideway::check
