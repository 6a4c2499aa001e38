// The two-dimensional vehicle of seed section 2.3 as seen by the partially coupled model: heave
// and pitch transfer functions from guideway deflection at the pads to body and unsprung
// accelerations (seed Appendix A.4, physics.md section 4.4).
//
// Nondimensional: frequency w_hat = omega / omega_v with omega_v = sqrt(2 k_b / m_v); deflections
// in y*; accelerations in omega_v^2 y*. Per suspension, with s = j w_hat and c = 1 + 2 xi_v s:
//     [ mass s^2 + c     -c          ] [Y2]   [   0    ]
//     [   -c         Mu s^2 + c + K  ] [Y1] = [ K Y_in ]
// with mass = 1 for heave and Iv/3 for pitch (Iv = I_v / (m_v l_a^2 / 12)).
#pragma once

#include <complex>
#include <optional>
#include <utility>
#include <vector>

namespace guideway {

struct VehicleParams {
  double K = 10.0;     // primary / secondary stiffness ratio k_sr / k_b
  double Mu = 0.0;     // unsprung / sprung mass ratio m_u / m_v
  double Iv = 1.0;     // pitch inertia ratio
  double xi_v = 0.25;  // secondary damping ratio b_b omega_v / (2 k_b)
  // Throws std::invalid_argument naming the field: K > 0, Mu >= 0, Iv > 0, xi_v >= 0.
  void validate() const;
};

enum class Mode2D { Heave, Pitch };

struct Transfer {
  std::complex<double> body;      // s^2 Y2 / Y_in : sprung (attachment point) acceleration
  std::complex<double> unsprung;  // s^2 Y1 / Y_in : unsprung mass acceleration
};

// Transfer functions at w_hat = omega / omega_v (w_hat >= 0).
Transfer transfer(const VehicleParams& v, Mode2D mode, double w_hat);

// The vehicle's steady response to the harmonics of the deflection under its pads (common
// frame, harmonics 1..n of a period of k spans, in y*; seed Appendix A.4): body accelerations at
// the attachment points, rms per harmonic, time-domain peaks and, with the mass ratio M, the
// suspension force variation (seed eqs. 3.1-3.2). One function for the single vehicle
// (constant_force.cpp) and every car of a train (train_passage.cpp).
struct HarmonicResponse {
  std::vector<double> freq_ratio;                         // w_hat_i = i Vc Omega / k
  std::vector<double> rms_front, rms_rear;                // omega_v^2 y*
  std::vector<std::complex<double>> accel_front, accel_rear;  // complex amplitude per harmonic
  double peak_accel_front = 0, peak_accel_rear = 0;      // omega_v^2 y*
  double peak_accel_front_g = 0, peak_accel_rear_g = 0;  // g (needs M)
  double force_variation = 0;                            // max |P/W - 1/2| / (1/2) (needs M)
};

HarmonicResponse harmonic_response(const VehicleParams& v, double Vc, double Omega,
                                   std::optional<double> M, int k, const std::vector<double>& af,
                                   const std::vector<double>& bf, const std::vector<double>& ar,
                                   const std::vector<double>& br);

// Moves the rms per harmonic, the peaks and the force variation of `h` into a result that names
// them alike (PartialResult, TrainCarResult).
template <class Result>
void take_vehicle_response(HarmonicResponse& h, Result& r) {
  r.rms_front = std::move(h.rms_front);
  r.rms_rear = std::move(h.rms_rear);
  r.peak_accel_front = h.peak_accel_front;
  r.peak_accel_rear = h.peak_accel_rear;
  r.peak_accel_front_g = h.peak_accel_front_g;
  r.peak_accel_rear_g = h.peak_accel_rear_g;
  r.force_variation = h.force_variation;
}

}  // namespace guideway
