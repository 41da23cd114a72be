// gravity_gradient_torque_B is inline in gravity_gradient.hpp.
#include "kosmodyn/models/disturbances/gravity_gradient.hpp"
