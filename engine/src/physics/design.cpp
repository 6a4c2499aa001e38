// The design procedure of seed Chapter 4 / Appendix E: see design.h for the method.
#include "guideway/design.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "guideway/numerics.h"
#include "guideway/units.h"

namespace guideway {

namespace {

constexpr double pi = kPi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string num(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

void require(bool ok, const std::string& field, const std::string& rule) {
  if (!ok) throw std::invalid_argument(field + ": " + rule);
}

// Accelerations of one operating point, worst over the camber ends.
struct Accelerations {
  std::vector<double> freq;          // Hz
  std::vector<double> front, rear;   // rms per harmonic, omega_v^2 y*
  double peak = 0;                   // time-domain peak, omega_v^2 y*
  PartialResult last;                // solve at the last camber evaluated
};

std::vector<double> camber_ends(const DesignProblem& p) {
  if (!p.camber_min) return {p.camber};
  if (*p.camber_min == *p.camber_max) return {*p.camber_min};
  return {*p.camber_min, *p.camber_max};
}

PartialProblem partial_problem(const DesignProblem& p, double Vc, double Omega, double camber) {
  PartialProblem pp;
  pp.k = p.k;
  pp.modes = p.modes;
  pp.Vc = Vc;
  pp.La = p.attachment_length / p.span_length;
  pp.Lp = p.pad_length / p.span_length;
  pp.xi_m = p.xi_m;
  pp.camber = camber;
  pp.harmonics = p.harmonics;
  pp.steps_per_span = p.steps_per_span;
  pp.vehicle = p.vehicle;
  pp.Omega = Omega;
  return pp;
}

Accelerations accelerations(const BeamModes& modes, const DesignProblem& p, double Vc,
                            double Omega, const std::vector<double>& cambers) {
  Accelerations acc;
  for (double c : cambers) {
    PartialResult r = solve_partial(modes, partial_problem(p, Vc, Omega, c));
    if (acc.front.empty()) {
      acc.front = r.rms_front;
      acc.rear = r.rms_rear;
      acc.freq.resize(r.freq_ratio.size());
      for (std::size_t i = 0; i < r.freq_ratio.size(); ++i) acc.freq[i] = r.freq_ratio[i] * p.fv;
    } else {
      for (std::size_t i = 0; i < acc.front.size(); ++i) {
        acc.front[i] = std::max(acc.front[i], r.rms_front[i]);
        acc.rear[i] = std::max(acc.rear[i], r.rms_rear[i]);
      }
    }
    acc.peak = std::max({acc.peak, r.peak_accel_front, r.peak_accel_rear});
    acc.last = std::move(r);
  }
  return acc;
}

// Largest demand ratio q (s^2/m): nondimensional acceleration over its permissible level.
struct Demand {
  double q = 0;
  int harmonic = 0;  // 0 = peak criterion
  double frequency = kNaN;
  double accel = 0;
};

Demand demand_of(const DesignProblem& p, const Accelerations& acc) {
  Demand d;
  for (std::size_t i = 0; i < acc.front.size(); ++i) {
    const double allowed = p.comfort.permissible_rms(acc.freq[i]);
    double y = std::max(acc.front[i], acc.rear[i]);
    double q = y / allowed;
    if (i < p.random_power_front.size()) {  // issue 15: what the random part leaves, per side
      q = 0;
      for (int side = 0; side < 2; ++side) {
        const double power = (side == 0 ? p.random_power_front : p.random_power_rear)[i];
        const double left = allowed * allowed - power;
        if (!(left > 0))
          throw std::runtime_error(
              "design: the random irregularity alone exceeds the comfort level in the octave band "
              "of harmonic " + std::to_string(i + 1) + " (" + num(acc.freq[i]) + " Hz): no span "
              "stiffness meets the specification");
        const double a = side == 0 ? acc.front[i] : acc.rear[i];
        if (a / std::sqrt(left) > q) {
          q = a / std::sqrt(left);
          y = a;
        }
      }
    }
    if (q > d.q) d = {q, static_cast<int>(i) + 1, acc.freq[i], y};
  }
  if (p.peak_limit > 0) {
    const double q = acc.peak / p.peak_limit;
    if (q > d.q) d = {q, 0, kNaN, acc.peak};
  }
  return d;
}

double omega_v(const DesignProblem& p) { return 2 * pi * p.fv; }

double first_frequency(const DesignProblem& p, const SectionProperties& s) {
  return pi / (2 * p.span_length * p.span_length) * std::sqrt(p.E * s.I / (p.density * s.area));
}

}  // namespace

void DesignProblem::validate() const {
  require(speed > 0 && std::isfinite(speed), "speed", "must be > 0 m/s");
  require(weight > 0 && std::isfinite(weight), "weight", "must be > 0 N");
  require(pad_length >= 0, "pad_length", "must be >= 0 m");
  require(attachment_length >= 0, "attachment_length", "must be >= 0 m");
  require(fv > 0 && std::isfinite(fv), "fv", "must be > 0 Hz");
  vehicle.validate();
  require(span_length > 0 && std::isfinite(span_length), "span_length", "must be > 0 m");
  require(k >= 1, "k", "must be an integer >= 1");
  require(modes >= 0, "modes", "must be >= 0 (0 = k)");
  require(harmonics >= 0, "harmonics", "must be >= 0 (0 = 2k)");
  require(E > 0 && std::isfinite(E), "E", "must be > 0 Pa");
  require(density > 0 && std::isfinite(density), "density", "must be > 0 kg/m^3");
  require(xi_m >= 0, "xi_m", "must be >= 0");
  comfort.validate();
  require(peak_limit >= 0, "peak_limit", "must be >= 0 m/s^2 (0 = no peak criterion)");
  require(comfort.kind != ComfortKind::None || peak_limit > 0, "comfort",
          "\"none\" needs a peak_limit: the design needs at least one criterion");
  require(camber_min.has_value() == camber_max.has_value(), "camber_min",
          "camber_min and camber_max must be given together");
  if (camber_min) require(*camber_min <= *camber_max, "camber_min", "must be <= camber_max");
  for (double v : check_speeds) require(v > 0 && std::isfinite(v), "check_speeds", "must be > 0 m/s");
  require(vc_min > 0 && vc_min < vc_max, "vc_min", "must satisfy 0 < vc_min < vc_max");
  require(vc_initial > 0, "vc_initial", "must be > 0");
  require(vc_tolerance > 0 && vc_tolerance < 0.1, "vc_tolerance", "must be in (0, 0.1)");
  require(max_iterations >= 3, "max_iterations", "must be >= 3");
  require(steps_per_span >= 8, "steps_per_span", "must be >= 8");
}

DesignStep design_step(const BeamModes& modes, const DesignProblem& p, double Vc) {
  DesignStep st;
  st.Vc = Vc;
  // f* = v / (l_s Vc) for this trial, so Omega = f* / f_v.
  const double f_star = p.speed / (p.span_length * Vc);
  const Accelerations acc = accelerations(modes, p, Vc, f_star / p.fv, camber_ends(p));
  const Demand d = demand_of(p, acc);
  if (!(d.q > 0) || !std::isfinite(d.q))
    throw std::runtime_error("design: the vehicle feels no acceleration at Vc = " + num(Vc) +
                             "; the comfort criterion cannot set the section");
  st.demand = d.q;
  st.limiting_harmonic = d.harmonic;
  st.limiting_frequency = d.frequency;
  st.limiting_accel = d.accel;
  // y* = 1 / (q omega_v^2), EI = 2 W l_s^3 / (pi^4 y*)   (seed eqs. 4.4, 4.5 in SI).
  const double wv = omega_v(p);
  st.EI_required = 2 * p.weight * std::pow(p.span_length, 3) * d.q * wv * wv / std::pow(pi, 4);
  st.I_required = st.EI_required / p.E;
  if (st.I_required > p.section.max_I()) {
    st.too_deep = true;
    st.section = p.section.at(p.section.max_height());
  } else if (st.I_required < p.section.min_I()) {
    st.at_min_height = true;
    st.section = p.section.at(p.section.min_height());
  } else {
    st.section = p.section.with_I(st.I_required);
  }
  st.Vc_next = p.speed / (p.span_length * first_frequency(p, st.section));
  return st;
}

namespace {

// g(Vc) = Vc - Vc_next(Vc): every evaluation is a design step, kept in order, within the budget.
struct FixedPointResidual {
  const BeamModes& modes;
  const DesignProblem& p;
  std::vector<DesignStep>& steps;
  double operator()(double Vc) {
    steps.push_back(design_step(modes, p, Vc));
    return Vc - steps.back().Vc_next;
  }
  bool budget_left() const { return static_cast<int>(steps.size()) < p.max_iterations; }
};

struct Bracket {
  double a = 0, fa = 0, b = 0, fb = 0;
  bool found = false;
};

// Stage 1: bracket a sign change of g. The first move is the report's fixed-point step
// (Vc <- Vc_next), then geometric steps (x1.6) in the same direction up to the bounds.
Bracket bracket_fixed_point(FixedPointResidual& g) {
  const DesignProblem& p = g.p;
  Bracket br;
  br.a = std::clamp(p.vc_initial, p.vc_min, p.vc_max);
  br.fa = g(br.a);
  br.b = br.a, br.fb = br.fa;
  br.found = br.fa == 0;
  if (br.found) return br;
  const bool up = br.fa < 0;  // Vc < Vc_next: the fixed point lies above
  double x = std::clamp(g.steps.back().Vc_next, p.vc_min, p.vc_max);
  if ((up && x <= br.a) || (!up && x >= br.a))
    x = up ? std::min(br.a * 1.6, p.vc_max) : std::max(br.a / 1.6, p.vc_min);
  while (g.budget_left()) {
    br.b = x;
    br.fb = g(br.b);
    if (br.fb == 0 || (br.fa < 0) != (br.fb < 0)) {
      br.found = true;
      break;
    }
    br.a = br.b, br.fa = br.fb;
    if (x == (up ? p.vc_max : p.vc_min)) break;
    x = up ? std::min(x * 1.6, p.vc_max) : std::max(x / 1.6, p.vc_min);
  }
  return br;
}

// Stage 3: the section at the root and its span properties.
void section_outputs(const DesignProblem& p, const DesignStep& st, DesignResult& res) {
  // Exact: = root to the tolerance; consistent with the section's f*. AppendixF: the tabulated Vc
  // at which the report's procedure evaluated comfort and Y_m.
  res.Vc = p.design_vc == DesignVc::AppendixF ? st.Vc : st.Vc_next;
  res.height = st.section.height;
  res.I = st.section.I;
  res.area = st.section.area;
  res.EI = p.E * res.I;
  res.mass_per_length = p.density * res.area;
  res.f1 = first_frequency(p, st.section);
  res.at_min_height = st.at_min_height;
  res.limiting_harmonic = st.limiting_harmonic;
  res.limiting_frequency = st.limiting_frequency;
  res.y_star = 2 * p.weight * std::pow(p.span_length, 3) / (std::pow(pi, 4) * res.EI);
}

// Stage 4: accelerations on the designed section at its own Vc (and at the camber band's ends);
// AppendixF too: the comfort of the section the report's procedure gives, at its own f*.
void comfort_outputs(const BeamModes& modes, const DesignProblem& p, DesignResult& res) {
  const double wv = omega_v(p);
  const double accel_unit = wv * wv * res.y_star;  // m/s^2 per omega_v^2 y*
  const double Omega = res.f1 / p.fv;
  const double Vc = p.design_vc == DesignVc::AppendixF ? p.speed / (p.span_length * res.f1) : res.Vc;
  const Accelerations acc = accelerations(modes, p, Vc, Omega, camber_ends(p));
  const Demand dm = demand_of(p, acc);
  res.comfort_ratio = dm.q * accel_unit;
  res.peak_accel = acc.peak * accel_unit;
  const std::size_t n = acc.front.size();
  res.harmonic_frequency = acc.freq;
  res.accel_rms_front.resize(n);
  res.accel_rms_rear.resize(n);
  res.permissible_rms.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    res.accel_rms_front[i] = acc.front[i] * accel_unit;
    res.accel_rms_rear[i] = acc.rear[i] * accel_unit;
    res.permissible_rms[i] = p.comfort.permissible_rms(acc.freq[i]);
  }
  if (p.camber_min) {
    res.camber_min_ratio =
        demand_of(p, accelerations(modes, p, Vc, Omega, {*p.camber_min})).q * accel_unit;
    res.camber_max_ratio =
        demand_of(p, accelerations(modes, p, Vc, Omega, {*p.camber_max})).q * accel_unit;
  }
}

// Stage 5: guideway outputs and histories from one solve at the nominal camber, with the mass
// ratio. AppendixF: at the tabulated Vc, as the report's Step 8 (f* = v / (l_s Vc) as in the step).
void guideway_outputs(const BeamModes& modes, const DesignProblem& p, const DesignStep& st,
                      bool histories, DesignResult& res) {
  const double Omega = p.design_vc == DesignVc::AppendixF
                           ? p.speed / (p.span_length * res.Vc) / p.fv
                           : res.f1 / p.fv;
  PartialProblem pp = partial_problem(p, res.Vc, Omega, p.camber);
  pp.M = p.weight / kStandardGravity / (res.mass_per_length * p.span_length);
  pp.histories = histories;
  pp.field = true;  // the governing moment anywhere on the unit
  res.response = solve_partial(modes, pp);
  res.Ym = res.response.Ym;
  res.Mtm = res.response.Mtm;
  res.force_variation = res.response.force_variation;
  res.ym = res.Ym * res.y_star;
  res.deflection_ratio = res.ym / p.span_length;
  // sigma = M (2 W l_s / pi^2) c / I   (physics.md section 2, seed eq. A.78), M by stress_from.
  const FieldResult& f = res.response.field;
  for (std::size_t s = 0; s < f.moment_max.size(); ++s)
    res.M_governing = std::max({res.M_governing, std::abs(f.moment_max[s]), std::abs(f.moment_min[s])});
  const double moment_unit = 2 * p.weight * p.span_length / (pi * pi);
  res.stress_moment = res.M_governing * moment_unit * st.section.c / res.I;
  res.stress_midspan_moment = res.response.Mtm_passage * moment_unit * st.section.c / res.I;
  // The report's half-sine relation: sigma = pi^2 E c y_m / l_s^2, y_m during the passage.
  res.stress_deflection = pi * pi * p.E * st.section.c * res.response.Ym_passage * res.y_star /
                          (p.span_length * p.span_length);
  res.stress = p.stress_from == StressFrom::Deflection      ? res.stress_deflection
               : p.stress_from == StressFrom::MidspanMoment ? res.stress_midspan_moment
                                                            : res.stress_moment;
  res.concrete_per_length = res.area;
}

// Stage 6: lower speeds on the finished guideway (seed Fig. 4.4): f* is fixed, Vc scales with v.
void check_speed_outputs(const BeamModes& modes, const DesignProblem& p, DesignResult& res) {
  const double wv = omega_v(p);
  const double accel_unit = wv * wv * res.y_star;
  const double Omega = res.f1 / p.fv;
  const std::vector<double> ends = camber_ends(p);
  DesignProblem smooth = p;  // the random powers belong to the design speed (issue 15)
  smooth.random_power_front.clear();
  smooth.random_power_rear.clear();
  for (double v : p.check_speeds) {
    const double Vc = v / (p.span_length * res.f1);
    const Accelerations ca = accelerations(modes, p, Vc, Omega, ends);
    const double ratio = demand_of(smooth, ca).q * accel_unit;
    res.check_ratio.push_back(ratio);
    if (!(ratio <= res.worst_check_ratio)) {  // also replaces the initial NaN
      res.worst_check_ratio = ratio;
      res.worst_check_speed = v;
      res.check_harmonic_frequency = ca.freq;
      res.check_accel_rms_front.resize(ca.front.size());
      res.check_accel_rms_rear.resize(ca.front.size());
      for (std::size_t i = 0; i < ca.front.size(); ++i) {
        res.check_accel_rms_front[i] = ca.front[i] * accel_unit;
        res.check_accel_rms_rear[i] = ca.rear[i] * accel_unit;
      }
    }
  }
}

// DesignVc::AppendixF (design.h): the report's procedure, one design_step per iteration (at
// most one per tabulated Vc). Seed 4.2 Step 2 starts "for 150 mph systems" at 0.66; Step 7 moves
// to the tabulated Vc nearest the computed one ("quite close to a crossing frequency of 0.5 for
// which data exists in Appendix F. Thus, a second design iteration using Vc = 0.5 should be
// performed") and keeps that iteration once the Vc repeats. When the nearest tabulated Vc is one
// used before but not the last one, the procedure cycles and the report gives no rule. A cycle
// holds a tabulated Vc that moves up (Vc < Vc_next) below one that moves down: the fixed point
// lies between them, where the tables have no data, and design_guideway solves for it exactly.
struct GridOutcome {
  DesignStep step;  // settled: the design
  bool settled = false;
  double a = 0, fa = 0, b = 0, fb = 0;  // a cycle: a < b with g(a) < 0 < g(b), g = Vc - Vc_next
};

GridOutcome appendix_f_procedure(const BeamModes& modes, const DesignProblem& p,
                                 std::vector<DesignStep>& steps) {
  auto nearest = [](double x) {
    double best = kAppendixFVc[0];
    for (double v : kAppendixFVc)
      if (std::abs(v - x) < std::abs(best - x)) best = v;
    return best;
  };
  std::vector<double> used;
  double vc = kAppendixFVc[2];  // 0.66
  for (;;) {
    steps.push_back(design_step(modes, p, vc));
    used.push_back(vc);
    const double next = nearest(steps.back().Vc_next);
    if (next == vc) return {steps.back(), true};
    const auto seen = std::find(used.begin(), used.end(), next);
    if (seen != used.end()) {
      // Every step of the cycle moves to another of its Vc: the highest one that moves up, a,
      // moves to one above it that moves down; b is the lowest such.
      GridOutcome out;
      out.a = -1, out.b = std::numeric_limits<double>::infinity();
      const auto first = steps.end() - (used.end() - seen);
      for (auto s = first; s != steps.end(); ++s)
        if (s->Vc < s->Vc_next && s->Vc > out.a) out.a = s->Vc, out.fa = s->Vc - s->Vc_next;
      for (auto s = first; s != steps.end(); ++s)
        if (s->Vc > s->Vc_next && s->Vc > out.a && s->Vc < out.b)
          out.b = s->Vc, out.fb = s->Vc - s->Vc_next;
      return out;
    }
    vc = next;
  }
}

std::string too_deep_error(const DesignProblem& p, const DesignStep& st) {
  return "section too deep: the design needs I = " + num(st.I_required) + " m^4 but the " +
         p.section.name() + " family ends at h = " + num(p.section.max_height()) + " m (I = " +
         num(p.section.max_I()) + " m^4)";
}

// The outputs of a finished design at its step `st` (section, comfort, guideway, check speeds).
void finish_design(const BeamModes& modes, const DesignProblem& p, const DesignStep& st, bool histories,
                   DesignResult& res) {
  section_outputs(p, st, res);
  comfort_outputs(modes, p, res);
  guideway_outputs(modes, p, st, histories, res);
  check_speed_outputs(modes, p, res);
  res.ok = true;
}

// The design at Brent's root (re-evaluated so every output belongs to the same Vc).
DesignResult& finish_at_root(const BeamModes& modes, const DesignProblem& p, const RootResult& root,
                             bool histories, DesignResult& res) {
  res.iterations = static_cast<int>(res.steps.size());
  res.converged = root.converged;
  const DesignStep st = design_step(modes, p, root.root);
  if (st.too_deep) {
    res.ok = false;
    res.error = too_deep_error(p, st);
    return res;
  }
  if (!root.converged) {
    res.ok = false;
    res.error = "Vc iteration did not converge in " + std::to_string(p.max_iterations) +
                " evaluations (last Vc " + num(root.root) + ")";
    return res;
  }
  finish_design(modes, p, st, histories, res);
  return res;
}

}  // namespace

DesignResult design_guideway(const DesignProblem& p, bool histories) {
  p.validate();
  const BeamModes modes(p.k, p.modes > 0 ? p.modes : p.k);
  DesignResult res;
  FixedPointResidual g{modes, p, res.steps};
  if (p.design_vc == DesignVc::AppendixF) {
    const GridOutcome grid = appendix_f_procedure(modes, p, res.steps);
    if (!grid.settled) {
      // The cycle brackets the fixed point between two tabulated Vc: Brent's method on it.
      res.vc_cycle = true;
      const RootResult root = brent_root(g, grid.a, grid.fa, grid.b, grid.fb, p.vc_tolerance,
                                         [&g] { return g.budget_left(); });
      return finish_at_root(modes, p, root, histories, res);
    }
    res.iterations = static_cast<int>(res.steps.size());
    res.converged = true;
    const DesignStep& st = grid.step;
    // Half a table step beyond the tables' ends the snapped Vc is further from the section's own
    // than anywhere inside them: the tables hold no data for this design.
    const double own = st.Vc_next, step = kAppendixFVc[1] - kAppendixFVc[0];
    if (st.too_deep) {
      res.error = too_deep_error(p, st);
    } else if (own < kAppendixFVc[0] - step / 2 || own > kAppendixFVc[4] + step / 2) {
      res.error = "design_vc appendix-f: the design's own Vc = " + num(own) +
                  " lies outside the Appendix F tables (1/3 to 1); design_vc: exact designs it";
    } else {
      finish_design(modes, p, st, histories, res);
    }
    return res;
  }
  const Bracket br = bracket_fixed_point(g);
  res.iterations = static_cast<int>(res.steps.size());
  if (!br.found) {
    res.ok = false;
    res.error = "no fixed point of the crossing frequency ratio Vc in [" + num(p.vc_min) + ", " +
                num(p.vc_max) + "]: Vc - Vc_next keeps the sign of " + num(br.fa) + " (last Vc " +
                num(br.a) + ", " + std::to_string(res.iterations) + " evaluations)";
    return res;
  }
  // Stage 2: Brent's method (numerics.h) on the bracket, within the same evaluation budget.
  const RootResult root = brent_root(g, br.a, br.fa, br.b, br.fb, p.vc_tolerance,
                                     [&g] { return g.budget_left(); });
  return finish_at_root(modes, p, root, histories, res);
}

}  // namespace guideway
