#pragma once
// Order tracking by projection: the amplitude of the components of a signal at orders of
// the pinion rotation, referenced to the phase theta_avg itself, so the orders stay sharp
// while the speed varies. Orders n_1 .. n_m and a mean are fitted together by least squares
// over a window: at a constant speed over whole periods this is the Fourier amplitude.

#include <cstddef>
#include <vector>

#include "gearilc/model/params.hpp"

namespace gearilc {

// the orders of the pinion rotation (theta_avg) at which a pair's model excites it: the
// mesh orders 1..3 (the reported ones), every further mesh order of its stiffness and TE
// harmonics, every long-period term (a gear term of order n is n Z_p / Z_g) and, for a TE
// table over a pinion revolution, pinion orders 1..4. A fit or a spectrum that leaves an
// excited order out reads its leakage into the ones it keeps.
struct ExcitedOrders {
  std::vector<double> mesh;    // Z_p, 2 Z_p, 3 Z_p: the amplitudes the metrics report
  std::vector<double> others;  // the rest, ascending, none equal to a mesh one
  long period_revs = 1;        // pinion revolutions after which every order repeats
};
ExcitedOrders ExcitedOrdersOf(const GearParams& gear);

// amplitudes of y at the given orders of theta over samples [k0, k1] (inclusive), each
// sqrt(a_n^2 + b_n^2) of y ~ c + sum a_n sin(n theta) + b_n cos(n theta)
std::vector<double> OrderAmplitudes(const std::vector<double>& y, const std::vector<double>& theta_rad, std::size_t k0,
                                    std::size_t k1, const std::vector<double>& orders);

// the order spectrum of y over samples [k0, k1]: y resampled onto a uniform grid of the phase
// theta with samples_per_rev points per revolution over the whole revolutions the window
// holds (a multiple of period_revs where it holds that many, so every excited order falls on
// a bin and none leaks), its mean removed, and the amplitude of each DFT bin; bin j is order
// j / revolutions of the rotation theta measures. The resampling interpolates y and theta
// in time, where they are sampled uniformly, by 8-point Lagrange polynomials (a linear
// interpolant reads order 75 at 8 samples per period 4 % low; this one within 1e-4).
// Empty when theta does not increase over the window or covers less than one revolution.
struct OrderSpectrum {
  std::vector<double> order;      // orders of the rotation, 0 .. max_order
  std::vector<double> amplitude;  // in y's unit
  double revolutions = 0;         // whole revolutions analysed (the resolution is 1 / revolutions)
};
OrderSpectrum ComputeOrderSpectrum(const std::vector<double>& y, const std::vector<double>& theta_rad, std::size_t k0,
                                   std::size_t k1, int samples_per_rev, double max_order, long period_revs = 1);

}  // namespace gearilc
