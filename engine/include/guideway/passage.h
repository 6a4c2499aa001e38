// One passage of a vehicle over a k-span unit: the guideway and passage fields that the partially
// (constant_force.h) and fully (coupled.h) coupled problems share, with one validate() for both.
// Nondimensional, as in the report (physics.md sections 2-4): lengths in spans l_s, the crossing
// frequency ratio Vc = v / (l_s f*), camber in y* = 2 W l_s^3 / (pi^4 EI).
#pragma once

namespace guideway {

struct Passage {
  int k = 1;              // spans per unit
  int modes = 0;          // modes per unit (0 = k)
  double Vc = 0.5;        // crossing frequency ratio v / (l_s f*)
  double La = 0.0;        // l_a / l_s (attachment-point spacing)
  double Lp = 0.0;        // l_p / l_s (pad length; 0 = point forces)
  double xi_m = 0.0;      // modal damping ratio of every mode
  double camber = 0.0;    // cosine camber amplitude per span, in y* (upward)
  int harmonics = 0;      // Fourier terms (0 = 2k)
  // Grid steps per span (the kernels' floor is 4; job files ask for more, see params.cpp). The
  // coupled solver refines it by an integer factor when its fastest eigenvalue needs it.
  int steps_per_span = 256;

  int mode_count() const { return modes > 0 ? modes : k; }
  int harmonic_count() const { return harmonics > 0 ? harmonics : 2 * k; }
  // Throws std::invalid_argument naming the field, the rule and the value (validate.h).
  void validate() const;
};

}  // namespace guideway
