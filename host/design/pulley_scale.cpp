#include "host/design/pulley_scale.h"

#include <algorithm>
#include <string>

#include "host/common/input_error.h"

namespace ep {

double largest_moment_arm_m(const body::BodyDesign<double>& body) {
  return *std::max_element(body.moment_arm_m.begin(), body.moment_arm_m.end());
}

double pulley_scale_for_radius(const body::BodyDesign<double>& body, double max_radius_m) {
  if (!(max_radius_m > 0.0)) {
    throw InputError("the largest pulley radius must be positive, got " +
                     std::to_string(max_radius_m) + " m");
  }
  const double largest_m = largest_moment_arm_m(body);
  if (!(largest_m > 0.0)) throw InputError("the body has no positive moment arm to scale");
  return max_radius_m / largest_m;
}

}  // namespace ep
