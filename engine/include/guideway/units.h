// Physical quantities and their units at the input boundary (Cantera `convert` style).
//
// Every dimensional value a user types ("100 ft", "150 mph", "80000 lb", "2 Hz", "5e6 psi",
// "150 lb/ft^3") is converted exactly once, here, to canonical SI: m, m/s, N, Hz, Pa, kg/m^3,
// N*m^2, kg/m, m/s^2, m^4, m^2. A bare number means the canonical SI unit. Nothing inside the
// physics ever sees a unit string.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace guideway {

// What kind of value a parameter holds. Dimensionless and Integer take bare numbers only.
enum class Quantity {
  Dimensionless,
  Integer,
  Length,
  Speed,
  Force,             // weights: "80000 lb" is pound-force
  Frequency,
  Pressure,          // elastic modulus
  Density,           // mass density; a weight density ("kN/m^3") is divided by g0
  FlexuralRigidity,  // EI
  MassPerLength,     // rho*a
  Acceleration,      // "0.04 g" or "0.39 m/s^2"
  SecondMoment,      // I, m^4
  Area,              // m^2
  Text               // a name (section family, comfort specification, solver frame)
};

// Standard gravity, used for every g <-> m/s^2 and weight <-> mass conversion.
inline constexpr double kStandardGravity = 9.80665;

class UnitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Canonical SI unit symbol for a quantity ("m", "m/s", "N", "Hz", "Pa", "kg/m^3", "N m^2",
// "kg/m", "m/s^2", "m^4", "m^2", "1" for dimensionless and integers, "" for text).
std::string_view si_unit(Quantity q);

// Human name of the quantity for messages ("a length", "a speed", ...).
std::string_view quantity_name(Quantity q);

// Parses "<number> [unit]" into canonical SI. Throws UnitError with a message that names what
// was expected, e.g. `expected a length such as "100 ft" or "30 m", got "3 Hz"`.
double parse_quantity(std::string_view text, Quantity q);

// Converts a value from a named unit to SI (e.g. to_si(100, "ft", Quantity::Length) = 30.48).
double to_si(double value, std::string_view unit, Quantity q);

// Converts an SI value to US customary units for the `table --units us` output.
double from_si(double value_si, std::string_view unit, Quantity q);  // not "si_value": a <signal.h> macro

}  // namespace guideway
