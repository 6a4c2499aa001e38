// The shared passage fields: passage.h.
#include "guideway/passage.h"

#include "guideway/validate.h"

namespace guideway {

void Passage::validate() const {
  check::ge("k", k, 1);
  check::ge("modes", modes, 0, "0 = k");
  check::gt("Vc", Vc, 0.0);
  check::ge("La", La, 0.0);
  check::ge("Lp", Lp, 0.0);
  check::in_half_open("xi_m", xi_m, 0.0, 1.0);
  check::finite("camber", camber);
  check::ge("harmonics", harmonics, 0, "0 = 2k");
  check::ge("steps_per_span", steps_per_span, 4);
}

}  // namespace guideway
